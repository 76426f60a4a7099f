//! A UI monkey: seeded random clicks, drags, key presses, wheel turns, file
//! drops and extreme typed values on every topic of the real app.
//!
//! It asserts that nothing panics, that the app still answers (Ctrl+1 … picks
//! a topic) and that no NaN or infinity reaches a 3D view or a topic's state.
//! Everything comes from one seed; a failure prints it with the last events,
//! and `GFXLAB_MONKEY_SEED=<seed>` replays exactly that run;
//! `GFXLAB_MONKEY_EVENTS=<n>` sends more (or fewer) actions per topic, and
//! `GFXLAB_MONKEY_SOAK=<file>` appends, every few actions, the process's
//! resident memory and the longest frame since the last line to that file
//! (the soak run, `scripts/soak`).
//!
//! Between actions the monkey keeps sizes in bounds, each logged like an
//! action, so that a run stays short and deterministic (every computation
//! then runs on the UI thread): sphere budgets above [`MAX_SPHERE_BUDGET`]
//! and subdivision levels above [`MAX_SUBDIVISION_FACES`] are lowered. The
//! background builds of large meshes have tests of their own below. It also
//! checks that the ray scene always fits the 3D view's f32 (the topic
//! refuses larger numbers).

use std::collections::{BTreeSet, VecDeque};
use std::path::PathBuf;

use egui::accesskit::Role;
use egui::{
    Event, Key, Modifiers, MouseWheelSource, MouseWheelUnit, PointerButton, Pos2, Rect, TouchPhase,
    Vec2, pos2, vec2,
};
use egui_kittest::Harness;
use egui_kittest::kittest::NodeT as _;
use egui_kittest::kittest::Queryable;
use gfxlab::topics::ray::RayTopic;
use gfxlab::topics::sphere::SphereTopic;
use gfxlab::topics::subdivision::SubdivisionTopic;
use gfxlab::topics::viewer::MeshViewer;
use gfxlab::viewport::OrbitCamera;
use gfxlab::{AppState, GfxApp};
use gfxlab_tests::app_harness;

/// A small window keeps each rendered frame cheap.
const SIZE: Vec2 = vec2(800.0, 500.0);

/// Random actions sent while each topic is on screen: 10,000 in all, more
/// where a frame is cheap (the sphere and subdivision topics redraw and
/// rebuild far more per action).
const EVENTS_PER_TOPIC: [(&str, usize); 4] = [
    ("viewer", 3_000),
    ("ray", 3_000),
    ("sphere", 2_000),
    ("subdivision", 2_000),
];

/// How often the app is checked (in actions).
const CHECK_EVERY: usize = 40;

/// Used unless `GFXLAB_MONKEY_SEED` says otherwise.
const DEFAULT_SEED: u64 = 0x6766_786c_6162_0007;

/// Largest sphere budget the monkey leaves in place: every budget change
/// rebuilds the mesh and compares every method at that budget on the UI
/// thread (up to 100,000 triangles), and on a software rasteriser each frame
/// of a big mesh is slow.
const MAX_SPHERE_BUDGET: u64 = 6_000;

/// Most faces the monkey lets the subdivision topic build: every rule edit
/// rebuilds on the UI thread up to 160,000 faces (about 0.35 s a frame at
/// 74,000 faces in a debug build).
const MAX_SUBDIVISION_FACES: u64 = 8_000;

/// Whether the ray scene fits the 3D view, which draws it in f32.
fn fits_f32(q: &gfxlab_core::ray_sphere::RaySphereQuery) -> bool {
    q.eye.as_vec3().is_finite()
        && (q.eye + q.direction).as_vec3().is_finite()
        && q.centre.as_vec3().is_finite()
        && (q.radius as f32).is_finite()
}

/// What gets typed into text fields and number boxes.
const EXTREME_TEXT: &[&str] = &[
    "1e308",
    "-1e308",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "",
    "-0",
    "99999999999",
    "1e-320",
    "3.5e38",
    "0",
    "-1",
    "abc",
];

/// What number widgets are set to through the accessibility interface.
const EXTREME_VALUES: &[f64] = &[
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e308,
    -1e308,
    99_999_999_999.0,
    -0.0,
    1e-320,
    3.5e38,
    0.0,
    -1.0,
];

const PLAIN_KEYS: &[Key] = &[
    Key::ArrowLeft,
    Key::ArrowRight,
    Key::ArrowUp,
    Key::ArrowDown,
    Key::F,
    Key::R,
    Key::E,
    Key::Escape,
    Key::Minus,
    Key::Plus,
    Key::Backspace,
    Key::Delete,
    Key::Home,
    Key::End,
    Key::PageUp,
    Key::PageDown,
    Key::Num0,
    Key::Num1,
    Key::Num2,
    Key::Num3,
    Key::Num4,
    Key::Num5,
    Key::Num6,
    Key::Num7,
    Key::Num8,
    Key::Num9,
    Key::Enter,
    Key::Space,
];

const TOPIC_KEYS: [Key; 4] = [Key::Num1, Key::Num2, Key::Num3, Key::Num4];

/// xorshift64*: tiny, fast and the same everywhere.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        // splitmix64 once, so that nearby seeds give unrelated streams (and 0 works).
        let mut z = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        Self((z ^ (z >> 31)) | 1)
    }

    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    /// Uniform in `lo..hi`.
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        let unit = (self.next() >> 40) as f32 / (1u64 << 24) as f32;
        lo + (hi - lo) * unit
    }

    fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

fn seed() -> u64 {
    match std::env::var("GFXLAB_MONKEY_SEED") {
        Ok(text) => {
            let text = text.trim();
            let parsed = match text.strip_prefix("0x") {
                Some(hex) => u64::from_str_radix(hex, 16),
                None => text.parse(),
            };
            parsed.unwrap_or_else(|_| panic!("GFXLAB_MONKEY_SEED={text} is not a number"))
        }
        Err(_) => DEFAULT_SEED,
    }
}

