//! Sphere tessellation topic (exam part b): pick a method and a triangle
//! budget, step through the levels, and compare the error measures.

mod panels;

use std::sync::Arc;

use egui::Color32;
use gfxlab_core::tessellation::{
    Base, Fit, MAX_TRIANGLES, Method, Metrics, SphereSpec, TessError, TriMesh, generate, metrics,
    plan, platonic, split_step,
};

use crate::worker::{Checkpoint, LatestWorker};
use glam::Vec3;

use crate::files::{self, Dialog, DialogPoll, FileKind};
use crate::state::AppState;
use crate::state::sphere::{Coloring, SphereState, Stage};
use crate::topic::{Topic, TopicContext};
use crate::viewport::{
    MeshColors, PointSet, Scene, SceneMesh, Shading, Surface, Viewport, Wireframe,
    scene::next_mesh_key,
};

/// Sphere radius used throughout the topic (errors are relative anyway).
pub const RADIUS: f32 = 1.0;
/// Meshes above this many triangles are drawn from shared vertices
/// (smooth, one colour, no wireframe; see [`crate::viewport::EXPANDED_UP_TO`]),
/// so face colours and the new vertices' marks are not made for them.
pub const FULL_DRAW_UP_TO: u64 = crate::viewport::EXPANDED_UP_TO as u64;
/// Meshes above this many triangles are built on a worker thread.
const BACKGROUND_ABOVE: u64 = 150_000;

/// The mesh on screen, what it is, and its measures.
pub struct Shown {
    pub spec: SphereSpec,
    pub stage: Stage,
    pub mesh: Option<Arc<gfxlab_core::Mesh>>,
    pub metrics: Metrics,
    pub key: u64,
    /// Vertices added by the step being shown (highlighted).
    pub new_vertices: Vec<Vec3>,
    pub colors: MeshColors,
}

/// What a build is for: the spec, the half-step shown and the colouring.
type BuildKey = (SphereSpec, Stage, Coloring);

/// A background build's answer; `None` when it was cancelled part way.
type BuildResult = Option<Result<Shown, TessError>>;

pub struct SphereTopic {
    pub state: SphereState,
    /// The plan for the current method and budget.
    pub planned: Result<SphereSpec, TessError>,
    pub shown: Option<Shown>,
    pub viewport: Viewport,
    /// Builds meshes above [`BACKGROUND_ABOVE`] triangles, newest request only.
    worker: LatestWorker<BuildKey, BuildResult>,
    /// What the worker is building now.
    building: Option<BuildKey>,
    /// The inputs `shown` was built for, or whose build was cancelled.
    built_for: Option<BuildKey>,
    /// Set when the user cancelled a build: what was asked for.
    pub cancelled: Option<SphereSpec>,
    pub(crate) comparison: panels::ComparisonCache,
    pub(crate) budget_text: String,
    /// An export in progress: its dialog, then the write, on a worker thread.
    export: Option<Dialog<Result<String, String>>>,
    /// A practice question is open: the planned spec and the counts are
    /// not shown until it is answered.
    pub(crate) answer_hidden: bool,
    /// After a practice question's working is shown: the sphere the
    /// student's level (or UV counts) makes, drawn beside the right one.
    pub attempt: Option<Attempt>,
}

/// The student's sphere in a practice question.
pub struct Attempt {
    pub spec: SphereSpec,
    /// `None` when it is too large to draw beside the right one.
    pub mesh: Option<Arc<gfxlab_core::Mesh>>,
    pub key: u64,
}

/// The largest student's sphere drawn beside the right one (built on the
/// UI thread when the working is shown).
pub const ATTEMPT_DRAWN_UP_TO: u64 = 100_000;

/// How far to the side of the right sphere the student's is drawn.
const ATTEMPT_OFFSET: f32 = 2.6 * RADIUS;

/// The comparison's sheet in the compact layout.
const COMPARISON_SHEET: &str = "Compare";

impl SphereTopic {
    /// The comparison of every method (`stacked` in a phone's sheet), the
    /// walkthrough's highlight around it.
    fn comparison_section(&mut self, ui: &mut egui::Ui, stacked: bool) {
        crate::walkthrough::highlight::section(
            ui,
            crate::walkthrough::highlight::SPHERE_COMPARISON,
            |ui| panels::comparison_ui(self, ui, stacked),
        );
    }

