//! The shell: topic list on the left, the topic's central view, its controls
//! on the right; menus, shortcuts, file opening, notices, themes and saved state.

use std::path::PathBuf;
use std::sync::mpsc;

use egui::{Color32, RichText};

use crate::notices::Notices;
use crate::topic::{Topic, TopicContext};
use crate::topics::ray::{RayState, RayTopic};
use crate::topics::sphere::{SphereState, SphereTopic};
use crate::topics::subdivision::{SubdivisionState, SubdivisionTopic};
use crate::topics::viewer::{MeshViewer, ViewerState};

/// Light or dark look, for the UI and the viewport background.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum ThemeChoice {
    #[default]
    Dark,
    Light,
}

impl ThemeChoice {
    pub fn egui_theme(self) -> egui::Theme {
        match self {
            Self::Dark => egui::Theme::Dark,
            Self::Light => egui::Theme::Light,
        }
    }

    pub fn viewport_background(self) -> Color32 {
        match self {
            Self::Dark => Color32::from_rgb(30, 32, 38),
            Self::Light => Color32::from_rgb(236, 237, 240),
        }
    }
}

/// Everything saved between runs (window size is saved by eframe itself).
#[derive(Clone, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct AppState {
    pub theme: ThemeChoice,
    /// Id of the topic that was open.
    pub topic: String,
    pub viewer: ViewerState,
    pub ray: RayState,
    pub sphere: SphereState,
    pub subdivision: SubdivisionState,
}

/// The topic ids in list order.
pub const TOPIC_IDS: &[&str] = &["viewer", "ray", "sphere", "subdivision"];

/// Files up to this size load on the UI thread (instantly); larger ones on a
/// worker thread with a progress notice and a Cancel button.
const SYNC_LOAD_LIMIT: u64 = 16 * 1024 * 1024;

enum Background {
    Dialog(mpsc::Receiver<Option<PathBuf>>),
    Load {
        path: PathBuf,
        receiver: mpsc::Receiver<Result<gfxlab_core::Mesh, String>>,
    },
}

/// The state saved last time, or the defaults when there is none or it
/// cannot be read (a corrupt or older file never stops the app from starting).
pub fn restore_state(storage: Option<&dyn eframe::Storage>) -> AppState {
    storage
        .and_then(|storage| eframe::get_value::<AppState>(storage, eframe::APP_KEY))
        .unwrap_or_default()
}

pub struct GfxApp {
    theme: ThemeChoice,
    current: usize,
    viewer: MeshViewer,
    ray: RayTopic,
    sphere: SphereTopic,
    subdivision: SubdivisionTopic,
    notices: Notices,
    render_state: Option<egui_wgpu::RenderState>,
    background: Option<Background>,
    show_about: bool,
}

