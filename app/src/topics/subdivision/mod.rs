//! Subdivision topic (exam part c): the interpolating 4-point quad scheme,
//! its extraordinary-vertex rules edited live, and Catmull–Clark beside it.

mod build;
mod dialogs;
mod panels;
pub mod practice_view;
mod spectrum;
mod stencil;
mod tune;

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};

use egui::Color32;
use gfxlab_core::Mesh;
use gfxlab_core::subdivision::{Params, Refiner, RuleSet, Scheme};
use glam::Vec3;

use crate::files::Dialog;
use crate::history::History;
use crate::meshes::{self, Input, MeshSource};
use crate::state::AppState;
use crate::state::subdivision::{
    Compare, DEFAULT_ASSET, DetailsTab, MAX_LEVEL, SavedParams, SubdivisionState, View,
};
use crate::topic::{OpensMeshes, Topic, TopicContext};
use crate::viewport::{
    Label, LineSet, Material, MeshColors, PointSet, Scene, SceneMesh, Shading, Surface, Viewport,
    Wireframe,
};
use crate::worker::LatestWorker;

pub use build::Built;
use build::{BuildKey, Request, build_in_background, build_with, planned};
use dialogs::FileResult;
pub use dialogs::encode_level;
pub use stencil::mirror_index;

/// Results up to this many faces are computed on the UI thread at once, so
/// edits update the surface while dragging: what both cores of a 2-core
/// machine do in about 16 ms (`edit_to_surface_large` in the subdivision
/// benchmark: prepare, refine with kept buffers, the plain mesh and its
/// normals took 14.2 ms for the torus's 160,000 faces, 9.4 ms for the
/// cube's 98,304).
const SYNC_FACES: u64 = 160_000;
/// Results above this many quads (twice as many triangles) are drawn from
/// shared vertices: smooth, without the wireframe (see
/// [`crate::viewport::EXPANDED_UP_TO`]).
pub const FULL_DRAW_UP_TO: u64 = crate::viewport::EXPANDED_UP_TO as u64 / 2;

/// How the view's shading draws on the GPU.
fn material(view: View, stripes: f32) -> Material {
    match view {
        View::Lit => Material::Lit,
        View::Zebra => Material::Zebra { stripes },
        View::Curvature => Material::Curvature { scale: 0.6 },
        View::Normals => Material::Normals,
    }
}

/// The editable model that undo/redo steps through.
pub type Edit = SavedParams;

pub struct SubdivisionTopic {
    pub state: SubdivisionState,
    pub input: Input,
    input_id: u64,
    pub built: Option<Built>,
    built_for: Option<BuildKey>,
    pub compare_built: Option<Built>,
    compare_for: Option<BuildKey>,
    /// Builds surfaces above [`SYNC_FACES`] faces, newest request only.
    worker: LatestWorker<Request, Result<Built, String>>,
    /// Levels the worker's build in progress has finished.
    progress: Arc<AtomicU32>,
    /// What the worker is building now.
    building: Option<BuildKey>,
    /// The level whose build the user cancelled, until something else is
    /// built.
    pub cancelled: Option<u32>,
    pub history: History<Edit>,
    pub viewport: Viewport,
    pub viewport_b: Viewport,
    /// Error from the last build, shown in the panel.
    pub build_error: Option<String>,
    pub(crate) editor: stencil::EditorState,
    pub(crate) spectrum: spectrum::SpectrumCache,
    pub(crate) path_text: String,
    /// Where the extraordinary-vertex markers of the main view were drawn
    /// last frame, with their valence.
    pub markers_on_screen: Vec<(egui::Pos2, usize)>,
    /// A file dialog and the work on its file (export, save or load rules).
    dialogs: Option<Dialog<FileResult>>,
    /// Buffers of the builds on the UI thread, kept between edits so that
    /// rebuilding while a weight is dragged allocates nothing (not saved).
    refiner: Refiner,
    /// A practice question's points, shown in the main view in place of
    /// the mesh while the practice panel is open on it.
    pub(crate) practice_scene: Option<practice_view::PracticeScene>,
    /// A practice question on the weights at one valence: the exam rule's
    /// surface on a patch around such a vertex, and the student's beside it.
    pub practice_rules: Option<practice_view::PracticeRules>,
    /// The stencil editor's Tune tab: the tuner's worker and its result.
    pub(crate) tune: tune::TuneJob,
}