    pub fn new(state: SphereState) -> Self {
        let mut viewport = Viewport::new(state.camera.unwrap_or_default());
        if state.camera.is_none() {
            viewport.request_frame();
        }
        let budget_text = state.budget.to_string();
        let mut topic = Self {
            planned: Err(TessError::BudgetTooSmall {
                method: state.method,
                budget: 0,
                minimum: 0,
            }),
            state,
            shown: None,
            viewport,
            worker: LatestWorker::new("sphere builder", |(spec, stage, coloring), checkpoint| {
                build(spec, stage, coloring, Some(checkpoint))
            }),
            building: None,
            built_for: None,
            cancelled: None,
            comparison: panels::ComparisonCache::default(),
            budget_text,
            export: None,
            answer_hidden: false,
            attempt: None,
        };
        topic.replan();
        topic
    }

    pub fn state(&self) -> SphereState {
        SphereState {
            camera: self.viewport.saved_camera(),
            ..self.state.clone()
        }
    }

    /// Re-plan after the method, budget or fit changed.
    pub fn replan(&mut self) {
        self.planned = plan(self.state.method, self.state.budget, self.state.fit);
        if let Ok(SphereSpec::Split { level, .. }) = &self.planned
            && self.state.shown_level.is_some_and(|shown| shown > *level)
        {
            self.state.shown_level = None;
        }
    }

    /// The spec drawn now: the planned one, or a lower level while stepping.
    pub fn current_spec(&self) -> Option<SphereSpec> {
        let spec = self.planned.as_ref().ok().copied()?;
        match (spec, self.state.shown_level) {
            (SphereSpec::Split { base, level }, Some(shown)) => Some(SphereSpec::Split {
                base,
                level: shown.min(level),
            }),
            _ => Some(spec),
        }
    }

    /// The level being stepped through and the planned level (split methods).
    pub fn levels(&self) -> Option<(u32, u32)> {
        match self.planned.as_ref().ok()? {
            SphereSpec::Split { level, .. } => {
                Some((self.state.shown_level.unwrap_or(*level), *level))
            }
            _ => None,
        }
    }

    pub fn step(&mut self, forward: bool) {
        let Some((shown, planned)) = self.levels() else {
            return;
        };
        let (level, stage) = match (forward, self.state.stage) {
            // Forward: pushed(n) -> split(n+1) -> pushed(n+1).
            (true, Stage::Pushed) if shown < planned => (shown + 1, Stage::Split),
            (true, Stage::Split) => (shown, Stage::Pushed),
            (false, Stage::Pushed) if shown > 0 => (shown, Stage::Split),
            (false, Stage::Split) => (shown.saturating_sub(1), Stage::Pushed),
            _ => return,
        };
        self.state.shown_level = Some(level);
        self.state.stage = if level == 0 { Stage::Pushed } else { stage };
    }

    /// Ask where to save the current mesh, then write it there (GLB, glTF or
    /// OBJ by the name's ending). Runs off the UI thread; the result comes
    /// back as a notice.
    pub fn start_export(&mut self) {
        let Some(spec) = self.current_spec() else {
            return;
        };
        if self.export.is_some() {
            return;
        }
        let default_name = format!("sphere-{}-{}.glb", spec.method().id(), spec.parameter());
        self.export = Some(Dialog::save(
            "Export the sphere mesh",
            &default_name,
            FileKind::MeshExport,
            move |name| encode_sphere(&spec, name),
        ));
    }

    fn poll_export(&mut self, ctx: &egui::Context, notices: &mut crate::notices::Notices) {
        let Some(mut dialog) = self.export.take() else {
            return;
        };
        match dialog.poll(ctx) {
            DialogPoll::Waiting => self.export = Some(dialog),
            DialogPoll::Closed => {}
            DialogPoll::Done(said) => notices.report(said),
        }
    }

    pub fn is_exporting(&self) -> bool {
        self.export.is_some()
    }

    pub fn is_busy(&self) -> bool {
        self.worker.is_busy()
    }

    /// How many background builds have started; requests replaced before
    /// the worker reached them are skipped and not counted.
    pub fn builds_started(&self) -> u64 {
        self.worker.builds_started()
    }

