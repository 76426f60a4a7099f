//! The page's embedding API, for a course page that puts gfxlab in a
//! `<div>` or an `<iframe>`: `window.gfxlab` (index.html defines it over
//! the functions here, and answers `postMessage` with it for a page on
//! another origin).
//!
//! The app runs inside eframe's runner, so the page and the app meet here:
//! after each frame the app publishes what is on screen (the link of the
//! scene, where the view, panels and handles were drawn, in CSS pixels of
//! the canvas); a link the page sets waits here for the next frame, which
//! opens it. Everything runs on the page's one thread.

use std::cell::RefCell;
use std::collections::VecDeque;

use wasm_bindgen::prelude::wasm_bindgen;

/// How many frames `frameStats` looks back over.
const STATS_FRAMES: usize = 120;

/// What the last frame showed, as the page reads it.
#[derive(Default)]
struct OnScreen {
    /// The link fragment of the scene (`v1/…`).
    fragment: String,
    /// `{"view": {x, y, w, h}, "menu": …}`: the view and each panel drawn.
    layout: String,
    /// The layout's name (`wide`, `medium`, `compact-portrait`, …).
    layout_name: &'static str,
    /// `{"E": {x, y}, …}`: the topic's draggable handles.
    handles: String,
    /// The practice score of the topic on screen (`null` for one without).
    score: String,
}

thread_local! {
    static ON_SCREEN: RefCell<OnScreen> = RefCell::new(OnScreen::default());
    /// Links the page set, oldest first, for the next frame to open.
    static TO_OPEN: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
    /// The app's work in each of the last frames, in milliseconds.
    static WORK_MS: RefCell<VecDeque<f64>> = const { RefCell::new(VecDeque::new()) };
    /// The app's context, to ask for a frame when the page sets a link.
    static CONTEXT: RefCell<Option<egui::Context>> = const { RefCell::new(None) };
}

/// Remember the app's context (once, when it starts).
pub fn attach(ctx: &egui::Context) {
    CONTEXT.with_borrow_mut(|c| *c = Some(ctx.clone()));
}

/// The links the page set since the last frame, for this frame to open.
pub fn take_links() -> Vec<String> {
    TO_OPEN.with_borrow_mut(std::mem::take)
}

/// Counts one frame's work (its UI pass) in `frameStats`.
pub fn count_frame(work_ms: f64) {
    WORK_MS.with_borrow_mut(|times| {
        if times.len() == STATS_FRAMES {
            times.pop_front();
        }
        times.push_back(work_ms);
    });
}

/// What one frame put on the screen, in points, with the CSS pixels a
/// point takes.
pub struct Frame<'a> {
    pub fragment: String,
    pub layout: &'static str,
    pub view: egui::Rect,
    pub panels: &'a [(&'static str, egui::Rect)],
    pub handles: Vec<(String, egui::Pos2)>,
    pub css_per_point: f32,
    /// The exam topic's id and its practice score, for a topic that practises.
    pub score: Option<(&'static str, crate::state::practice::Score)>,
}

/// Publishes what the frame showed, for the page to read.
pub fn publish(frame: Frame<'_>) {
    let scale = frame.css_per_point;
    let rect = |r: egui::Rect| {
        serde_json::json!({
            "x": round(r.min.x * scale),
            "y": round(r.min.y * scale),
            "w": round(r.width() * scale),
            "h": round(r.height() * scale),
        })
    };
    let mut layout = serde_json::Map::new();
    layout.insert("view".to_owned(), rect(frame.view));
    for (name, at) in frame.panels {
        layout.insert((*name).to_owned(), rect(*at));
    }
    let handles: serde_json::Map<String, serde_json::Value> = frame
        .handles
        .iter()
        .map(|(name, at)| {
            let point = serde_json::json!({"x": round(at.x * scale), "y": round(at.y * scale)});
            (name.clone(), point)
        })
        .collect();
    ON_SCREEN.with_borrow_mut(|on_screen| {
        on_screen.fragment = frame.fragment;
        on_screen.layout = serde_json::Value::Object(layout).to_string();
        on_screen.layout_name = frame.layout;
        on_screen.handles = serde_json::Value::Object(handles).to_string();
        on_screen.score = match frame.score {
            Some((topic, score)) => serde_json::json!({
                "topic": topic,
                "answered": score.answered,
                "right": score.right,
                "clean": score.clean,
                "streak": score.streak,
                "marks": score.marks,
                "out_of": score.out_of,
            })
            .to_string(),
            None => "null".to_owned(),
        };
    });
}

/// To a tenth of a CSS pixel: what a page can place.
fn round(x: f32) -> f64 {
    (f64::from(x) * 10.0).round() / 10.0
}

/// `getState()`: the link fragment of the scene on screen (`v1/…`).
#[wasm_bindgen]
pub fn embed_get_state() -> String {
    ON_SCREEN.with_borrow(|s| s.fragment.clone())
}

/// `setState(fragment)`: shows the scene of a link (its fragment, with or
/// without the `#`, or a whole address). A link that cannot be read is
/// refused with the reason, and nothing changes.
#[wasm_bindgen]
pub fn embed_set_state(link: &str) -> Result<(), String> {
    let text = crate::files::read_link_text(link)?;
    crate::state::link::Link::parse(&text).map_err(|e| e.to_string())?;
    TO_OPEN.with_borrow_mut(|links| links.push(text));
    CONTEXT.with_borrow(|ctx| {
        if let Some(ctx) = ctx {
            ctx.request_repaint();
        }
    });
    Ok(())
}

/// `layout()`: `{view: {x, y, w, h}, menu: …, sheet: …}` in CSS pixels
/// from the canvas's top left corner (index.html adds where the canvas is).
#[wasm_bindgen]
pub fn embed_layout() -> String {
    ON_SCREEN.with_borrow(|s| s.layout.clone())
}

/// `layoutName()`: `wide`, `medium`, `compact-portrait` or `compact-landscape`.
#[wasm_bindgen]
pub fn embed_layout_name() -> String {
    ON_SCREEN.with_borrow(|s| s.layout_name.to_owned())
}

/// `handles()`: `{E: {x, y}, D: …}` in CSS pixels from the canvas's corner.
#[wasm_bindgen]
pub fn embed_handles() -> String {
    ON_SCREEN.with_borrow(|s| s.handles.clone())
}

/// `score()`: `{topic, answered, right, clean, streak, marks, out_of}`,
/// the practice score of the topic on screen (questions checked, all
/// right, right at the first check with no hint, right in a row, the marks
/// earned of those the questions were worth); `null` for a topic without
/// practice.
#[wasm_bindgen]
pub fn embed_score() -> String {
    ON_SCREEN.with_borrow(|s| s.score.clone())
}

/// `frameStats()`: `{last_ms, p95_ms, frames}`: the app's own work in the
/// last frame and the 95th percentile over the last 120.
#[wasm_bindgen]
pub fn embed_frame_stats() -> String {
    WORK_MS.with_borrow(|times| {
        let last = times.back().copied().unwrap_or(0.0);
        serde_json::json!({
            "last_ms": last,
            "p95_ms": p95(times.iter().copied()),
            "frames": times.len(),
        })
        .to_string()
    })
}

/// The 95th percentile (nearest rank) of `times`; 0 for none.
fn p95(times: impl Iterator<Item = f64>) -> f64 {
    let mut sorted: Vec<f64> = times.collect();
    if sorted.is_empty() {
        return 0.0;
    }
    sorted.sort_by(f64::total_cmp);
    let rank = (sorted.len() as f64 * 0.95).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}