fn next_input_id() -> u64 {
    use std::sync::atomic::AtomicU64;
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl SubdivisionTopic {
    /// Restore a saved state; a source that no longer loads falls back to the
    /// default mesh and the reason is returned for a notice.
    pub fn new(state: SubdivisionState) -> (Self, Option<String>) {
        let mut state = state;
        let mut problem = None;
        if state.params.to_params().validate().is_err() {
            state.params = SavedParams::default();
        }
        state.level = state.level.min(MAX_LEVEL);
        let input = match meshes::load_input(&state.source) {
            Ok(input) => input,
            Err(message) => {
                problem = Some(message);
                state.source = MeshSource::Asset(DEFAULT_ASSET.to_owned());
                state.camera = None;
                meshes::load_input(&state.source).unwrap_or_else(|_| Input {
                    source: state.source.clone(),
                    mesh: gfxlab_core::shapes::cube(),
                    paired: None,
                    skipped: None,
                })
            }
        };
        let mut viewport = Viewport::new(state.camera.unwrap_or_default());
        if state.camera.is_none() {
            viewport.request_frame();
        }
        let viewport_b = Viewport::new(viewport.camera());
        let progress = Arc::new(AtomicU32::new(0));
        (
            Self {
                state,
                input,
                input_id: next_input_id(),
                built: None,
                built_for: None,
                compare_built: None,
                compare_for: None,
                practice_rules: None,
                worker: LatestWorker::new("subdivision builder", {
                    let progress = Arc::clone(&progress);
                    move |(mesh, params, level): Request, checkpoint| {
                        let progress = Arc::clone(&progress);
                        async move {
                            progress.store(0, Ordering::Relaxed);
                            build_in_background(&mesh, &params, level, &checkpoint, &progress).await
                        }
                    }
                }),
                progress,
                building: None,
                cancelled: None,
                history: History::default(),
                viewport,
                viewport_b,
                build_error: None,
                editor: stencil::EditorState::default(),
                spectrum: spectrum::SpectrumCache::default(),
                path_text: String::new(),
                markers_on_screen: Vec::new(),
                dialogs: None,
                refiner: Refiner::new(),
                tune: tune::TuneJob::default(),
                practice_scene: None,
            },
            problem,
        )
    }

    /// The main view shows a practice question's points instead of the mesh.
    pub fn shows_practice_points(&self) -> bool {
        self.practice_scene.is_some()
    }

    pub fn state(&self) -> SubdivisionState {
        SubdivisionState {
            source: self.input.source.saved_or(DEFAULT_ASSET),
            camera: self.viewport.saved_camera(),
            ..self.state.clone()
        }
    }

    pub fn params(&self) -> Params {
        self.state.params.to_params()
    }

    /// The parameters of the student's rule, shown as view B after the
    /// working of a weights question is shown.
    fn practice_b(&self) -> Option<&Params> {
        self.practice_rules.as_ref()?.student.as_ref()
    }

    /// Show a new input mesh (the current one stays when loading fails).
    pub fn set_input(&mut self, input: Input) {
        self.input = input;
        self.input_id = next_input_id();
        self.built = None;
        self.built_for = None;
        self.compare_built = None;
        self.compare_for = None;
        // The build in progress is for the previous mesh.
        self.worker.cancel();
        self.building = None;
        self.cancelled = None;
        self.viewport.request_frame();
    }

    pub fn open_source(&mut self, source: &MeshSource) -> Result<(), String> {
        let input = meshes::load_input(source)?;
        self.state.source = source.clone();
        self.set_input(input);
        Ok(())
    }

    pub fn open_path(&mut self, path: &Path) -> Result<(), String> {
        self.open_source(&MeshSource::File(path.to_path_buf()))
    }

    pub fn open_bytes(&mut self, name: &str, bytes: &[u8]) -> Result<(), String> {
        let mesh = meshes::load_bytes(name, bytes)?;
        self.show_mesh(MeshSource::Dropped(name.to_owned()), mesh);
        Ok(())
    }

    /// Apply an edit to the scheme parameters, recording it for undo.
    pub fn edit(&mut self, change: impl FnOnce(&mut SavedParams)) {
        let before = self.state.params.clone();
        change(&mut self.state.params);
        if self.state.params != before {
            self.history.record(&before);
        }
    }

    /// Apply an edit that continues the current drag (one undo step per drag).
    pub fn edit_continuing(&mut self, started: bool, change: impl FnOnce(&mut SavedParams)) {
        if started {
            self.history.record(&self.state.params.clone());
        }
        change(&mut self.state.params);
    }

    pub fn undo(&mut self) {
        if let Some(previous) = self.history.undo(&self.state.params) {
            self.state.params = previous;
        }
    }

    pub fn redo(&mut self) {
        if let Some(next) = self.history.redo(&self.state.params) {
            self.state.params = next;
        }
    }

    /// Bring the shown surface (and the comparison) up to date.
    pub fn update(&mut self, ctx: &egui::Context) {
        let params = self.params();
        let key = BuildKey {
            input: self.input_id,
            params: params.clone(),
            level: self.state.level,
        };
        self.poll_job(ctx);
        self.poll_tune(ctx);
        if let Some(target) = self.state.tune_on_open.take() {
            self.state.details_tab = DetailsTab::Tune;
            self.tune.target = tune::TargetChoice::of(target);
            if let gfxlab_core::subdivision::analysis::tune::Target::Lambda(x) = target {
                self.tune.lambda = x;
            }
            self.start_tune(ctx, target);
        }
        if self.built_for.as_ref() == Some(&key) {
            if self.building.take().is_some() {
                // Back to what is on screen: the build in progress is not wanted.
                self.worker.cancel();
            }
        } else if self.building.as_ref() != Some(&key) {
            self.start_build(ctx, key.clone());
        }
        let b_params = match (self.practice_b(), self.state.compare) {
            (Some(student), _) => student.clone(),
            (None, Some(compare)) => compare.params(&params),
            (None, None) => {
                self.compare_built = None;
                self.compare_for = None;
                return;
            }
        };
        let key = BuildKey {
            params: b_params,
            ..key
        };
        if self.compare_for.as_ref() != Some(&key) {
            // The comparison is drawn only where it is quick.
            self.compare_built = if planned(&self.input.mesh, &key) <= SYNC_FACES {
                build_with(&mut self.refiner, &self.input.mesh, &key.params, key.level).ok()
            } else {
                None
            };
            self.compare_for = Some(key);
        }
    }

    /// Why the A/B views look alike when they must: B's preset makes the
    /// same stencils as A's rules at the mesh's extraordinary valences (the
    /// exam's proposal and opposite-only do at 3 and 5), or there are none.
    pub fn comparison_note(&self) -> Option<String> {
        let Some(Compare::Preset(preset)) = self.state.compare else {
            return None;
        };
        let a = self.params();
        if a.scheme != Scheme::Interpolating {
            return None;
        }
        let b = RuleSet::preset(preset);
        let mut valences: Vec<usize> = self
            .built
            .as_ref()?
            .extraordinary
            .iter()
            .map(|&(_, n)| n)
            .collect();
        valences.sort_unstable();
        valences.dedup();
        if valences.is_empty() {
            return Some(
                "This mesh has no extraordinary vertices, so every rule set gives the same surface."
                    .to_owned(),
            );
        }
        let same: Vec<String> = valences
            .iter()
            .filter(|&&v| a.rules.same_stencils_at(&b, v))
            .map(ToString::to_string)
            .collect();
        match same.len() {
            0 => None,
            n if n == valences.len() => Some(format!(
                "Same stencils as A at every extraordinary vertex here (valence {}), so A and B are the same surface.",
                same.join(", ")
            )),
            _ => Some(format!(
                "Same stencils as A at valence {}: no difference there.",
                same.join(", ")
            )),
        }
    }

    fn scene(&self, built: Option<&Built>, dark: bool) -> (Scene, Vec<Vec3>) {
        let mut scene = Scene::default();
        let mut handles = Vec::new();
        let Some(built) = built else {
            return (scene, handles);
        };
        if let Some(mesh) = &built.mesh {
            let wire = if dark {
                Color32::from_rgba_unmultiplied(20, 22, 28, 200)
            } else {
                Color32::from_rgba_unmultiplied(40, 44, 56, 200)
            };
            scene.meshes.push(SceneMesh {
                key: built.key,
                mesh: Arc::clone(mesh),
                shading: Shading::Smooth,
                colors: MeshColors::Uniform(if dark {
                    Color32::from_rgb(176, 184, 196)
                } else {
                    Color32::from_rgb(150, 164, 186)
                }),
                surface: Surface::Opaque,
                // Stripes and colours read better without the wireframe.
                wireframe: (self.state.wireframe
                    && matches!(self.state.view, View::Lit | View::Normals)
                    && built.faces <= 100_000)
                    .then_some(Wireframe {
                        color: wire,
                        width_px: 1.0,
                    }),
                material: material(self.state.view, self.state.stripes),
            });
        }
        if self.state.control_net {
            // On top: the net of an interpolating surface is mostly inside it.
            let mut net = LineSet::new(built.net.clone(), Color32::from_rgb(255, 170, 60), 1.5)
                .dashed(6.0, 4.0)
                .on_top();
            net.framing = crate::viewport::Framing::Include;
            scene.lines.push(net);
            let mut corners: Vec<Vec3> = built.net.iter().flatten().copied().collect();
            corners.dedup();
            scene
                .points
                .push(PointSet::new(corners, Color32::from_rgb(255, 170, 60), 2.5));
        }
        if self.state.mark_extraordinary && !built.extraordinary.is_empty() {
            for &(p, n) in built.extraordinary.iter().take(400) {
                let color = valence_color(n);
                scene
                    .points
                    .push(PointSet::new(vec![p], color, 6.0).on_top());
                // Left out where it would overlap another: the marker's
                // colour, the legend and its hover still say the valence.
                scene.optional_labels.push(Label {
                    position: p,
                    text: n.to_string(),
                    color,
                });
                handles.push(p);
            }
        }
        (scene, handles)
    }

    fn viewport_ui(&mut self, ui: &mut egui::Ui, cx: &TopicContext<'_>, which_b: bool) -> bool {
        let dark = cx.theme.is_dark();
        let built = if which_b {
            self.compare_built.as_ref()
        } else {
            self.built.as_ref()
        };
        let (scene, handles) = match (&self.practice_scene, which_b) {
            (Some(practice), false) => (practice.scene(), Vec::new()),
            _ => self.scene(built, dark),
        };
        let extraordinary: Vec<usize> = built
            .map(|b| b.extraordinary.iter().take(400).map(|&(_, n)| n).collect())
            .unwrap_or_default();
        let viewport = if which_b {
            &mut self.viewport_b
        } else {
            &mut self.viewport
        };
        viewport.background = cx.theme.viewport_background();
        let response = viewport.ui(ui, cx.render_state, &scene, &handles);
        if self.state.mark_extraordinary && !extraordinary.is_empty() {
            valence_legend(ui, response.rect, &extraordinary, response.labels_left_out);
        }
        if !which_b {
            self.markers_on_screen = handles
                .iter()
                .zip(&extraordinary)
                .filter_map(|(&p, &n)| Some((response.project(p)?, n)))
                .collect();
        }
        if response.response.clicked()
            && let Some(i) = response.hovered_handle
            && let Some(&n) = extraordinary.get(i)
        {
            self.state.editor_valence = n;
            self.state.editor_open = true;
        }
        if let Some(i) = response.hovered_handle
            && let Some(&n) = extraordinary.get(i)
        {
            response
                .response
                .clone()
                .on_hover_text(format!("Valence {n}: click to edit its stencil"));
        }
        response.camera_changed_by_user
    }
}

/// Colour of an extraordinary-vertex marker by valence.
/// The extraordinary vertices' legend in the view's bottom right corner: a
/// marker of each valence's colour and how many vertices have it, and, when
/// labels were left out so as not to overlap, that hovering a marker tells
/// its valence. Only where it adds to the labels: for two valences or more,
/// or when labels were left out.
fn valence_legend(ui: &egui::Ui, view: egui::Rect, valences: &[usize], left_out: usize) {
    let mut counts = std::collections::BTreeMap::new();
    for &n in valences {
        *counts.entry(n).or_insert(0_usize) += 1;
    }
    if counts.len() < 2 && left_out == 0 {
        return;
    }
    let font = egui::FontId::proportional(12.0);
    let painter = ui.painter_at(view);
    let text_color = Color32::from_gray(230);
    let mut rows: Vec<(Option<Color32>, String)> = counts
        .iter()
        .map(|(n, count)| (Some(valence_color(*n)), format!("valence {n}: {count}")))
        .collect();
    if left_out > 0 {
        rows.push((None, format!("{left_out} labels left out (hover a marker)")));
    }
    let galleys: Vec<_> = rows
        .into_iter()
        .map(|(dot, text)| (dot, painter.layout_no_wrap(text, font.clone(), text_color)))
        .collect();
    let row_height = 16.0;
    let width = galleys
        .iter()
        .map(|(dot, g)| g.size().x + if dot.is_some() { 16.0 } else { 0.0 })
        .fold(0.0, f32::max);
    let size = egui::vec2(width + 12.0, galleys.len() as f32 * row_height + 8.0);
    let frame = egui::Rect::from_min_size(view.right_bottom() - size - egui::vec2(8.0, 8.0), size);
    painter.rect_filled(frame, 4.0, Color32::from_black_alpha(150));
    for (i, (dot, galley)) in galleys.into_iter().enumerate() {
        let y = frame.top() + 4.0 + i as f32 * row_height;
        let mut x = frame.left() + 6.0;
        if let Some(color) = dot {
            painter.circle_filled(egui::pos2(x + 5.0, y + row_height / 2.0), 4.5, color);
            x += 16.0;
        }
        let top = y + (row_height - galley.size().y) / 2.0;
        painter.galley(egui::pos2(x, top), galley, text_color);
    }
}

pub fn valence_color(n: usize) -> Color32 {
    match n {
        3 => Color32::from_rgb(80, 200, 255),
        5 => Color32::from_rgb(255, 110, 110),
        6 => Color32::from_rgb(190, 130, 255),
        _ => Color32::from_rgb(255, 220, 90),
    }
}

/// An edge or face point question shows its points in the view in place of
/// the mesh (the new point hidden until it is answered); a weights question
/// keeps the mesh, which gives nothing away.
impl crate::practice::Practises for SubdivisionTopic {
    fn practice_topic(&self) -> gfxlab_core::practice::Topic {
        gfxlab_core::practice::Topic::Subdivision
    }

    fn pose(
        &mut self,
        given: &gfxlab_core::practice::Given,
        solution: &gfxlab_core::practice::Solution,
    ) {
        use gfxlab_core::practice::{Given, Value};
        // Both kinds with points ask for the new `point`.
        let answer = match solution.value("point") {
            Some(Value::Vector(p)) => Some(glam::DVec3::from_array(*p)),
            _ => None,
        };
        self.practice_scene = match (given, answer) {
            (Given::EdgePoint(points), Some(answer)) => {
                Some(practice_view::PracticeScene::line(points, answer))
            }
            (Given::FacePoint(grid), Some(answer)) => {
                Some(practice_view::PracticeScene::net(grid, answer))
            }
            _ => None,
        };
        self.practice_rules = None;
        if let Given::EvWeights { valence } = *given {
            self.pose_weights(valence);
        }
        self.viewport.request_frame();
    }

    fn hide_answer(&mut self, hidden: bool) {
        if let Some(scene) = &mut self.practice_scene {
            scene.hidden = hidden;
        }
        if let Some(rules) = &mut self.practice_rules {
            rules.hidden = hidden;
        }
    }

    fn show_attempt(&mut self, answers: Option<&[(&'static str, gfxlab_core::practice::Value)]>) {
        use gfxlab_core::practice::Value;
        if let Some(scene) = &mut self.practice_scene {
            scene.student = answers
                .unwrap_or_default()
                .iter()
                .find_map(|(name, v)| match v {
                    Value::Vector(p) if *name == "point" => Some(glam::DVec3::from_array(*p)),
                    _ => None,
                });
        }
        let params = self.params();
        if let Some(rules) = &mut self.practice_rules {
            let weights = answers
                .unwrap_or_default()
                .iter()
                .find_map(|(name, v)| match v {
                    Value::List(w) if *name == "weights" => Some(w.as_slice()),
                    _ => None,
                });
            rules.show_student(&params, weights);
            self.viewport.request_frame();
        }
    }

    fn leave(&mut self) {
        let had_rules = self.practice_rules.take().is_some();
        if self.practice_scene.take().is_some() || had_rules {
            self.viewport.request_frame();
        }
    }
}

impl Topic for SubdivisionTopic {
    fn id(&self) -> &'static str {
        "subdivision"
    }

    fn shortcuts(&self) -> &'static [(&'static str, &'static str)] {
        &[
            ("Up or Page Up", "one level finer"),
            ("Down or Page Down", "one level coarser"),
            ("Click a marked vertex", "edit the stencil of its valence"),
            ("Ctrl+Z / Ctrl+Shift+Z", "undo / redo a change of the rules"),
        ]
    }

    fn title(&self) -> &'static str {
        "Quad subdivision"
    }

    fn diagrams(&self) -> &'static [crate::topic::Diagram] {
        &[
            crate::topic::Diagram {
                id: "stencil",
                title: "Stencil ring diagram with its weights",
            },
            crate::topic::Diagram {
                id: "eigenvalues",
                title: "Eigenvalues of the local subdivision matrix",
            },
        ]
    }

    fn diagram_ui(&mut self, id: &str, ui: &mut egui::Ui, _cx: &mut TopicContext<'_>) -> bool {
        // The rules the diagrams show are the state's; the surface built
        // from them is kept in step as in the view, so a figure waits for
        // the same work.
        self.update(ui.ctx());
        match id {
            "stencil" => stencil::figure_ui(self, ui),
            "eigenvalues" => spectrum::eigenvalues_figure_ui(self, ui),
            _ => return false,
        }
        true
    }

    fn summary(&self) -> &'static str {
        "The 4-point scheme on quad meshes; edit the weights at extraordinary vertices live."
    }

    fn busy(&self) -> Option<String> {
        self.progress()
            .map(|(done, level)| format!("subdividing to level {level} ({done} done)"))
            .or_else(|| self.tune_busy())
    }

    fn save(&self, state: &mut AppState) {
        state.subdivision = self.state();
    }

    fn practises(&mut self) -> Option<&mut dyn crate::practice::Practises> {
        Some(self)
    }

    fn meshes(&mut self) -> Option<&mut dyn OpensMeshes> {
        Some(self)
    }

    fn controls_ui(&mut self, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) {
        panels::controls_ui(self, ui, cx);
    }

    fn viewport_mut(&mut self) -> Option<&mut Viewport> {
        Some(&mut self.viewport)
    }

    fn handles(&self, frame: u64) -> Vec<(String, egui::Pos2)> {
        self.editor.nodes_drawn(frame)
    }

    fn sheets(&self) -> Vec<&'static str> {
        if self.state.editor_open {
            vec![EDITOR_SHEET]
        } else {
            Vec::new()
        }
    }

    fn sheet_ui(&mut self, name: &str, ui: &mut egui::Ui, _cx: &mut TopicContext<'_>) {
        if name == EDITOR_SHEET {
            egui::ScrollArea::vertical()
                .id_salt("stencil sheet")
                .show(ui, |ui| self.editor_panel_ui(ui, true));
        }
    }

    fn central_ui(&mut self, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) {
        let mut params = self.state.params.clone();
        if self.history.handle_shortcuts(ui.ctx(), &mut params) {
            self.state.params = params;
        }
        if !ui.ctx().egui_wants_keyboard_input() {
            let (up, down) = ui.input(|i| {
                (
                    i.key_pressed(egui::Key::ArrowUp) || i.key_pressed(egui::Key::PageUp),
                    i.key_pressed(egui::Key::ArrowDown) || i.key_pressed(egui::Key::PageDown),
                )
            });
            if up {
                self.state.level = (self.state.level + 1).min(MAX_LEVEL);
            }
            if down {
                self.state.level = self.state.level.saturating_sub(1);
            }
        }
        self.update(ui.ctx());
        self.poll_dialogs(ui.ctx(), cx.notices);
        egui::Panel::top("subdivision view bar").show(ui, |ui| panels::view_bar_ui(self, ui));
        if self.state.editor_open && !cx.layout.sheets_topic_panels() {
            let height = (ui.available_height() * 0.5).max(310.0);
            egui::Panel::bottom("stencil editor")
                .resizable(true)
                .default_size(height)
                .min_size(220.0)
                .show(ui, |ui| self.editor_panel_ui(ui, false));
        }
        egui::CentralPanel::no_frame().show(ui, |ui| {
            let b_title = match (self.practice_b(), self.state.compare) {
                (Some(_), _) => "B: your weights".to_owned(),
                (None, Some(compare)) => format!("B: {}", compare.title()),
                (None, None) => {
                    self.viewport_ui(ui, cx, false);
                    return;
                }
            };
            let rect = ui.available_rect_before_wrap();
            ui.painter().rect_filled(rect, 0.0, ui.visuals().panel_fill);
            let half = rect.width() / 2.0;
            let left = egui::Rect::from_min_size(rect.min, egui::vec2(half - 1.0, rect.height()));
            let right = egui::Rect::from_min_size(
                rect.min + egui::vec2(half + 1.0, 0.0),
                egui::vec2(half - 1.0, rect.height()),
            );
            let title_a = format!("A: {}", panels::params_title(&self.params()));
            let moved_a = ui
                .scope_builder(egui::UiBuilder::new().max_rect(left), |ui| {
                    ui.label(egui::RichText::new(title_a).strong());
                    self.viewport_ui(ui, cx, false)
                })
                .inner;
            let moved_b = ui
                .scope_builder(egui::UiBuilder::new().max_rect(right), |ui| {
                    ui.label(egui::RichText::new(b_title).strong());
                    if let Some(note) = self.comparison_note() {
                        ui.label(note);
                    }
                    if self.compare_built.is_none() {
                        ui.label("The comparison is drawn up to 160,000 faces; lower the level.");
                    }
                    self.viewport_ui(ui, cx, true)
                })
                .inner;
            // Linked camera: whichever view the user moved leads.
            if moved_a {
                self.viewport_b.set_camera(self.viewport.camera());
            } else if moved_b {
                // A was drawn before B moved: draw it again with B's camera.
                self.viewport.set_camera(self.viewport_b.camera());
                ui.ctx().request_repaint();
            } else if self.viewport_b.camera() != self.viewport.camera() {
                self.viewport_b.set_camera(self.viewport.camera());
            }
        });
    }
}