    /// Holds the background worker (`true`): requests queue up unbuilt
    /// until it is let go (`false`), when only the newest is built. Tests
    /// use it to stand for a build slower than any frame.
    pub fn hold_builds(&mut self, held: bool) {
        self.worker.hold(held);
    }

    /// Stops the background build. The mesh on screen stays, and the
    /// step-through moves to it when it is a level of the same sphere, so
    /// what the panel says matches what is drawn.
    pub fn cancel_job(&mut self) {
        let Some(key) = self.building.take() else {
            return;
        };
        self.worker.cancel();
        self.cancelled = Some(key.0);
        self.built_for = Some(key);
        if let (Some(shown), Some(SphereSpec::Split { base, .. })) =
            (&self.shown, self.current_spec())
            && let SphereSpec::Split {
                base: shown_base,
                level,
            } = shown.spec
            && shown_base == base
            && level <= self.levels().map_or(0, |(_, planned)| planned)
        {
            self.state.shown_level = Some(level);
            self.state.stage = shown.stage;
            self.built_for = Some((shown.spec, shown.stage, self.state.coloring));
            self.cancelled = None;
        }
    }

    /// Build (or fetch from the worker) the mesh for the current inputs.
    /// Small meshes are built here, on the UI thread; larger ones, and both
    /// halves of their split step, on the worker, with the previous mesh on
    /// screen meanwhile.
    fn update_shown(&mut self, ctx: &egui::Context, notices: &mut crate::notices::Notices) {
        if let Some(answer) = self.worker.poll() {
            let key = self.building.take();
            match answer {
                Ok(Some(Ok(shown))) => {
                    self.shown = Some(shown);
                    self.cancelled = None;
                }
                Ok(Some(Err(error))) => notices.error(error.to_string()),
                Ok(None) => {}
                Err(error) => notices.error(format!("The sphere could not be built: {error}.")),
            }
            if key.is_some() {
                self.built_for = key;
            }
        }
        let Some(spec) = self.current_spec() else {
            self.shown = None;
            self.built_for = None;
            return;
        };
        let stage = if matches!(spec, SphereSpec::Split { level, .. } if level > 0) {
            self.state.stage
        } else {
            Stage::Pushed
        };
        let key = (spec, stage, self.state.coloring);
        if self.built_for == Some(key) {
            if self.building.is_some() {
                // Back to what is on screen: the build in progress is not wanted.
                self.worker.cancel();
                self.building = None;
            }
            return;
        }
        if self.building == Some(key) {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
            return;
        }
        if spec.triangle_count() > BACKGROUND_ABOVE {
            match self.worker.submit(key, Some(ctx)) {
                Ok(()) => self.building = Some(key),
                Err(error) => {
                    notices.error(format!("The sphere could not be built: {error}."));
                    self.building = None;
                    self.built_for = Some(key);
                }
            }
            return;
        }
        self.worker.cancel();
        self.building = None;
        // No pause in it without a checkpoint: it runs to its end here.
        match pollster::block_on(build(spec, stage, self.state.coloring, None)) {
            Some(Ok(shown)) => {
                self.shown = Some(shown);
                self.cancelled = None;
            }
            Some(Err(error)) => notices.error(error.to_string()),
            None => {}
        }
        self.built_for = Some(key);
    }

    /// The student's sphere beside the right one, each named above it.
    fn attempt_scene(&self, attempt: &Attempt, scene: &mut Scene, dark: bool) {
        let text = if dark { Color32::WHITE } else { Color32::BLACK };
        // Labels are drawn from their point to the right: start each one
        // above its sphere's left edge so the student's stays in the view.
        let above = Vec3::new(-0.8 * RADIUS, 1.25 * RADIUS, 0.0);
        if let Some(shown) = &self.shown {
            scene.labels.push(crate::viewport::Label {
                position: above,
                text: format!("right: {}", shown.spec.label()),
                color: text,
            });
        }
        let yours = Vec3::new(ATTEMPT_OFFSET, 0.0, 0.0) + above;
        let Some(mesh) = &attempt.mesh else {
            scene.labels.push(crate::viewport::Label {
                position: Vec3::new(ATTEMPT_OFFSET, 0.0, 0.0),
                text: format!(
                    "yours: {} ({} triangles, too many to draw here)",
                    attempt.spec.label(),
                    attempt.spec.triangle_count()
                ),
                color: crate::practice::STUDENT,
            });
            return;
        };
        scene.meshes.push(SceneMesh {
            key: attempt.key,
            mesh: Arc::clone(mesh),
            shading: Shading::Flat,
            colors: MeshColors::Uniform(crate::practice::STUDENT),
            surface: Surface::Opaque,
            wireframe: Some(Wireframe {
                color: Color32::from_rgb(60, 20, 50),
                width_px: 1.0,
            }),
            material: crate::viewport::Material::Lit,
        });
        scene.labels.push(crate::viewport::Label {
            position: yours,
            text: format!("yours: {}", attempt.spec.label()),
            color: crate::practice::STUDENT,
        });
    }