impl GfxApp {
    /// Called by eframe: restore the saved state if there is one.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        Self::from_state(
            &cc.egui_ctx,
            cc.wgpu_render_state.clone(),
            restore_state(cc.storage),
        )
    }

    /// Build the app from a given state (used by the headless renderer and tests too).
    pub fn from_state(
        ctx: &egui::Context,
        render_state: Option<egui_wgpu::RenderState>,
        state: AppState,
    ) -> Self {
        let (viewer, problem) = MeshViewer::new(state.viewer);
        let mut notices = Notices::default();
        if let Some(problem) = problem {
            notices.error(format!(
                "The mesh from last time could not be reopened. {problem}"
            ));
        }
        let (subdivision, problem) = SubdivisionTopic::new(state.subdivision);
        if let Some(problem) = problem {
            notices.error(format!(
                "The subdivision mesh from last time could not be reopened. {problem}"
            ));
        }
        if render_state.is_none() {
            notices.error(
                "No graphics adapter was found, so the 3D view is off. Everything else works.",
            );
        }
        let current = TOPIC_IDS
            .iter()
            .position(|id| *id == state.topic)
            .unwrap_or(0);
        ctx.set_theme(state.theme.egui_theme());
        Self {
            theme: state.theme,
            current,
            viewer,
            ray: RayTopic::new(&state.ray),
            sphere: SphereTopic::new(state.sphere),
            subdivision,
            notices,
            render_state,
            background: None,
            show_about: false,
        }
    }

    pub fn state(&self) -> AppState {
        AppState {
            theme: self.theme,
            topic: self.topic_id().to_owned(),
            viewer: self.viewer.state(),
            ray: self.ray.state(),
            sphere: self.sphere.state(),
            subdivision: self.subdivision.state(),
        }
    }

    pub fn topic_id(&self) -> &'static str {
        TOPIC_IDS.get(self.current).copied().unwrap_or("viewer")
    }

    /// Switch topic by id; false when no topic has that id.
    pub fn select_topic(&mut self, id: &str) -> bool {
        match TOPIC_IDS.iter().position(|t| *t == id) {
            Some(index) => {
                self.current = index;
                true
            }
            None => false,
        }
    }

    pub fn viewer(&self) -> &MeshViewer {
        &self.viewer
    }

    pub fn viewer_mut(&mut self) -> &mut MeshViewer {
        &mut self.viewer
    }

    pub fn notices(&self) -> &Notices {
        &self.notices
    }

    pub fn set_theme(&mut self, ctx: &egui::Context, theme: ThemeChoice) {
        self.theme = theme;
        ctx.set_theme(theme.egui_theme());
    }

    /// The topic at `index` in [`TOPIC_IDS`] order (one arm per topic as they are added).
    fn topic_mut(&mut self, index: usize) -> &mut dyn Topic {
        match TOPIC_IDS.get(index).copied() {
            Some("ray") => &mut self.ray,
            Some("sphere") => &mut self.sphere,
            Some("subdivision") => &mut self.subdivision,
            _ => &mut self.viewer,
        }
    }

    /// The 3D view of the topic on screen, if it has one.
    pub fn current_viewport_mut(&mut self) -> Option<&mut crate::viewport::Viewport> {
        let current = self.current;
        self.topic_mut(current).viewport_mut()
    }

    pub fn ray(&self) -> &RayTopic {
        &self.ray
    }

    pub fn ray_mut(&mut self) -> &mut RayTopic {
        &mut self.ray
    }

    pub fn sphere(&self) -> &SphereTopic {
        &self.sphere
    }

    pub fn sphere_mut(&mut self) -> &mut SphereTopic {
        &mut self.sphere
    }

    pub fn subdivision(&self) -> &SubdivisionTopic {
        &self.subdivision
    }

    pub fn subdivision_mut(&mut self) -> &mut SubdivisionTopic {
        &mut self.subdivision
    }

    fn topic_titles(&mut self) -> Vec<(&'static str, &'static str)> {
        (0..TOPIC_IDS.len())
            .map(|i| {
                let topic = self.topic_mut(i);
                (topic.title(), topic.summary())
            })
            .collect()
    }

    /// Open a file from disk into the viewer (small files at once, large ones
    /// in the background), or into the subdivision topic when it is on
    /// screen. A failure leaves the current mesh as it was.
    pub fn open_path(&mut self, path: PathBuf) {
        if self.topic_id() == "subdivision" {
            if let Err(message) = self.subdivision.open_path(&path) {
                self.notices.error(message);
            }
            return;
        }
        self.select_topic("viewer");
        let size = std::fs::metadata(&path).map_or(0, |m| m.len());
        if size <= SYNC_LOAD_LIMIT {
            if let Err(message) = self.viewer.open_path(&path) {
                self.notices.error(message);
            }
            return;
        }
        let (sender, receiver) = mpsc::channel();
        let worker_path = path.clone();
        std::thread::spawn(move || {
            let result = gfxlab_core::load_mesh_file(&worker_path)
                .map_err(|e| crate::topics::viewer::import_message(&e));
            // The receiver is gone when the user cancelled; nothing to do then.
            let _ = sender.send(result);
        });
        self.background = Some(Background::Load { path, receiver });
    }

    fn open_dialog(&mut self) {
        if self.background.is_some() {
            return;
        }
        let (sender, receiver) = mpsc::channel();
        std::thread::spawn(move || {
            let picked = rfd::FileDialog::new()
                .set_title("Open a mesh")
                .add_filter("Meshes (glTF, GLB, OBJ)", &["glb", "gltf", "obj"])
                .add_filter("All files", &["*"])
                .pick_file();
            let _ = sender.send(picked);
        });
        self.background = Some(Background::Dialog(receiver));
    }

    fn poll_background(&mut self, ctx: &egui::Context) {
        let Some(task) = self.background.take() else {
            return;
        };
        match task {
            Background::Dialog(receiver) => match receiver.try_recv() {
                Ok(Some(path)) => self.open_path(path),
                Ok(None) | Err(mpsc::TryRecvError::Disconnected) => {}
                Err(mpsc::TryRecvError::Empty) => {
                    self.background = Some(Background::Dialog(receiver));
                    ctx.request_repaint_after(std::time::Duration::from_millis(100));
                }
            },
            Background::Load { path, receiver } => match receiver.try_recv() {
                Ok(Ok(mesh)) => self
                    .viewer
                    .set_mesh(crate::topics::viewer::MeshSource::File(path), mesh),
                Ok(Err(message)) => self.notices.error(message),
                Err(mpsc::TryRecvError::Disconnected) => self.notices.error(format!(
                    "Loading {} stopped unexpectedly; the current mesh is unchanged.",
                    path.display()
                )),
                Err(mpsc::TryRecvError::Empty) => {
                    self.background = Some(Background::Load { path, receiver });
                    ctx.request_repaint_after(std::time::Duration::from_millis(50));
                }
            },
        }
    }

    fn handle_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        // One mesh is shown at a time: the last file dropped wins.
        let Some(file) = dropped.into_iter().last() else {
            return;
        };
        let path = file.path().to_path_buf();
        if path.is_file() {
            self.open_path(path);
            return;
        }
        let name = path.file_name().map_or_else(
            || "the dropped file".to_owned(),
            |n| n.to_string_lossy().into_owned(),
        );
        let into_subdivision = self.topic_id() == "subdivision";
        if !into_subdivision {
            self.select_topic("viewer");
        }
        match file.bytes() {
            Ok(bytes) => {
                let opened = if into_subdivision {
                    self.subdivision.open_bytes(&name, &bytes)
                } else {
                    self.viewer.open_bytes(&name, &bytes)
                };
                if let Err(message) = opened {
                    self.notices.error(message);
                }
            }
            Err(reason) => self.notices.error(format!("cannot open {name}: {reason}")),
        }
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        let open = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::O);
        let quit = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::Q);
        let theme = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::T);
        if ctx.input_mut(|i| i.consume_shortcut(&open)) {
            self.open_dialog();
        }
        if ctx.input_mut(|i| i.consume_shortcut(&quit)) {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        if ctx.input_mut(|i| i.consume_shortcut(&theme)) {
            let next = match self.theme {
                ThemeChoice::Dark => ThemeChoice::Light,
                ThemeChoice::Light => ThemeChoice::Dark,
            };
            self.set_theme(ctx, next);
        }
        // Ctrl+1 … Ctrl+9 pick a topic.
        let keys = [
            egui::Key::Num1,
            egui::Key::Num2,
            egui::Key::Num3,
            egui::Key::Num4,
            egui::Key::Num5,
        ];
        for (index, key) in keys.into_iter().enumerate().take(TOPIC_IDS.len()) {
            let shortcut = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, key);
            if ctx.input_mut(|i| i.consume_shortcut(&shortcut)) {
                self.current = index;
            }
        }
    }

    fn menu_ui(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui
                    .add(egui::Button::new("Open\u{2026}").shortcut_text("Ctrl+O"))
                    .clicked()
                {
                    self.open_dialog();
                }
                ui.menu_button("Built-in meshes", |ui| {
                    for asset in gfxlab_core::assets::ASSETS {
                        if ui.button(asset.title).clicked() {
                            self.select_topic("viewer");
                            if let Err(message) = self.viewer.open_asset(asset.id) {
                                self.notices.error(message);
                            }
                        }
                    }
                });
                ui.separator();
                if ui
                    .add(egui::Button::new("Quit").shortcut_text("Ctrl+Q"))
                    .clicked()
                {
                    ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
                }
            });
            ui.menu_button("View", |ui| {
                let ctx = ui.ctx().clone();
                if ui
                    .radio(self.theme == ThemeChoice::Dark, "Dark theme")
                    .clicked()
                {
                    self.set_theme(&ctx, ThemeChoice::Dark);
                }
                if ui
                    .radio(self.theme == ThemeChoice::Light, "Light theme")
                    .clicked()
                {
                    self.set_theme(&ctx, ThemeChoice::Light);
                }
                ui.label(RichText::new("Ctrl+T switches theme").small().weak());
            });
            ui.menu_button("Help", |ui| {
                if ui.button("About gfxlab").clicked() {
                    self.show_about = true;
                }
            });
        });
    }

    fn topic_list_ui(&mut self, ui: &mut egui::Ui) {
        ui.add_space(4.0);
        ui.label(RichText::new("gfxlab").heading().strong());
        ui.label(RichText::new("Advanced graphics, hands on").small().weak());
        ui.separator();
        ui.label(RichText::new("Topics").strong());
        for (index, (title, summary)) in self.topic_titles().into_iter().enumerate() {
            let response = ui
                .selectable_label(self.current == index, title)
                .on_hover_text(format!("{summary}\nCtrl+{}", index + 1));
            if response.clicked() {
                self.current = index;
            }
        }
        if let Some(Background::Load { path, .. }) = &self.background {
            ui.separator();
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label(format!(
                    "Loading {}",
                    path.file_name()
                        .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
                ));
            });
            if ui.button("Cancel").clicked() {
                self.background = None;
            }
        }
    }

    /// One frame of the whole app inside `ui` (the window's root, kittest's or
    /// the headless renderer's).
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.poll_background(&ctx);
        self.handle_dropped_files(&ctx);
        self.shortcuts(&ctx);

        egui::Panel::top("menu bar").show(ui, |ui| self.menu_ui(ui));
        egui::Panel::left("topics")
            .resizable(false)
            .exact_size(170.0)
            .show(ui, |ui| self.topic_list_ui(ui));

        let render_state = self.render_state.clone();
        let theme = self.theme;
        let current = self.current;
        let mut notices = std::mem::take(&mut self.notices);
        let central;
        {
            let topic = self.topic_mut(current);
            let mut cx = TopicContext {
                render_state: render_state.as_ref(),
                notices: &mut notices,
                theme,
            };
            egui::Panel::right("controls")
                .resizable(true)
                .default_size(320.0)
                .min_size(240.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| topic.controls_ui(ui, &mut cx));
                });
            central = egui::CentralPanel::no_frame()
                .show(ui, |ui| {
                    topic.central_ui(ui, &mut cx);
                })
                .response
                .rect;
        }
        // Notices float over the top of the central view.
        if !notices.list().is_empty() {
            let width = (central.width() - 24.0).clamp(200.0, 560.0);
            egui::Area::new(egui::Id::unique("notices"))
                .pivot(egui::Align2::CENTER_TOP)
                .fixed_pos(central.center_top() + egui::vec2(0.0, 10.0))
                .order(egui::Order::Foreground)
                .show(&ctx, |ui| {
                    ui.set_width(width);
                    notices.ui(ui);
                });
        }
        self.notices = notices;

        if self.show_about {
            egui::Window::new("About gfxlab")
                .collapsible(false)
                .resizable(false)
                .open(&mut self.show_about)
                .show(&ctx, |ui| {
                    ui.label(format!("gfxlab {}", env!("CARGO_PKG_VERSION")));
                    ui.label("An interactive companion to an Advanced Graphics exam: ray\u{2013}sphere intersection, sphere tessellation and interpolating subdivision.");
                });
        }
    }
}