/// `GFXLAB_MONKEY_EVENTS` (for longer runs), else the topic's share of
/// [`EVENTS_PER_TOPIC`].
fn events_for(topic: &str) -> usize {
    std::env::var("GFXLAB_MONKEY_EVENTS")
        .ok()
        .and_then(|n| n.trim().parse().ok())
        .unwrap_or_else(|| {
            EVENTS_PER_TOPIC
                .iter()
                .find(|(t, _)| *t == topic)
                .map_or(0, |(_, n)| *n)
        })
}

/// Widgets the monkey never touches (by their accessible label).
///
/// - Labels ending in "…" open a native file dialog (Open…, Save rules…,
///   Export…), which would make a run depend on the desktop it runs on.
/// - The sphere's budget slider reaches 10,000,000 triangles: each value above
///   150,000 is built, and every method compared, on the topic's workers
///   (seconds each in a debug build, one at a time; replaced builds stop, a
///   comparison already running finishes first), so clicks at its right end
///   would keep a core busy for most of the run. Budgets still change through
///   the "Budget D" text field (typed values, lowered to
///   [`MAX_SPHERE_BUDGET`]); the workers have tests of their own below.
fn avoided(label: &str) -> bool {
    let label = label.trim_end();
    label.ends_with('\u{2026}') || label == "budget (log scale)"
}

/// A widget on screen, as the accessibility tree describes it.
struct Widget {
    rect: Rect,
    role: Role,
    label: String,
}

impl Widget {
    fn avoided(&self) -> bool {
        avoided(&self.label)
    }

    fn takes_text(&self) -> bool {
        matches!(
            self.role,
            Role::SpinButton | Role::TextInput | Role::Slider | Role::NumberInput
        )
    }
}

/// A file dropped on the window, as the windowing integration hands it over.
#[derive(Debug)]
struct DroppedPath(PathBuf);

impl egui::DroppedFile for DroppedPath {
    fn path(&self) -> &std::path::Path {
        &self.0
    }

    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

/// Files dropped on the window: the bad-input corpus and a few good meshes.
fn droppable_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(gfxlab_tests::data_path("bad"))
        .expect("tests/data/bad")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    files.sort();
    let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    files.extend(["cube.glb", "patch_v5.glb", "grid.glb"].map(|n| assets.join(n)));
    files.push(gfxlab_tests::data_path("quad_pyramid.obj"));
    files
}

struct Monkey {
    harness: Harness<'static, GfxApp>,
    rng: Rng,
    seed: u64,
    topic: &'static str,
    topic_index: usize,
    /// Actions sent while this monkey's topic was on screen.
    on_topic: usize,
    /// Actions sent in all.
    sent: usize,
    recent: VecDeque<String>,
    unnamed: BTreeSet<String>,
    files: Vec<PathBuf>,
    texts: &'static [&'static str],
    size: Vec2,
    /// The soak run's samples, when `GFXLAB_MONKEY_SOAK` names a file.
    soak: Option<Soak>,
}

/// What the soak run records: the longest frame since the last sample.
struct Soak {
    file: std::fs::File,
    longest: std::time::Duration,
}

impl Soak {
    fn from_env() -> Option<Self> {
        let path = std::env::var_os("GFXLAB_MONKEY_SOAK")?;
        let file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.to_string_lossy()));
        Some(Self {
            file,
            longest: std::time::Duration::ZERO,
        })
    }

    /// One line: topic, actions sent, resident memory (KiB), longest frame
    /// since the last line (ms).
    fn sample(&mut self, topic: &str, sent: usize) {
        use std::io::Write as _;
        let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
        let pages: u64 = statm
            .split_whitespace()
            .nth(1)
            .and_then(|p| p.parse().ok())
            .unwrap_or(0);
        // Linux's page is 4 KiB on the machines this runs on.
        let rss_kib = pages * 4;
        writeln!(
            self.file,
            "{topic},{sent},{rss_kib},{:.1}",
            self.longest.as_secs_f64() * 1000.0
        )
        .expect("the soak file takes a line");
        self.longest = std::time::Duration::ZERO;
    }
}

impl Drop for Monkey {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!(
                "\nThe UI monkey failed on the {} topic after {} actions (seed {:#x}).\n\
                 Replay: GFXLAB_MONKEY_SEED={:#x} cargo test -p gfxlab-tests --test monkey {}\n\
                 The last actions, oldest first:\n  {}",
                self.topic,
                self.sent,
                self.seed,
                self.seed,
                self.topic,
                self.recent.iter().cloned().collect::<Vec<_>>().join("\n  ")
            );
        }
    }
}

/// The registered topics' ids, in list order.
fn topic_ids() -> Vec<&'static str> {
    GfxApp::from_state(&egui::Context::default(), None, AppState::default()).topic_ids()
}