    fn scene(&self, cx: &TopicContext<'_>) -> Scene {
        let mut scene = Scene::default();
        let dark = cx.theme.is_dark();
        // A UV sphere's rings and segments could be counted off the view.
        let hidden = self.answer_hidden;
        if let Some(shown) = self
            .shown
            .as_ref()
            .filter(|shown| !(hidden && matches!(shown.spec, SphereSpec::Uv { .. })))
        {
            if let Some(mesh) = &shown.mesh {
                scene.meshes.push(SceneMesh {
                    key: shown.key,
                    mesh: Arc::clone(mesh),
                    shading: Shading::Flat,
                    colors: shown.colors.clone(),
                    surface: Surface::Opaque,
                    wireframe: Some(Wireframe {
                        color: if dark {
                            Color32::from_rgb(20, 22, 28)
                        } else {
                            Color32::from_rgb(40, 44, 56)
                        },
                        width_px: 1.0,
                    }),
                    material: crate::viewport::Material::Lit,
                });
            }
            if !shown.new_vertices.is_empty() && shown.new_vertices.len() <= 20_000 {
                scene.points.push(PointSet::new(
                    shown.new_vertices.clone(),
                    Color32::from_rgb(255, 120, 60),
                    2.5,
                ));
            }
        }
        if let Some(attempt) = &self.attempt {
            self.attempt_scene(attempt, &mut scene, dark);
        }
        if self.state.reference_sphere {
            scene.meshes.push(SceneMesh {
                key: reference_key(),
                mesh: Arc::clone(reference_sphere()),
                shading: Shading::Smooth,
                colors: MeshColors::Uniform(Color32::from_rgb(120, 180, 255)),
                surface: Surface::Translucent(0.18),
                wireframe: None,
                material: crate::viewport::Material::Lit,
            });
        }
        scene
    }
}

/// The mesh of `spec` in the format `name` asks for.
pub fn encode_sphere(spec: &SphereSpec, name: &str) -> Result<files::Encoded, String> {
    let format = files::format_for_name(name)?;
    let mesh = generate(spec, RADIUS)
        .map_err(|e| e.to_string())?
        .to_mesh()
        .map_err(|e| e.to_string())?;
    Ok(files::Encoded {
        bytes: gfxlab_core::io::encode_mesh(&mesh, format),
        what: format!("{} ({} triangles)", spec.label(), spec.triangle_count()),
    })
}

/// A finely tessellated unit sphere, the "true" sphere for reference.
fn reference_sphere() -> &'static Arc<gfxlab_core::Mesh> {
    static MESH: std::sync::OnceLock<Arc<gfxlab_core::Mesh>> = std::sync::OnceLock::new();
    MESH.get_or_init(|| {
        let spec = SphereSpec::Split {
            base: Base::Icosahedron,
            level: 5,
        };
        let mesh = generate(&spec, RADIUS * 1.0005)
            .ok()
            .and_then(|m| m.to_mesh().ok())
            .unwrap_or_else(gfxlab_core::shapes::icosahedron_quads);
        Arc::new(mesh)
    })
}

fn reference_key() -> u64 {
    static KEY: std::sync::OnceLock<u64> = std::sync::OnceLock::new();
    *KEY.get_or_init(next_mesh_key)
}