impl eframe::App for GfxApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.frame_ui(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.state());
    }

    /// Save often: a crash loses at most a few seconds of view changes.
    fn auto_save_interval(&self) -> std::time::Duration {
        std::time::Duration::from_secs(5)
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;
    use crate::topics::viewer::{MeshSource, ViewerOptions};
    use crate::viewport::{OrbitCamera, Shading};

    #[derive(Default)]
    struct MemoryStorage(HashMap<String, String>);

    impl eframe::Storage for MemoryStorage {
        fn get_string(&self, key: &str) -> Option<String> {
            self.0.get(key).cloned()
        }

        fn set_string(&mut self, key: &str, value: String) {
            self.0.insert(key.to_owned(), value);
        }

        fn remove_string(&mut self, key: &str) {
            self.0.remove(key);
        }

        fn flush(&mut self) {}
    }

    fn custom_state() -> AppState {
        AppState {
            theme: ThemeChoice::Light,
            topic: "viewer".to_owned(),
            viewer: ViewerState {
                source: MeshSource::Asset("grid".to_owned()),
                options: ViewerOptions {
                    shading: Shading::Flat,
                    wireframe: false,
                    vertex_points: true,
                    face_normals: true,
                    ground_grid: false,
                },
                camera: Some(OrbitCamera {
                    target: glam::Vec3::new(0.5, -1.0, 2.0),
                    yaw: 1.0,
                    pitch: -0.3,
                    distance: 7.5,
                    ..OrbitCamera::default()
                }),
            },
            ray: RayState::default(),
            sphere: SphereState::default(),
            subdivision: custom_subdivision(),
        }
    }

    /// Edited rules, a finer level and other views must all come back.
    fn custom_subdivision() -> SubdivisionState {
        use crate::topics::subdivision::{SavedParams, View};
        use gfxlab_core::subdivision::{Preset, RuleSet, Scheme};
        let mut rules = RuleSet::preset(Preset::Kobbelt { omega: 0.7 });
        if let Some(rule) = rules.entries.get_mut(&5) {
            rule.straight.q[2] += 0.1;
        }
        SubdivisionState {
            source: MeshSource::Asset("patch_v5".to_owned()),
            level: 4,
            params: SavedParams {
                scheme: Scheme::Interpolating,
                tension: 0.05,
                rules,
            },
            view: View::Zebra,
            editor_open: true,
            editor_valence: 5,
            ..SubdivisionState::default()
        }
    }

    #[test]
    fn saved_state_comes_back_on_the_next_start() {
        let ctx = egui::Context::default();
        let mut app = GfxApp::from_state(&ctx, None, custom_state());
        let mut storage = MemoryStorage::default();
        eframe::App::save(&mut app, &mut storage);

        let restored = restore_state(Some(&storage));
        assert_eq!(restored, custom_state());
        let app = GfxApp::from_state(&ctx, None, restored);
        assert_eq!(app.viewer().source(), &MeshSource::Asset("grid".to_owned()));
        assert_eq!(
            app.viewer().viewport.camera,
            custom_state().viewer.camera.unwrap()
        );
        assert_eq!(ctx.theme(), egui::Theme::Light);
    }

    #[test]
    fn corrupt_saved_state_gives_the_defaults() {
        let mut storage = MemoryStorage::default();
        eframe::Storage::set_string(&mut storage, eframe::APP_KEY, "(theme: Purple, ".to_owned());
        assert_eq!(restore_state(Some(&storage)), AppState::default());
        assert_eq!(restore_state(None), AppState::default());
    }

    #[test]
    fn a_missing_file_from_last_time_falls_back_with_a_notice() {
        let ctx = egui::Context::default();
        let mut state = custom_state();
        state.viewer.source = MeshSource::File("/nonexistent/mesh.glb".into());
        let app = GfxApp::from_state(&ctx, None, state);
        assert_eq!(
            app.viewer().source(),
            &MeshSource::Asset(crate::topics::viewer::DEFAULT_ASSET.to_owned())
        );
        let texts: Vec<&str> = app
            .notices()
            .list()
            .iter()
            .map(|n| n.text.as_str())
            .collect();
        assert!(texts.iter().any(|t| t.contains("mesh.glb")), "{texts:?}");
        // The display options survive even when the file does not.
        assert_eq!(app.viewer().options, custom_state().viewer.options);
    }

    #[test]
    fn nonsense_camera_from_a_saved_state_is_sanitised() {
        let ctx = egui::Context::default();
        let mut state = custom_state();
        state.viewer.camera = Some(OrbitCamera {
            distance: f32::NAN,
            pitch: 9.0,
            ..OrbitCamera::default()
        });
        let app = GfxApp::from_state(&ctx, None, state);
        let camera = app.viewer().viewport.camera;
        assert!(camera.distance.is_finite() && camera.pitch < 1.6);
    }
}