impl Monkey {
    fn new(topic: &'static str, seed: u64, texts: &'static [&'static str]) -> Self {
        let topic_index = topic_ids()
            .iter()
            .position(|t| *t == topic)
            .expect("a topic id");
        let state = AppState {
            topic: topic.to_owned(),
            ..AppState::default()
        };
        let mut harness = app_harness(state, SIZE);
        harness.step();
        Self {
            harness,
            // One stream per topic, all from the one seed.
            rng: Rng::new(seed ^ (topic_index as u64).wrapping_mul(0x1000_0000_01b3)),
            seed,
            topic,
            topic_index,
            on_topic: 0,
            sent: 0,
            recent: VecDeque::new(),
            unnamed: BTreeSet::new(),
            files: droppable_files(),
            texts,
            size: SIZE,
            soak: Soak::from_env(),
        }
    }

    /// One frame of the app, timed for the soak run.
    fn step(&mut self) {
        let start = std::time::Instant::now();
        self.harness.step();
        if let Some(soak) = &mut self.soak {
            soak.longest = soak.longest.max(start.elapsed());
        }
    }

    fn log(&mut self, what: &str) {
        if self.recent.len() == 24 {
            self.recent.pop_front();
        }
        self.recent.push_back(format!("#{} {what}", self.sent));
    }

    /// One frame with exactly these events.
    fn frame(&mut self, events: impl IntoIterator<Item = Event>) {
        self.harness.input_mut().events.extend(events);
        self.step();
    }

    fn window(&self) -> Rect {
        Rect::from_min_size(Pos2::ZERO, self.size)
    }

    /// Every visible, enabled input widget.
    fn widgets(&self) -> Vec<Widget> {
        let window = self.window();
        self.harness
            .root()
            .children_recursive()
            .filter_map(|node| {
                let node = node.accesskit_node();
                if node.is_hidden() || node.is_disabled() {
                    return None;
                }
                let role = node.role();
                if !egui::accessibility::is_input(role) {
                    return None;
                }
                let b = node.bounding_box()?;
                let rect = Rect::from_min_max(
                    pos2(b.x0 as f32, b.y0 as f32),
                    pos2(b.x1 as f32, b.y1 as f32),
                );
                let visible = rect.intersect(window);
                (visible.is_positive()).then(|| Widget {
                    rect: visible,
                    role,
                    label: node.label().unwrap_or_default(),
                })
            })
            .collect()
    }

    /// Rects of the widgets the monkey avoids (any role).
    fn avoided_rects(&self) -> Vec<Rect> {
        self.harness
            .root()
            .children_recursive()
            .filter_map(|node| {
                let node = node.accesskit_node();
                let label = node.label()?;
                if !avoided(&label) || node.is_hidden() {
                    return None;
                }
                let b = node.bounding_box()?;
                Some(
                    Rect::from_min_max(
                        pos2(b.x0 as f32, b.y0 as f32),
                        pos2(b.x1 as f32, b.y1 as f32),
                    )
                    .expand(2.0),
                )
            })
            .collect()
    }

    /// True when the focused widget is one to avoid (Enter or Space would click it).
    fn avoided_widget_focused(&self) -> bool {
        self.harness.root().children_recursive().any(|node| {
            let node = node.accesskit_node();
            node.is_focused() && node.label().is_some_and(|l| avoided(&l))
        })
    }

    /// A random point in the window that is not on an avoided widget.
    fn safe_point(&mut self) -> Option<Pos2> {
        let avoid = self.avoided_rects();
        for _ in 0..8 {
            let p = pos2(
                self.rng.range(0.0, self.size.x),
                self.rng.range(0.0, self.size.y),
            );
            if !avoid.iter().any(|r| r.contains(p)) {
                return Some(p);
            }
        }
        None
    }

    /// A random point in the 3D view (the central area between the panels).
    fn viewport_point(&mut self) -> Pos2 {
        let right = (self.size.x - 330.0).max(180.0);
        pos2(
            self.rng.range(178.0, right),
            self.rng.range(60.0, (self.size.y - 8.0).max(61.0)),
        )
    }

    fn random_button(&mut self) -> PointerButton {
        match self.rng.below(10) {
            0..=6 => PointerButton::Primary,
            7 | 8 => PointerButton::Secondary,
            _ => PointerButton::Middle,
        }
    }

    /// Move there, press and release, in one frame.
    fn click(&mut self, at: Pos2, button: PointerButton) {
        let press = |pressed| Event::PointerButton {
            pos: at,
            button,
            pressed,
            modifiers: Modifiers::NONE,
        };
        self.frame([Event::PointerMoved(at), press(true), press(false)]);
    }

    /// Press at `from`, move to `to` in one to three frames, release there.
    fn drag(&mut self, from: Pos2, to: Pos2, button: PointerButton, modifiers: Modifiers) {
        let moves = 1 + self.rng.below(3);
        let press = |pos, pressed| Event::PointerButton {
            pos,
            button,
            pressed,
            modifiers,
        };
        self.frame([
            Event::ModifiersChanged(modifiers),
            Event::PointerMoved(from),
            press(from, true),
        ]);
        for i in 1..=moves {
            let t = i as f32 / moves as f32;
            let jitter = vec2(self.rng.range(-6.0, 6.0), self.rng.range(-6.0, 6.0));
            let at = if i == moves {
                to
            } else {
                from.lerp(to, t) + jitter
            };
            let mut events = vec![Event::PointerMoved(at)];
            if i == moves {
                events.push(press(to, false));
                events.push(Event::ModifiersChanged(Modifiers::NONE));
                if self.rng.chance(30) {
                    events.push(Event::PointerGone);
                }
            }
            self.frame(events);
        }
    }

    /// Press and release a key (with modifiers) in one frame.
    fn key(&mut self, key: Key, modifiers: Modifiers) {
        let event = |pressed| Event::Key {
            key,
            physical_key: None,
            pressed,
            repeat: false,
            modifiers,
        };
        self.frame([
            Event::ModifiersChanged(modifiers),
            event(true),
            event(false),
            Event::ModifiersChanged(Modifiers::NONE),
        ]);
    }

    /// One random action.
    fn act(&mut self) {
        // A file dialog (opened by a click that reached a "…" button after
        // all, as the layout moved) is closed unanswered: a run must not
        // write files where the tests run. Its Cancel is the one on the row
        // of its "File name" (a loading file or a background build has a
        // Cancel of its own).
        if let Some(cancel) = self.harness.query_by_label("File name").and_then(|name| {
            let row = name.rect().center().y;
            self.harness.query_all_by_label("Cancel").min_by(|a, b| {
                let off = |node: &egui_kittest::Node<'_>| (node.rect().center().y - row).abs();
                off(a).total_cmp(&off(b))
            })
        }) {
            cancel.click();
            self.log("close the file dialog");
            self.step();
            return;
        }
        match self.rng.below(100) {
            0..=15 => {
                if let Some(at) = self.safe_point() {
                    let button = self.random_button();
                    self.log(&format!("click {button:?} at {at:?}"));
                    self.click(at, button);
                }
            }
            16..=18 => {
                let at = self.viewport_point();
                self.log(&format!("double-click at {at:?}"));
                let press = |pressed| Event::PointerButton {
                    pos: at,
                    button: PointerButton::Primary,
                    pressed,
                    modifiers: Modifiers::NONE,
                };
                self.frame([
                    Event::PointerMoved(at),
                    press(true),
                    press(false),
                    press(true),
                    press(false),
                ]);
            }
            19..=33 => {
                let from = self.viewport_point();
                let far = self.rng.chance(15);
                let reach = if far { 2000.0 } else { 250.0 };
                let to = from + vec2(self.rng.range(-reach, reach), self.rng.range(-reach, reach));
                let button = self.random_button();
                let modifiers = if self.rng.chance(20) {
                    Modifiers::SHIFT
                } else {
                    Modifiers::NONE
                };
                self.log(&format!(
                    "drag {button:?} {modifiers:?} in the view {from:?} -> {to:?}"
                ));
                self.drag(from, to, button, modifiers);
            }
            34..=43 => {
                let widgets: Vec<Widget> = self
                    .widgets()
                    .into_iter()
                    .filter(|w| !w.avoided())
                    .collect();
                if !widgets.is_empty() {
                    let w = &widgets[self.rng.below(widgets.len())];
                    let from = w.rect.center();
                    let to =
                        from + vec2(self.rng.range(-300.0, 300.0), self.rng.range(-80.0, 80.0));
                    let desc = format!("drag widget {:?} {:?} -> {to:?}", w.role, w.label);
                    self.log(&desc);
                    self.drag(from, to, PointerButton::Primary, Modifiers::NONE);
                }
            }
            44..=57 => {
                let widgets: Vec<Widget> = self
                    .widgets()
                    .into_iter()
                    .filter(|w| !w.avoided())
                    .collect();
                if !widgets.is_empty() {
                    let w = &widgets[self.rng.below(widgets.len())];
                    let at = w.rect.center();
                    let desc = format!("click widget {:?} {:?} at {at:?}", w.role, w.label);
                    self.log(&desc);
                    self.click(at, PointerButton::Primary);
                }
            }
            58..=67 => self.type_extreme_text(),
            68..=70 => self.set_extreme_value(),
            71..=82 => {
                let mut key = *self.rng.pick(PLAIN_KEYS);
                if matches!(key, Key::Enter | Key::Space) && self.avoided_widget_focused() {
                    key = Key::Escape;
                }
                self.log(&format!("key {key:?}"));
                self.key(key, Modifiers::NONE);
            }
            83..=87 => {
                let (key, modifiers) = match self.rng.below(6) {
                    0 | 1 => (Key::Z, Modifiers::COMMAND),
                    2 => (Key::Z, Modifiers::COMMAND | Modifiers::SHIFT),
                    3 => (Key::A, Modifiers::COMMAND),
                    _ => (*self.rng.pick(&TOPIC_KEYS), Modifiers::COMMAND),
                };
                self.log(&format!("key {modifiers:?} {key:?}"));
                self.key(key, modifiers);
            }
            88..=94 => {
                let at = if self.rng.chance(70) {
                    self.viewport_point()
                } else {
                    pos2(
                        self.rng.range(0.0, self.size.x),
                        self.rng.range(0.0, self.size.y),
                    )
                };
                let scale = *self.rng.pick(&[1.0, 10.0, 200.0, 1e5]);
                let delta = vec2(self.rng.range(-scale, scale), self.rng.range(-scale, scale));
                let unit = *self.rng.pick(&[
                    MouseWheelUnit::Point,
                    MouseWheelUnit::Line,
                    MouseWheelUnit::Page,
                ]);
                let modifiers = if self.rng.chance(20) {
                    Modifiers::COMMAND
                } else {
                    Modifiers::NONE
                };
                self.log(&format!("wheel {unit:?} {delta:?} {modifiers:?} at {at:?}"));
                self.frame([
                    Event::PointerMoved(at),
                    Event::MouseWheel {
                        unit,
                        delta,
                        phase: TouchPhase::Move,
                        source: MouseWheelSource::Wheel,
                        modifiers,
                    },
                ]);
            }
            95 => {
                let at = self.viewport_point();
                let factor = *self.rng.pick(&[0.01, 0.5, 0.9, 1.1, 2.0, 100.0]);
                self.log(&format!("pinch zoom {factor} at {at:?}"));
                self.frame([Event::PointerMoved(at), Event::Zoom(factor)]);
            }
            96 => {
                let file = self.files[self.rng.below(self.files.len())].clone();
                self.log(&format!("drop file {}", file.display()));
                self.harness
                    .input_mut()
                    .dropped_files
                    .push(std::sync::Arc::new(DroppedPath(file)));
                self.step();
            }
            97 => {
                let size = vec2(
                    *self.rng.pick(&[1.0, 16.0, 120.0, 400.0, 1100.0]),
                    *self.rng.pick(&[1.0, 16.0, 90.0, 300.0, 700.0]),
                );
                self.log(&format!("resize the window to {size:?}"));
                self.size = size;
                self.harness.set_size(size);
                self.step();
            }
            _ => {
                let at = pos2(
                    self.rng.range(0.0, self.size.x),
                    self.rng.range(0.0, self.size.y),
                );
                self.log(&format!("hover at {at:?}"));
                self.frame([Event::PointerMoved(at)]);
            }
        }
    }

    /// Keeps the meshes small enough for a test's time (see
    /// [`MAX_SPHERE_BUDGET`] and [`MAX_SUBDIVISION_FACES`]), the way a user
    /// who waits would pick a smaller size.
    fn keep_meshes_small(&mut self) {
        let smaller = 4 + self.rng.next() % (MAX_SPHERE_BUDGET - 4);
        let app = self.harness.state_mut();
        let sphere = app.topic_mut::<SphereTopic>();
        let mut note = None;
        if sphere.state.budget > MAX_SPHERE_BUDGET {
            note = Some(format!(
                "(sphere budget {} lowered to {smaller})",
                sphere.state.budget
            ));
            sphere.state.budget = smaller;
            sphere.replan();
        }
        let sub = app.topic_mut::<SubdivisionTopic>();
        while sub.state.level > 0
            && sub
                .planned_faces()
                .is_some_and(|f| f > MAX_SUBDIVISION_FACES)
        {
            sub.state.level -= 1;
            note = Some(format!(
                "(subdivision level lowered to {})",
                sub.state.level
            ));
        }
        if let Some(note) = note {
            self.log(&note);
        }
    }

    /// The ray topic refuses scenes its f32 views cannot draw (see
    /// [`fits_f32`]): whatever was typed or dragged, the scene still fits.
    fn assert_ray_scene_in_f32(&self) {
        let q = *self.harness.state().topic::<RayTopic>().query();
        assert!(
            fits_f32(&q),
            "after {} actions the ray scene does not fit f32: {q:?}",
            self.sent
        );
    }

    /// Click a number box or text field, select everything and type an
    /// extreme value, then commit it (Enter, or a click elsewhere).
    fn type_extreme_text(&mut self) {
        let widgets: Vec<Widget> = self
            .widgets()
            .into_iter()
            .filter(|w| w.takes_text() && !w.avoided())
            .collect();
        if widgets.is_empty() {
            return;
        }
        let w = &widgets[self.rng.below(widgets.len())];
        let at = w.rect.center();
        let text = if self.rng.chance(25) {
            // An ordinary number now and then, so that values really change
            // (small: as a sphere budget, each one rebuilds and compares).
            (1 + self.rng.next() % 5_000).to_string()
        } else {
            (*self.rng.pick(self.texts)).to_owned()
        };
        let commit_with_enter = self.rng.chance(75);
        let desc = format!(
            "type {text:?} into {:?} {:?} at {at:?}{}",
            w.role,
            w.label,
            if commit_with_enter {
                ", Enter"
            } else {
                ", click away"
            }
        );
        self.log(&desc);
        self.click(at, PointerButton::Primary);
        let select_all = |pressed| Event::Key {
            key: Key::A,
            physical_key: None,
            pressed,
            repeat: false,
            modifiers: Modifiers::COMMAND,
        };
        self.frame([
            Event::ModifiersChanged(Modifiers::COMMAND),
            select_all(true),
            select_all(false),
            Event::ModifiersChanged(Modifiers::NONE),
            Event::Text(text),
        ]);
        if commit_with_enter {
            self.key(Key::Enter, Modifiers::NONE);
        } else {
            let away = self.viewport_point();
            self.click(away, PointerButton::Primary);
        }
    }

    /// Set a number widget to an extreme value the way assistive technology
    /// does (no typing, no clamping by the text parser).
    fn set_extreme_value(&mut self) {
        let value = *self.rng.pick(EXTREME_VALUES);
        let choice = self.rng.next();
        let label = {
            let root = self.harness.root();
            let numeric: Vec<_> = root
                .children_recursive()
                .filter(|n| {
                    let n = n.accesskit_node();
                    matches!(n.role(), Role::SpinButton | Role::Slider)
                        && !n.is_hidden()
                        && !n.is_disabled()
                        && !avoided(&n.label().unwrap_or_default())
                })
                .collect();
            if numeric.is_empty() {
                return;
            }
            let node = &numeric[(choice % numeric.len() as u64) as usize];
            node.set_value_accesskit(value);
            node.accesskit_node().label().unwrap_or_default()
        };
        self.log(&format!("set {label:?} to {value} (accessibility)"));
        self.step();
    }

    /// The app answers and nothing on screen or in a topic is NaN or infinite.
    fn check(&mut self) {
        if self.size != SIZE {
            self.size = SIZE;
            self.harness.set_size(SIZE);
            self.step();
        }
        for name in self.harness.unnamed_widgets() {
            self.unnamed
                .insert(format!("{}: {name}", self.harness.state().topic_id()));
        }
        // The app still answers: Ctrl+N brings this monkey's topic back.
        let key = TOPIC_KEYS[self.topic_index];
        self.key(key, Modifiers::COMMAND);
        let now = self.harness.state().topic_id();
        assert_eq!(
            now,
            self.topic,
            "Ctrl+{} did not select {}",
            self.topic_index + 1,
            self.topic
        );
        let sent = self.sent;
        let app = self.harness.state_mut();
        for (what, camera) in cameras(app) {
            assert_camera_finite(&camera, &format!("{what} camera after {sent} actions"));
        }
        assert_app_finite(self.harness.state(), sent);
    }

    /// Sends `goal` actions while the topic is on screen, checking as it goes.
    fn run(&mut self, goal: usize) {
        self.send(goal);
        self.report();
    }

    /// On to `topic` (the soak run moves one monkey through every topic).
    fn retarget(&mut self, topic: &'static str) {
        self.topic_index = topic_ids()
            .iter()
            .position(|t| *t == topic)
            .expect("a topic id");
        self.topic = topic;
        self.on_topic = 0;
    }

    /// Actions until `goal` of them were on the monkey's topic, checked
    /// every [`CHECK_EVERY`].
    fn send(&mut self, goal: usize) {
        while self.on_topic < goal {
            if self.harness.state().topic_id() != self.topic {
                // A random Ctrl+N or click left the topic: come back.
                let key = TOPIC_KEYS[self.topic_index];
                self.key(key, Modifiers::COMMAND);
            }
            self.act();
            self.keep_meshes_small();
            self.assert_ray_scene_in_f32();
            self.sent += 1;
            if self.harness.state().topic_id() == self.topic {
                self.on_topic += 1;
            }
            if self.sent.is_multiple_of(CHECK_EVERY) {
                self.check();
                let (topic, sent) = (self.topic, self.sent);
                if let Some(soak) = &mut self.soak {
                    soak.sample(topic, sent);
                }
            }
        }
        self.check();
    }

    /// The widgets that lacked a name, and what was sent.
    fn report(&self) {
        if !self.unnamed.is_empty() {
            eprintln!(
                "input widgets without an accessible name on the {} topic:\n  {}",
                self.topic,
                self.unnamed
                    .iter()
                    .cloned()
                    .collect::<Vec<_>>()
                    .join("\n  ")
            );
        }
        eprintln!(
            "{}: {} actions ({} on the topic), seed {:#x}",
            self.topic, self.sent, self.on_topic, self.seed
        );
    }
}

/// Every topic's 3D view camera.
fn cameras(app: &mut GfxApp) -> Vec<(&'static str, OrbitCamera)> {
    let mut out = vec![
        ("viewer", app.topic::<MeshViewer>().viewport.camera),
        ("ray", app.topic::<RayTopic>().viewport.camera),
        ("sphere", app.topic::<SphereTopic>().viewport.camera),
        (
            "subdivision",
            app.topic::<SubdivisionTopic>().viewport.camera,
        ),
        (
            "subdivision B",
            app.topic::<SubdivisionTopic>().viewport_b.camera,
        ),
    ];
    if let Some(viewport) = app.current_viewport_mut() {
        out.push(("current", viewport.camera()));
    }
    out
}

fn assert_camera_finite(camera: &OrbitCamera, what: &str) {
    assert!(
        camera.target.is_finite()
            && camera.yaw.is_finite()
            && camera.pitch.is_finite()
            && camera.distance.is_finite()
            && camera.distance > 0.0
            && camera.fov_y.is_finite(),
        "{what}: {camera:?}"
    );
    for aspect in [0.5, 1.0, 2.0] {
        assert!(
            camera.clip_from_world(aspect).is_finite(),
            "{what}: the projection is not finite: {camera:?}"
        );
    }
}

fn assert_points_finite<'a>(points: impl IntoIterator<Item = &'a glam::Vec3>, what: &str) {
    if let Some((i, p)) = points.into_iter().enumerate().find(|(_, p)| !p.is_finite()) {
        panic!("{what}: point {i} is {p}");
    }
}