/// Build what the view shows for `spec` at `stage`. A split level above 0
/// is rebuilt level by level so the last step's two halves are at hand (the
/// new vertices are highlighted); the pushed stage of a mesh too large for
/// the highlight comes straight from [`generate`]. `cancelled` is asked
/// between levels and stages: `None` when it said stop.
/// Build what the view shows for `spec`. With a `checkpoint` (in the
/// background) it pauses after each level and before the measures, and
/// stops when a newer request overtook it (`None`).
async fn build(
    spec: SphereSpec,
    stage: Stage,
    coloring: Coloring,
    checkpoint: Option<Checkpoint>,
) -> BuildResult {
    let overtaken = async || match &checkpoint {
        Some(checkpoint) => checkpoint.pause().await,
        None => false,
    };
    let highlighted = spec.triangle_count() <= BACKGROUND_ABOVE;
    let (mesh, new_vertices) = match spec {
        SphereSpec::Split { base, level }
            if level > 0 && (stage == Stage::Split || highlighted) =>
        {
            let mut mesh = platonic(base, RADIUS);
            for _ in 1..level {
                mesh = match split_step(&mesh, RADIUS) {
                    Ok(step) => step.pushed,
                    Err(error) => return Some(Err(error)),
                };
                if overtaken().await {
                    return None;
                }
            }
            let step = match split_step(&mesh, RADIUS) {
                Ok(step) => step,
                Err(error) => return Some(Err(error)),
            };
            let new = step.new_vertices.start as usize..step.new_vertices.end as usize;
            let chosen = match stage {
                Stage::Split => step.split,
                Stage::Pushed => step.pushed,
            };
            let new_vertices = chosen
                .positions
                .get(new)
                .map(<[Vec3]>::to_vec)
                .unwrap_or_default();
            (chosen, new_vertices)
        }
        _ => match generate(&spec, RADIUS) {
            Ok(mesh) => (mesh, Vec::new()),
            Err(error) => return Some(Err(error)),
        },
    };
    if overtaken().await {
        return None;
    }
    let measured = metrics(&mesh, RADIUS);
    if overtaken().await {
        return None;
    }
    Some(Ok(build_shown(
        spec,
        stage,
        &mesh,
        measured,
        new_vertices,
        coloring,
    )))
}

fn build_shown(
    spec: SphereSpec,
    stage: Stage,
    mesh: &TriMesh,
    measured: Metrics,
    new_vertices: Vec<Vec3>,
    coloring: Coloring,
) -> Shown {
    let colors = if (mesh.triangles.len() as u64) <= FULL_DRAW_UP_TO {
        face_colors(mesh, coloring)
    } else {
        MeshColors::Uniform(BASE_COLOR)
    };
    Shown {
        spec,
        stage,
        mesh: mesh.to_mesh().ok().map(Arc::new),
        metrics: measured,
        key: next_mesh_key(),
        new_vertices,
        colors,
    }
}

/// Surface colour of the sphere meshes.
const BASE_COLOR: Color32 = Color32::from_rgb(176, 184, 196);

/// A blue (low) to orange (high) ramp.
pub fn ramp(t: f32) -> Color32 {
    let t = t.clamp(0.0, 1.0);
    let a = egui::Rgba::from(Color32::from_rgb(60, 110, 220));
    let b = egui::Rgba::from(Color32::from_rgb(235, 235, 235));
    let c = egui::Rgba::from(Color32::from_rgb(235, 120, 40));
    let mixed = if t < 0.5 {
        a * (1.0 - t * 2.0) + b * (t * 2.0)
    } else {
        b * (2.0 - t * 2.0) + c * (t * 2.0 - 1.0)
    };
    Color32::from(mixed)
}

fn face_colors(mesh: &TriMesh, coloring: Coloring) -> MeshColors {
    let corners = |t: &[u32; 3]| {
        t.map(|i| {
            mesh.positions
                .get(i as usize)
                .copied()
                .unwrap_or(Vec3::ZERO)
        })
    };
    match coloring {
        Coloring::Plain => MeshColors::Uniform(BASE_COLOR),
        Coloring::Area => {
            let areas: Vec<f32> = mesh
                .triangles
                .iter()
                .map(|t| {
                    let [a, b, c] = corners(t);
                    (b - a).cross(c - a).length() * 0.5
                })
                .collect();
            let (lo, hi) = min_max(&areas);
            MeshColors::PerFace(areas.iter().map(|a| ramp(normalise(*a, lo, hi))).collect())
        }
        Coloring::Deviation => {
            // Distance of the face plane from the sphere at its closest point to the centre.
            let deviations: Vec<f32> = mesh
                .triangles
                .iter()
                .map(|t| {
                    let [a, b, c] = corners(t);
                    let centroid = (a + b + c) / 3.0;
                    RADIUS - centroid.length()
                })
                .collect();
            let (lo, hi) = min_max(&deviations);
            MeshColors::PerFace(
                deviations
                    .iter()
                    .map(|d| ramp(normalise(*d, lo, hi)))
                    .collect(),
            )
        }
    }
}