/// The stencil editor's sheet in the compact layout.
const EDITOR_SHEET: &str = "Stencil";

impl SubdivisionTopic {
    /// The stencil editor's panel: its title and Close, then the editor
    /// (or why the weights are hidden); `stacked` in a phone's sheet.
    fn editor_panel_ui(&mut self, ui: &mut egui::Ui, stacked: bool) {
        ui.horizontal(|ui| {
            ui.strong(format!(
                "Stencil editor \u{b7} valence {}",
                self.state.editor_valence
            ));
            if crate::widgets::small_button(ui, "Close").clicked() {
                self.state.editor_open = false;
            }
        });
        if self.practice_rules.as_ref().is_some_and(|p| p.hidden) {
            ui.label(
                "The weights are hidden while a practice question asks for them: \
                 check your answer or show the working first.",
            );
        } else {
            crate::walkthrough::highlight::section(
                ui,
                crate::walkthrough::highlight::SUBDIVISION_EDITOR,
                |ui| stencil::editor_ui(self, ui, stacked),
            );
        }
    }

    /// A weights question at `valence`: a patch (two rings) around one
    /// such vertex, subdivided three levels with the exam's rules and shown
    /// with reflection lines, the stencil editor's weights hidden until the
    /// question is answered.
    fn pose_weights(&mut self, valence: usize) {
        let patch = u32::try_from(valence)
            .map_err(|_| "the valence is too large".to_owned())
            .and_then(|v| {
                gfxlab_core::shapes::extraordinary_patch(v, 2).map_err(|e| e.to_string())
            });
        match patch {
            Ok(mesh) => {
                self.show_mesh(
                    MeshSource::Dropped(format!("valence-{valence} patch")),
                    mesh,
                );
                self.state.params = SavedParams::default();
                self.state.level = 3;
                self.state.compare = None;
                self.state.editor_valence = valence;
                // Stripes show how smooth each surface is at the vertex,
                // seen from above.
                self.state.view = View::Zebra;
                self.state.wireframe = false;
                self.state.control_net = true;
                self.viewport.set_camera(crate::viewport::OrbitCamera {
                    pitch: 1.0,
                    ..crate::viewport::OrbitCamera::default()
                });
                self.practice_rules = Some(practice_view::PracticeRules::new(valence));
            }
            // The question's valence is validated when it is drawn or read.
            Err(error) => self.build_error = Some(format!("The question's patch: {error}.")),
        }
    }
}

impl OpensMeshes for SubdivisionTopic {
    fn show_mesh(&mut self, source: MeshSource, mesh: Mesh) {
        self.set_input(meshes::quad_input(source.clone(), mesh));
        self.state.source = source;
    }
}