/// What each topic hands its 3D view, and the numbers it shows, are finite.
fn assert_app_finite(app: &GfxApp, sent: usize) {
    let at = format!("after {sent} actions");
    assert_points_finite(
        app.topic::<MeshViewer>().mesh().positions(),
        &format!("viewer mesh {at}"),
    );

    let q = app.topic::<RayTopic>().query();
    assert!(
        q.eye.is_finite()
            && q.direction.is_finite()
            && q.centre.is_finite()
            && q.radius.is_finite(),
        "ray query {at}: {q:?}"
    );
    assert!(q.validate().is_ok(), "ray query {at} is invalid: {q:?}");
    // The 3D view draws the scene in f32.
    assert!(
        fits_f32(q),
        "ray scene {at} does not fit the 3D view's f32: {q:?}"
    );
    let far = app.topic::<RayTopic>().state().far_distance_radii;
    assert!(far.is_finite() && far > 0.0, "ray far distance {at}: {far}");
    for p in app.topic::<RayTopic>().section_handles() {
        assert!(p.x.is_finite() && p.y.is_finite(), "ray handle {at}: {p:?}");
    }
    if let Some(hit) = app.topic::<RayTopic>().intersection() {
        let quad = hit.quadratic;
        assert!(
            quad.a.is_finite() && quad.b.is_finite() && quad.c.is_finite(),
            "ray quadratic {at}: {quad:?}"
        );
        if let Some(h) = hit.hit {
            assert!(
                h.t.is_finite() && h.point.is_finite() && h.normal.is_finite(),
                "ray hit {at}: {h:?}"
            );
        }
    }

    let sphere = app.topic::<SphereTopic>();
    if let Some(shown) = &sphere.shown
        && let Some(mesh) = &shown.mesh
    {
        assert_points_finite(mesh.positions(), &format!("sphere mesh {at}"));
        assert_points_finite(&shown.new_vertices, &format!("sphere new vertices {at}"));
    }

    let sub = app.topic::<SubdivisionTopic>();
    assert!(
        sub.state.params.tension.is_finite(),
        "subdivision tension {at}: {}",
        sub.state.params.tension
    );
    let stripes = sub.state.stripes;
    assert!(
        stripes.is_finite() && stripes > 0.0,
        "subdivision zebra stripes {at}: {stripes}"
    );
    assert!(
        sub.state.level <= gfxlab::state::subdivision::MAX_LEVEL,
        "subdivision level {at}: {}",
        sub.state.level
    );
    for (v, rule) in &sub.state.params.rules.entries {
        for stencil in [&rule.straight, &rule.diagonal] {
            let all = std::iter::once(&stencil.centre)
                .chain(&stencil.q)
                .chain(&stencil.r);
            for w in all {
                assert!(w.is_finite(), "subdivision valence-{v} weight {at}: {w}");
            }
        }
    }
    assert_points_finite(
        sub.input.mesh.positions(),
        &format!("subdivision input {at}"),
    );
    for (what, built) in [("shown", &sub.built), ("compared", &sub.compare_built)] {
        let Some(built) = built else { continue };
        if let Some(mesh) = &built.mesh {
            assert_points_finite(mesh.positions(), &format!("subdivision {what} mesh {at}"));
        }
        assert_points_finite(
            built.extraordinary.iter().map(|(p, _)| p),
            &format!("subdivision {what} markers {at}"),
        );
        assert_points_finite(
            built.net.iter().flatten(),
            &format!("subdivision {what} control net {at}"),
        );
    }
}