fn min_max(values: &[f32]) -> (f32, f32) {
    values
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        })
}

fn normalise(v: f32, lo: f32, hi: f32) -> f32 {
    if hi - lo > 1e-12 {
        (v - lo) / (hi - lo)
    } else {
        0.5
    }
}

impl crate::practice::Practises for SphereTopic {
    fn practice_topic(&self) -> gfxlab_core::practice::Topic {
        gfxlab_core::practice::Topic::Sphere
    }

    /// The question's method and budget, with the starting solid on screen
    /// (a split sphere) so that the view does not show the level asked for.
    fn pose(
        &mut self,
        given: &gfxlab_core::practice::Given,
        _solution: &gfxlab_core::practice::Solution,
    ) {
        use gfxlab_core::practice::Given;
        let (method, budget) = match *given {
            // A budget below the solid's faces cannot be planned: the solid
            // itself is shown, with the question's budget in the panel.
            Given::SphereLevel { base, budget } => (Method::Split(base), budget.max(base.faces())),
            Given::SphereCounts { base, level } => {
                (Method::Split(base), base.faces() << (2 * level))
            }
            Given::SphereUv { budget } => (Method::Uv, budget),
            _ => return,
        };
        self.state.method = method;
        self.state.budget = budget.min(MAX_TRIANGLES);
        self.state.fit = Fit::Under;
        self.budget_text = self.state.budget.to_string();
        self.replan();
        self.state.shown_level = matches!(method, Method::Split(_)).then_some(0);
        self.state.stage = Stage::Pushed;
        self.viewport.request_frame();
    }

    fn hide_answer(&mut self, hidden: bool) {
        self.answer_hidden = hidden;
    }

    /// The student's level (or UV segments and rings) as a sphere beside
    /// the right one, which the view then shows at its chosen level.
    fn show_attempt(&mut self, answers: Option<&[(&'static str, gfxlab_core::practice::Value)]>) {
        use gfxlab_core::practice::Value;
        let count = |name: &str| {
            answers?.iter().find_map(|(field, value)| match value {
                Value::Count(n) if *field == name => u32::try_from(*n).ok(),
                _ => None,
            })
        };
        let spec = match self.state.method {
            Method::Split(base) => count("level").map(|level| SphereSpec::Split { base, level }),
            Method::Uv => count("segments")
                .zip(count("rings"))
                .map(|(segments, rings)| SphereSpec::Uv { rings, segments }),
            _ => None,
        }
        .filter(|spec| spec.validate().is_ok());
        self.attempt = spec.map(|spec| Attempt {
            spec,
            mesh: (spec.triangle_count() <= ATTEMPT_DRAWN_UP_TO)
                .then(|| generate(&spec, RADIUS).ok()?.to_mesh().ok())
                .flatten()
                .map(|mesh| {
                    Arc::new(mesh.transformed(glam::Mat4::from_translation(Vec3::new(
                        ATTEMPT_OFFSET,
                        0.0,
                        0.0,
                    ))))
                }),
            key: next_mesh_key(),
        });
        if answers.is_some() {
            // The right one at its chosen level, not the starting solid.
            self.state.shown_level = None;
            self.state.stage = Stage::Pushed;
        }
        self.viewport.request_frame();
    }

    fn leave(&mut self) {
        if self.attempt.take().is_some() {
            self.viewport.request_frame();
        }
    }
}

impl Topic for SphereTopic {
    fn id(&self) -> &'static str {
        "sphere"
    }

    fn shortcuts(&self) -> &'static [(&'static str, &'static str)] {
        &[(
            "Left / Right",
            "step back / on through the split levels and their halves",
        )]
    }

