//! The browser build's entry point: eframe's web runner on the page's
//! canvas, opening the link in the page's address (`index.html#v1/…`).
//! Settings persist in the browser's local storage through eframe, as the
//! desktop app persists them in its settings file.

use std::cell::{Cell, RefCell};

use wasm_bindgen::JsCast as _;

pub mod embed;
pub mod figure;

/// The id of the canvas in `index.html`.
pub(crate) const CANVAS_ID: &str = "gfxlab_canvas";
/// The id of the element that says the page is loading (or why it failed).
const STATUS_ID: &str = "gfxlab_status";

/// Start the app on the page (called once by `main` in the browser).
pub fn start() {
    wasm_bindgen_futures::spawn_local(async {
        let document = web_sys::window()
            .and_then(|window| window.document())
            .expect("the page runs in a browser window with a document");
        let status = document.get_element_by_id(STATUS_ID);
        let Some(canvas) = document
            .get_element_by_id(CANVAS_ID)
            .and_then(|element| element.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            if let Some(status) = &status {
                status.set_text_content(Some("This page has no canvas for gfxlab."));
            }
            return;
        };
        let options = eframe::WebOptions {
            // The same pixels as the desktop app and its screenshots.
            dithering: false,
            ..eframe::WebOptions::default()
        };
        let started = eframe::WebRunner::new()
            .start(
                canvas,
                options,
                Box::new(|cc| {
                    embed::attach(&cc.egui_ctx);
                    // Which of wgpu's backends the browser gave (WebGPU or
                    // WebGL2), on the page for the browser test to read.
                    if let (Some(render_state), Some(body)) = (
                        &cc.wgpu_render_state,
                        web_sys::window()
                            .and_then(|w| w.document())
                            .and_then(|d| d.body()),
                    ) {
                        let backend = format!("{:?}", render_state.adapter.get_info().backend);
                        let _ = body.dataset().set("backend", &backend.to_lowercase());
                    }
                    let hash = cc.integration_info.web_info.location.hash.clone();
                    let link = hash.strip_prefix('#').unwrap_or(&hash).to_owned();
                    let link = (!link.is_empty()).then_some(link);
                    Ok(Box::new(crate::GfxApp::new(cc, link.as_deref())))
                }),
            )
            .await;
        if let Some(status) = status {
            match started {
                Ok(()) => status.remove(),
                Err(error) => status.set_text_content(Some(&format!(
                    "gfxlab could not start in this browser: {error:?}"
                ))),
            }
        }
    });
}

thread_local! {
    /// Frames drawn since the page started.
    static FRAMES: Cell<u64> = const { Cell::new(0) };
    /// The fragment last put in the page's address.
    static ADDRESS: RefCell<String> = const { RefCell::new(String::new()) };
}

/// The theme of a first start: the page's preferred colour scheme
/// (`prefers-color-scheme`), dark when the browser does not say.
pub fn preferred_theme() -> crate::theme::ThemeChoice {
    let light = web_sys::window()
        .and_then(|window| {
            window
                .match_media("(prefers-color-scheme: light)")
                .ok()
                .flatten()
        })
        .is_some_and(|query| query.matches());
    if light {
        crate::theme::ThemeChoice::Light
    } else {
        crate::theme::ThemeChoice::Dark
    }
}

/// Keeps the page's address a link to the scene on screen: `#fragment`,
/// put there with `history.replaceState` when it changed. Replacing adds
/// no history entry, so Back leaves the page instead of stepping through
/// every edit. The page's `data-state` follows too: the embedding API's
/// `onChange` watches it.
pub fn show_in_address(fragment: &str) {
    ADDRESS.with_borrow_mut(|last| {
        if last == fragment {
            return;
        }
        let Some(window) = web_sys::window() else {
            return;
        };
        let Ok(history) = window.history() else {
            return;
        };
        let url = format!("#{fragment}");
        if history
            .replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(&url))
            .is_ok()
        {
            fragment.clone_into(last);
        }
        if let Some(body) = window.document().and_then(|d| d.body()) {
            let _ = body.dataset().set("state", fragment);
        }
    });
}

/// After each frame's UI pass (its painting follows in the same task): the
/// page's `data-frames` counts the frames, and `data-first-frame-ms` and
/// `data-last-frame-ms` say when the first and the latest were made, in
/// milliseconds since the page began to load, and `data-ui-ms` how long the
/// latest frame's UI pass took (the app's own work: layout, the topic's
/// maths, the scene; not the browser's drawing of it), for the browser
/// test and its benchmark.
pub fn frame_done(ui_pass: web_time::Duration) {
    let frames = FRAMES.with(|f| {
        f.set(f.get() + 1);
        f.get()
    });
    let Some(window) = web_sys::window() else {
        return;
    };
    let Some(body) = window.document().and_then(|d| d.body()) else {
        return;
    };
    let dataset = body.dataset();
    if let Some(performance) = window.performance() {
        let now = format!("{:.1}", performance.now());
        if frames == 1 {
            let _ = dataset.set("firstFrameMs", &now);
        }
        let _ = dataset.set("lastFrameMs", &now);
    }
    let _ = dataset.set("frames", &frames.to_string());
    let work_ms = ui_pass.as_secs_f64() * 1000.0;
    let _ = dataset.set("uiMs", &format!("{work_ms:.2}"));
    embed::count_frame(work_ms);
}