fn monkey(topic: &'static str) {
    let start = std::time::Instant::now();
    let mut monkey = Monkey::new(topic, seed(), EXTREME_TEXT);
    monkey.run(events_for(topic));
    eprintln!("{topic}: {:.1} s", start.elapsed().as_secs_f64());
}

/// The soak run (`scripts/soak`; not part of the test command): one app,
/// the monkey moving through the topics 500 actions at a time until it has
/// sent `GFXLAB_MONKEY_EVENTS` in all, with memory and frame times sampled
/// into `GFXLAB_MONKEY_SOAK`.
#[test]
#[ignore = "the soak run: scripts/soak"]
fn soak() {
    let total = std::env::var("GFXLAB_MONKEY_EVENTS")
        .ok()
        .and_then(|n| n.trim().parse().ok())
        .unwrap_or(100_000_usize);
    let topics = topic_ids();
    let first = *topics.first().expect("a topic");
    let mut monkey = Monkey::new(first, seed(), EXTREME_TEXT);
    assert!(
        monkey.soak.is_some(),
        "GFXLAB_MONKEY_SOAK names the file for the samples"
    );
    for topic in topics.iter().cycle() {
        if monkey.sent >= total {
            break;
        }
        monkey.retarget(topic);
        monkey.send(500);
    }
    monkey.report();
}