    fn title(&self) -> &'static str {
        "Sphere tessellation"
    }

    fn diagrams(&self) -> &'static [crate::topic::Diagram] {
        &[crate::topic::Diagram {
            id: "chart",
            title: "Chart of each method's error against its triangles",
        }]
    }

    fn diagram_ui(&mut self, id: &str, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) -> bool {
        if id != "chart" {
            return false;
        }
        // The mesh on screen is the chart's marker.
        self.update_shown(ui.ctx(), cx.notices);
        ui.strong(format!(
            "Largest distance from the sphere against triangles, every method; \
             the mesh on screen: {}",
            self.shown.as_ref().map_or_else(
                || "none".to_owned(),
                |s| format!("{} ({} triangles)", s.spec.label(), s.metrics.faces)
            )
        ));
        panels::chart_ui(self, ui, true);
        true
    }

    fn summary(&self) -> &'static str {
        "Tessellate a sphere to a triangle budget; step through the levels and compare errors."
    }

    fn busy(&self) -> Option<String> {
        let building = self
            .building
            .as_ref()
            .map(|(spec, _, _)| format!("building {}", spec.label()));
        let comparing = self
            .comparison
            .is_busy()
            .then(|| "measuring every method at this budget".to_owned());
        match (building, comparing) {
            (Some(a), Some(b)) => Some(format!("{a}; {b}")),
            (a, b) => a.or(b),
        }
    }

    fn save(&self, state: &mut AppState) {
        state.sphere = self.state();
    }

    fn controls_ui(&mut self, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) {
        panels::controls_ui(self, ui, cx);
    }

    fn viewport_mut(&mut self) -> Option<&mut Viewport> {
        Some(&mut self.viewport)
    }

    fn practises(&mut self) -> Option<&mut dyn crate::practice::Practises> {
        Some(self)
    }

    fn sheets(&self) -> Vec<&'static str> {
        vec![COMPARISON_SHEET]
    }

    fn sheet_ui(&mut self, name: &str, ui: &mut egui::Ui, _cx: &mut TopicContext<'_>) {
        if name == COMPARISON_SHEET {
            egui::ScrollArea::vertical()
                .id_salt("comparison sheet")
                .show(ui, |ui| self.comparison_section(ui, true));
        }
    }

    fn central_ui(&mut self, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) {
        if !ui.ctx().egui_wants_keyboard_input() {
            if ui.input(|i| i.key_pressed(egui::Key::ArrowRight)) {
                self.step(true);
            }
            if ui.input(|i| i.key_pressed(egui::Key::ArrowLeft)) {
                self.step(false);
            }
        }
        self.update_shown(ui.ctx(), cx.notices);
        self.poll_export(ui.ctx(), cx.notices);
        egui::Panel::top("sphere view bar").show(ui, |ui| panels::view_bar_ui(self, ui));
        // The view keeps most of the height on a small screen or at
        // projector mode's scale.
        // (Of the window, not of what is left: a panel keeps the size of
        // its first frame, when the layout is not settled yet.)
        let room = ui.ctx().content_rect().height();
        if !cx.layout.sheets_topic_panels() {
            egui::Panel::bottom("sphere comparison")
                .resizable(true)
                .default_size((room * 0.3).clamp(100.0, 230.0))
                .min_size(100.0)
                .max_size((room * 0.45).max(100.0))
                .show(ui, |ui| self.comparison_section(ui, false));
        }
        egui::CentralPanel::no_frame().show(ui, |ui| {
            let scene = self.scene(cx);
            self.viewport.background = cx.theme.viewport_background();
            self.viewport.ui(ui, cx.render_state, &scene, &[]);
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn export_writes_each_format_and_refuses_others() {
        let dir = std::env::temp_dir().join(format!("gfxlab-export-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let spec = SphereSpec::Split {
            base: Base::Octahedron,
            level: 1,
        };
        for name in ["s.glb", "s.gltf", "s.obj"] {
            let path = dir.join(name);
            let encoded = encode_sphere(&spec, name).expect("export");
            assert!(encoded.what.contains("32 triangles"), "{}", encoded.what);
            files::write_atomically(&path, &encoded.bytes).expect("write");
            let back = gfxlab_core::load_mesh_file(&path).expect("reads back");
            assert_eq!(back.face_count(), 32, "{name}");
        }
        let refused = encode_sphere(&spec, "s.png")
            .err()
            .expect("not a mesh format");
        assert!(refused.contains(".glb"), "{refused}");
        std::fs::remove_dir_all(&dir).expect("clean up");
    }
}