#[test]
fn monkey_viewer() {
    monkey("viewer");
}

#[test]
fn monkey_ray() {
    monkey("ray");
}

#[test]
fn monkey_sphere() {
    monkey("sphere");
}

#[test]
fn monkey_subdivision() {
    monkey("subdivision");
}

#[test]
fn the_monkey_covers_every_topic() {
    assert_eq!(topic_ids(), ["viewer", "ray", "sphere", "subdivision"]);
    let ids: Vec<&str> = EVENTS_PER_TOPIC.iter().map(|(t, _)| *t).collect();
    assert_eq!(ids, topic_ids());
    assert!(EVENTS_PER_TOPIC.iter().map(|(_, n)| n).sum::<usize>() >= 10_000);
    // The generator is deterministic: a seed replays the same actions.
    let mut a = Rng::new(DEFAULT_SEED);
    let mut b = Rng::new(DEFAULT_SEED);
    assert!((0..1000).all(|_| a.next() == b.next()));
}

// ------------------------------------------- what the monkey found so far ---

#[test]
fn a_far_panned_camera_zoomed_in_stays_finite() {
    let mut camera = OrbitCamera::default();
    camera.zoom_toward(1e9, None);
    for _ in 0..40 {
        camera.pan(glam::Vec2::new(3000.0, 0.0), 500.0);
    }
    camera.zoom_toward(1e-12, None);
    assert!(
        camera.view_from_world().is_finite() && camera.sanitized().view_from_world().is_finite(),
        "{camera:?}"
    );
}

/// The app at its first frame on `topic`.
fn started_on(topic: &str, size: Vec2) -> egui_kittest::Harness<'static, GfxApp> {
    let state = AppState {
        topic: topic.to_owned(),
        ..AppState::default()
    };
    let mut harness = app_harness(state, size);
    harness.step();
    harness
}

/// Found by the monkey: an eye at y = 1e308 (a finite f64) was accepted and
/// the 3D view drew it at infinity in f32. Such an edit is refused with the
/// reason, and the scene stays as it was.
#[test]
fn a_ray_scene_too_large_for_f32_is_refused() {
    let mut harness = started_on("ray", vec2(800.0, 900.0));
    // The scene fields: E (x, y, z), D (x, y, z), C (x, y, z), r.
    let eye_y = harness
        .root()
        .children_recursive()
        .filter(|n| {
            let n = n.accesskit_node();
            n.role() == Role::SpinButton && n.label().as_deref() == Some("Eye E, y")
        })
        .map(|n| n.rect().center())
        .next()
        .expect("the eye's y field");
    let press = |pressed| Event::PointerButton {
        pos: eye_y,
        button: PointerButton::Primary,
        pressed,
        modifiers: Modifiers::NONE,
    };
    harness
        .input_mut()
        .events
        .extend([Event::PointerMoved(eye_y), press(true), press(false)]);
    harness.step();
    let key = |key, pressed, modifiers| Event::Key {
        key,
        physical_key: None,
        pressed,
        repeat: false,
        modifiers,
    };
    harness.input_mut().events.extend([
        key(Key::A, true, Modifiers::COMMAND),
        key(Key::A, false, Modifiers::COMMAND),
        Event::Text("1e308".to_owned()),
    ]);
    harness.step();
    harness.input_mut().events.extend([
        key(Key::Enter, true, Modifiers::NONE),
        key(Key::Enter, false, Modifiers::NONE),
    ]);
    harness.step();
    harness.step();
    let q = *harness.state().topic::<RayTopic>().query();
    assert!(fits_f32(&q), "the 3D view gets infinite coordinates: {q:?}");
    assert_eq!(
        q,
        gfxlab_core::ray_sphere::Preset::OutsideHit.query(),
        "the scene is unchanged"
    );
    let reason = harness
        .root()
        .children_recursive()
        .filter_map(|n| {
            let n = n.accesskit_node();
            n.label().or_else(|| n.value())
        })
        .find(|l| l.starts_with("That change was not applied"))
        .expect("the refusal is shown");
    assert!(
        reason.contains("eye point E") && reason.contains("1e308") && reason.contains("1e15"),
        "{reason}"
    );
}

/// Found by the monkey: seed 3's 1,455th action on the ray topic (an eye at
/// z = 3.5e38 after other edits) gave the f(t) plot bounds of zero width and
/// `egui_plot`'s "Bad final plot bounds" assertion fired. Such a scene is now
/// refused (see `a_ray_scene_too_large_for_f32_is_refused`) and the plot
/// checks its window (`plot_window`).
#[test]
fn ray_seed_3_does_not_trip_the_plot() {
    Monkey::new("ray", 3, EXTREME_TEXT).run(1_460);
}

/// Steps the app until the sphere topic's background build is done.
fn wait_for_sphere(harness: &mut Harness<'_, GfxApp>) {
    gfxlab_tests::step_while_busy(
        harness,
        |app| app.topic::<SphereTopic>().is_busy(),
        "the sphere",
    );
}

/// Found by the monkey: the sphere topic built the step-through's split
/// stage on the UI thread at any size (at the slider's largest budget, level
/// 9 with 5.2 million triangles, one frame took over a second). Large split
/// stages are built on the worker now, the previous mesh staying on screen.
#[test]
fn the_split_stage_of_a_huge_sphere_is_built_in_the_background() {
    let mut harness = started_on("sphere", SIZE);
    let before = harness
        .state()
        .topic::<SphereTopic>()
        .shown
        .as_ref()
        .map(|s| s.spec)
        .expect("the default sphere is shown");
    // What the budget slider at its right end and "1. split on the flat faces" do.
    let sphere = harness.state_mut().topic_mut::<SphereTopic>();
    sphere.state.budget = 10_000_000;
    sphere.state.stage = gfxlab::state::sphere::Stage::Split;
    sphere.replan();
    harness.step();
    let sphere = harness.state().topic::<SphereTopic>();
    assert!(sphere.is_busy(), "the split stage is left to the worker");
    assert_eq!(
        sphere.shown.as_ref().map(|s| s.spec),
        Some(before),
        "the previous mesh stays on screen meanwhile"
    );
    wait_for_sphere(&mut harness);
    let shown = harness
        .state()
        .topic::<SphereTopic>()
        .shown
        .as_ref()
        .expect("a mesh");
    assert_eq!(
        shown.spec,
        gfxlab_core::tessellation::SphereSpec::Split {
            base: gfxlab_core::tessellation::Base::Icosahedron,
            level: 9
        }
    );
    assert_eq!(shown.stage, gfxlab::state::sphere::Stage::Split);
    assert_eq!(shown.metrics.faces, 20 * 4_u64.pow(9));
}

/// Found by the monkey: every budget change near 10 million triangles
/// started another thread, and the replaced builds ran to the end (twelve
/// changes left 13 threads and 3.2 GB). One worker builds the newest request
/// only: replaced builds stop at their next check (the worker's own tests),
/// queued ones are skipped. The worker is held while the twelve changes
/// come, standing for a build slower than the frames at any machine's speed.
#[test]
fn replaced_sphere_builds_are_skipped_not_piled_up() {
    use gfxlab_core::tessellation::{Base, Method, SphereSpec};
    let mut harness = started_on("sphere", SIZE);
    harness
        .state_mut()
        .topic_mut::<SphereTopic>()
        .hold_builds(true);
    let bases = [Base::Icosahedron, Base::Octahedron];
    for change in 0..12 {
        let sphere = harness.state_mut().topic_mut::<SphereTopic>();
        sphere.state.method = Method::Split(bases[change % 2]);
        sphere.state.budget = 10_000_000;
        sphere.state.stage = gfxlab::state::sphere::Stage::Split;
        sphere.replan();
        harness.step();
        assert!(
            harness.state().topic::<SphereTopic>().is_busy(),
            "change {change} waits for the worker"
        );
    }
    assert_eq!(harness.state().topic::<SphereTopic>().builds_started(), 0);
    harness
        .state_mut()
        .topic_mut::<SphereTopic>()
        .hold_builds(false);
    wait_for_sphere(&mut harness);
    let sphere = harness.state().topic::<SphereTopic>();
    assert_eq!(
        sphere.builds_started(),
        1,
        "of 12 requests only the newest was built"
    );
    assert_eq!(
        sphere.shown.as_ref().map(|s| s.spec),
        Some(SphereSpec::Split {
            base: Base::Octahedron,
            level: 10
        }),
        "the last request is what is shown"
    );
}

/// Cancel keeps the mesh on screen and does not start the build again.
#[test]
fn cancelling_a_sphere_build_keeps_the_mesh_on_screen() {
    let mut harness = started_on("sphere", SIZE);
    let sphere = harness.state_mut().topic_mut::<SphereTopic>();
    let before = sphere.shown.as_ref().map(|s| s.spec);
    sphere.state.method =
        gfxlab_core::tessellation::Method::Split(gfxlab_core::tessellation::Base::Octahedron);
    sphere.state.budget = 10_000_000;
    sphere.replan();
    harness.step();
    assert!(harness.state().topic::<SphereTopic>().is_busy());
    harness.get_by_label("Cancel").click();
    harness.step();
    harness.step();
    let sphere = harness.state().topic::<SphereTopic>();
    assert!(!sphere.is_busy(), "cancelled, and not started again");
    assert_eq!(sphere.shown.as_ref().map(|s| s.spec), before);
    harness.get_by_label_contains("Building was cancelled: the view still shows");
    // A later change builds again.
    let sphere = harness.state_mut().topic_mut::<SphereTopic>();
    sphere.state.budget = 2000;
    sphere.replan();
    harness.step();
    assert!(
        !harness.state().topic::<SphereTopic>().is_busy(),
        "small meshes are built at once"
    );
    assert_ne!(
        harness
            .state()
            .topic::<SphereTopic>()
            .shown
            .as_ref()
            .map(|s| s.spec),
        before
    );
}
