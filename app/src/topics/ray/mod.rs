//! Ray–sphere topic (exam part a): drag the ray and the sphere, and watch the
//! quadratic, its roots, the case, the hit point and the normal update live.

mod eye_view;
mod panels;
mod section;

use std::sync::Arc;

use egui::Color32;
use gfxlab_core::ray_sphere::{
    Case, Intersection, Precision, Preset, RaySphereQuery, Solver, closest_approach, intersect,
};
use glam::{DVec3, Vec3};

use crate::history::History;
use crate::state::AppState;
use crate::state::ray::{Layout, RayState};
use crate::topic::{Topic, TopicContext};
use crate::viewport::{
    Label, LineSet, MeshColors, PointSet, Scene, SceneMesh, Shading, Surface, Viewport,
    scene::next_mesh_key,
};

/// The part of the state that undo/redo steps through.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Edit {
    pub query: RaySphereQuery,
    pub solver: Solver,
    pub precision: Precision,
}

/// Colours shared by the views so each thing reads the same everywhere.
pub(crate) mod palette {
    use egui::Color32;
    pub const EYE: Color32 = Color32::from_rgb(250, 250, 250);
    pub const RAY: Color32 = Color32::from_rgb(255, 170, 60);
    pub const CENTRE: Color32 = Color32::from_rgb(110, 170, 255);
    pub const SPHERE: Color32 = Color32::from_rgb(110, 170, 255);
    pub const HIT: Color32 = Color32::from_rgb(255, 80, 80);
    pub const ROOT: Color32 = Color32::from_rgb(255, 220, 90);
    pub const NORMAL: Color32 = Color32::from_rgb(120, 230, 120);
    pub const PERPENDICULAR: Color32 = Color32::from_rgb(200, 140, 255);
    /// A student's own answer, beside the right one.
    pub const STUDENT: Color32 = crate::practice::STUDENT;
}

/// How finely the 3D view's sphere is tessellated: the icosahedron split
/// four times (5,120 triangles), smooth-shaded, so it reads as a sphere and
/// not as a polyhedron at any size the view shows it.
const SPHERE_LEVEL: u32 = 4;

/// Sphere mesh for the 3D view: a unit icosphere, scaled and moved per frame.
fn unit_sphere() -> gfxlab_core::Mesh {
    use gfxlab_core::tessellation::{Base, SphereSpec, generate};
    let spec = SphereSpec::Split {
        base: Base::Icosahedron,
        level: SPHERE_LEVEL,
    };
    generate(&spec, 1.0)
        .ok()
        .and_then(|mesh| mesh.to_mesh().ok())
        .expect("a level-4 icosphere is far inside every size limit")
}

pub struct RayTopic {
    pub(crate) edit: Edit,
    pub(crate) layout: Layout,
    pub(crate) far_distance_radii: f64,
    pub(crate) result: Result<Intersection, String>,
    pub(crate) history: History<Edit>,
    /// The last edit that was refused, in words.
    pub(crate) rejection: Option<String>,
    pub(crate) section: section::SectionView,
    pub(crate) eye_view: eye_view::EyeView,
    pub viewport: Viewport,
    sphere_unit: Arc<gfxlab_core::Mesh>,
    sphere_mesh: Option<(RaySphereQuery, Arc<gfxlab_core::Mesh>, u64)>,
    dragging_3d: bool,
    /// What practice mode hides and marks in the views.
    pub(crate) practice: section::PracticeMarks,
}

/// The f(t) plot's sheet in the compact layout.
const PLOT_SHEET: &str = "Plot";

impl RayTopic {
    pub fn new(state: &RayState) -> Self {
        let query = if state.query.validate().is_ok() && fits_view(&state.query).is_ok() {
            state.query
        } else {
            Preset::OutsideHit.query()
        };
        let edit = Edit {
            query,
            solver: state.solver,
            precision: state.precision,
        };
        let mut viewport = Viewport::new(state.camera.unwrap_or_default());
        if state.camera.is_none() {
            viewport.request_frame();
        }
        let far = if state.far_distance_radii.is_finite() {
            state.far_distance_radii.clamp(1.0, 1e6)
        } else {
            4100.0
        };
        let mut topic = Self {
            edit,
            layout: state.layout,
            far_distance_radii: far,
            result: Err(String::new()),
            history: History::default(),
            rejection: None,
            section: section::SectionView::default(),
            eye_view: eye_view::EyeView::default(),
            viewport,
            sphere_unit: Arc::new(unit_sphere()),
            sphere_mesh: None,
            dragging_3d: false,
            practice: section::PracticeMarks::default(),
        };
        topic.recompute();
        topic
    }

    pub fn state(&self) -> RayState {
        RayState {
            query: self.edit.query,
            solver: self.edit.solver,
            precision: self.edit.precision,
            layout: self.layout,
            far_distance_radii: self.far_distance_radii,
            camera: self.viewport.saved_camera(),
        }
    }

    pub fn query(&self) -> &RaySphereQuery {
        &self.edit.query
    }

    /// The cross-section's handle the arrow keys move (0 E, 1 the tip of
    /// D, 2 C, 3 the radius), if one is selected.
    pub fn selected_handle(&self) -> Option<usize> {
        self.section.selected()
    }

    /// Selects the handle the arrow keys move, as a click on it does.
    pub fn select_handle(&mut self, handle: Option<usize>) {
        self.section.select(handle);
    }

    /// How many pixels the eye view traced for the image on screen (a
    /// sixteenth of them while a handle is dragged).
    pub fn eye_view_pixels(&self) -> usize {
        self.eye_view.traced()
    }

    /// Screen positions of the cross-section's handles (E, E + D, C, radius).
    pub fn section_handles(&self) -> &[egui::Pos2] {
        self.section.last_handles()
    }

    pub fn intersection(&self) -> Option<&Intersection> {
        self.result.as_ref().ok()
    }

    /// The intersection as the views may show it: none while a practice
    /// question hides its answer.
    pub(crate) fn shown(&self) -> Option<&Intersection> {
        if self.practice.hidden {
            None
        } else {
            self.intersection()
        }
    }

    pub(crate) fn recompute(&mut self) {
        self.result = intersect(&self.edit.query, self.edit.solver, self.edit.precision)
            .map_err(|e| e.to_string());
    }

    /// Try a new scene: accepted when valid, otherwise refused with a reason
    /// and the current scene stays. `record` puts the old one on the undo stack.
    pub(crate) fn propose(&mut self, query: RaySphereQuery, record: bool) -> bool {
        if query == self.edit.query {
            return true;
        }
        match query
            .validate()
            .map_err(|e| e.to_string())
            .and_then(|()| fits_view(&query))
        {
            Ok(()) => {
                if record {
                    self.history.record(&self.edit);
                }
                self.edit.query = query;
                self.rejection = None;
                self.recompute();
                true
            }
            Err(error) => {
                self.rejection = Some(format!("That change was not applied: {error}."));
                false
            }
        }
    }

    pub(crate) fn set_edit(&mut self, edit: Edit, record: bool) {
        if edit == self.edit {
            return;
        }
        if record {
            self.history.record(&self.edit);
        }
        self.edit = edit;
        self.recompute();
    }

    pub fn apply_preset(&mut self, preset: Preset) {
        self.propose(preset.query(), true);
        self.viewport.request_frame();
    }

    /// Draggable points, in this order: eye, direction tip, centre, radius handle.
    pub(crate) fn handles(query: &RaySphereQuery, radius_direction: DVec3) -> [DVec3; 4] {
        [
            query.eye,
            query.eye + query.direction,
            query.centre,
            query.centre + radius_direction * query.radius,
        ]
    }

    /// Move handle `index` to `position` (world space).
    pub(crate) fn moved_handle(
        query: &RaySphereQuery,
        index: usize,
        position: DVec3,
    ) -> RaySphereQuery {
        let mut next = *query;
        match index {
            0 => next.eye = position,
            1 => next.direction = position - query.eye,
            2 => {
                // Moving the centre carries the sphere; the ray stays.
                next.centre = position;
            }
            _ => next.radius = (position - query.centre).length(),
        }
        next
    }

    fn sphere_mesh(&mut self) -> (Arc<gfxlab_core::Mesh>, u64) {
        let query = self.edit.query;
        // The cached mesh is for exactly this centre and radius (bitwise).
        if let Some((q, mesh, key)) = &self.sphere_mesh
            && q.centre.to_array().map(f64::to_bits) == query.centre.to_array().map(f64::to_bits)
            && q.radius.to_bits() == query.radius.to_bits()
        {
            return (Arc::clone(mesh), *key);
        }
        let transform = glam::Mat4::from_scale_rotation_translation(
            Vec3::splat(query.radius as f32),
            glam::Quat::IDENTITY,
            query.centre.as_vec3(),
        );
        let mesh = Arc::new(self.sphere_unit.transformed(transform));
        let key = next_mesh_key();
        self.sphere_mesh = Some((query, Arc::clone(&mesh), key));
        (mesh, key)
    }

    fn scene_3d(&mut self) -> (Scene, Vec<Vec3>) {
        let query = self.edit.query;
        let (mesh, key) = self.sphere_mesh();
        let mut scene = Scene::default();
        scene.meshes.push(SceneMesh {
            key,
            mesh,
            shading: Shading::Smooth,
            colors: MeshColors::Uniform(palette::SPHERE),
            surface: Surface::Translucent(0.35),
            wireframe: None,
            material: crate::viewport::Material::Lit,
        });
        let e = query.eye.as_vec3();
        let reach = ray_reach(&query, self.shown());
        let d = query.direction.normalize_or_zero().as_vec3();
        scene.lines.push(LineSet::new(
            vec![[e, e + d * reach as f32]],
            palette::RAY,
            2.5,
        ));
        scene.lines.push(
            LineSet::new(vec![[e, e - d * reach as f32]], palette::RAY, 1.5).dashed(7.0, 6.0),
        );
        // The direction vector D itself, from E to E + D.
        scene.lines.push(
            LineSet::new(
                vec![[e, (query.eye + query.direction).as_vec3()]],
                palette::RAY,
                5.0,
            )
            .on_top(),
        );
        if let Ok((_, foot, distance)) = closest_approach(&query)
            && distance > query.radius * 1e-6
            && !self.practice.hidden
        {
            scene.lines.push(
                LineSet::new(
                    vec![[query.centre.as_vec3(), foot.as_vec3()]],
                    palette::PERPENDICULAR,
                    1.5,
                )
                .dashed(4.0, 4.0)
                .on_top(),
            );
            scene.labels.push(Label {
                position: ((query.centre + foot) * 0.5).as_vec3(),
                text: format!("l = {}", panels::num(distance)),
                color: palette::PERPENDICULAR,
            });
        }
        for (name, position) in self.practice.positions(&query) {
            scene
                .points
                .push(PointSet::new(vec![position.as_vec3()], palette::STUDENT, 5.0).on_top());
            scene.labels.push(Label {
                position: position.as_vec3(),
                text: format!("your {name}"),
                color: palette::STUDENT,
            });
        }
        if let Some(result) = self.shown() {
            if let Some((t1, t2)) = result.roots {
                let roots: Vec<Vec3> = [t1, t2]
                    .iter()
                    .map(|t| (query.eye + query.direction * *t).as_vec3())
                    .collect();
                scene
                    .points
                    .push(PointSet::new(roots, palette::ROOT, 4.5).on_top());
            }
            if let Some(hit) = result.hit {
                let p = hit.point.as_vec3();
                scene
                    .points
                    .push(PointSet::new(vec![p], palette::HIT, 6.0).on_top());
                let length = (query.radius * 0.6) as f32;
                scene.lines.push(
                    LineSet::new(
                        vec![[p, p + hit.normal.as_vec3() * length]],
                        palette::NORMAL,
                        3.0,
                    )
                    .on_top(),
                );
                scene.labels.push(Label {
                    position: p + hit.normal.as_vec3() * length,
                    text: if result.case == Case::Inside {
                        "N = C − P".into()
                    } else {
                        "N = P − C".into()
                    },
                    color: palette::NORMAL,
                });
            }
        }
        let handles = Self::handles(&query, self.section.radius_direction(&query));
        let handle_points: Vec<Vec3> = handles.iter().map(|h| h.as_vec3()).collect();
        scene
            .points
            .push(PointSet::new(vec![handle_points[0]], palette::EYE, 7.0).on_top());
        scene
            .points
            .push(PointSet::new(vec![handle_points[1]], palette::RAY, 6.0).on_top());
        scene
            .points
            .push(PointSet::new(vec![handle_points[2]], palette::CENTRE, 6.0).on_top());
        scene
            .points
            .push(PointSet::new(vec![handle_points[3]], palette::SPHERE, 5.0).on_top());
        for (text, position) in [
            ("E", handle_points[0]),
            ("E + D", handle_points[1]),
            ("C", handle_points[2]),
        ] {
            scene.labels.push(Label {
                position,
                text: text.to_owned(),
                color: Color32::WHITE,
            });
        }
        for set in &mut scene.points {
            set.framing = crate::viewport::Framing::Include;
        }
        (scene, handle_points)
    }

    fn viewport_ui(&mut self, ui: &mut egui::Ui, cx: &TopicContext<'_>) {
        let (scene, handles) = self.scene_3d();
        self.viewport.background = cx.theme.viewport_background();
        let response = self.viewport.ui(ui, cx.render_state, &scene, &handles);
        match response.handle_drag {
            Some(drag) => {
                let record = !self.dragging_3d;
                self.dragging_3d = true;
                let next =
                    Self::moved_handle(&self.edit.query, drag.index, drag.position.as_dvec3());
                self.propose(next, record);
            }
            None => self.dragging_3d = false,
        }
        if response.hovered_handle.is_some() {
            ui.ctx().set_cursor_icon(egui::CursorIcon::Grab);
        }
    }
}

/// The largest coordinate (and radius) a scene may have in this topic: the 3D
/// view draws in single precision (f32, good to about 3.4e38), and the ray,
/// the perpendicular and the labels are sums of these numbers, so the scene
/// is kept well inside that range. The command line (`gfxlab ray`), which
/// draws nothing, takes any finite f64.
pub const VIEW_LIMIT: f64 = 1e15;

/// Refuses a scene the 3D view cannot draw: any coordinate of E, D, C or
/// E + D, or the radius, beyond ±[`VIEW_LIMIT`].
pub fn fits_view(query: &RaySphereQuery) -> Result<(), String> {
    let parts = [
        ("eye point E", query.eye),
        ("direction D", query.direction),
        ("centre C", query.centre),
        ("direction's tip E + D", query.eye + query.direction),
    ];
    for (what, v) in parts {
        if let Some(x) = v.to_array().into_iter().find(|x| x.abs() > VIEW_LIMIT) {
            return Err(format!(
                "the {what} has a coordinate of {x:e}; this view draws in single precision, \
                 so coordinates must stay between \u{2212}1e15 and 1e15 \
                 (`gfxlab ray` takes larger ones)"
            ));
        }
    }
    if query.radius > VIEW_LIMIT {
        return Err(format!(
            "the radius {:e} is larger than this view can draw (at most 1e15)",
            query.radius
        ));
    }
    Ok(())
}

/// How far to draw the ray: past both roots and the sphere, in units of |D|.
pub(crate) fn ray_reach(query: &RaySphereQuery, result: Option<&Intersection>) -> f64 {
    let span = (query.centre - query.eye).length() + 2.0 * query.radius;
    let mut reach = span * 1.3;
    if let Some((t1, t2)) = result.and_then(|r| r.roots) {
        let d = query.direction.length();
        reach = reach.max(t1.abs() * d * 1.2).max(t2.abs() * d * 1.2);
    }
    reach.max(1e-6)
}

impl crate::practice::Practises for RayTopic {
    fn practice_topic(&self) -> gfxlab_core::practice::Topic {
        gfxlab_core::practice::Topic::Ray
    }

    fn pose(
        &mut self,
        given: &gfxlab_core::practice::Given,
        _solution: &gfxlab_core::practice::Solution,
    ) {
        if let gfxlab_core::practice::Given::RaySolve(query) = given {
            // One undo step back to the scene before; the stable solver in
            // f64, as the working uses.
            if self.propose(*query, true) {
                let edit = Edit {
                    solver: Solver::Stable,
                    precision: Precision::F64,
                    ..self.edit
                };
                self.set_edit(edit, false);
                self.viewport.request_frame();
            }
        }
    }

    fn hide_answer(&mut self, hidden: bool) {
        self.practice.hidden = hidden;
    }

    fn show_attempt(&mut self, answers: Option<&[(&'static str, gfxlab_core::practice::Value)]>) {
        use gfxlab_core::practice::Value;
        let answers = answers.unwrap_or_default();
        self.practice.roots = answers
            .iter()
            .filter_map(|(name, value)| match (name, value) {
                (&("t1" | "t2"), Value::Number(t)) => Some((*name, *t)),
                _ => None,
            })
            .collect();
        self.practice.point = answers.iter().find_map(|(name, value)| match value {
            Value::Vector(p) if *name == "point" => Some(DVec3::from_array(*p)),
            _ => None,
        });
    }
}

impl Topic for RayTopic {
    fn id(&self) -> &'static str {
        "ray"
    }

    fn shortcuts(&self) -> &'static [(&'static str, &'static str)] {
        &[
            (
                "Click or drag a handle",
                "select E, the tip of D, C or r in the cross-section",
            ),
            ("Arrow keys", "move the selected handle a tenth of a unit"),
            ("Shift+arrow keys", "move it a hundredth"),
            ("Esc", "let the handle go"),
            ("Ctrl+Z / Ctrl+Shift+Z", "undo / redo"),
        ]
    }

    fn title(&self) -> &'static str {
        "Ray\u{2013}sphere"
    }

    fn diagrams(&self) -> &'static [crate::topic::Diagram] {
        &[
            crate::topic::Diagram {
                id: "section",
                title: "Cross-section: the ray, the sphere and the hit",
            },
            crate::topic::Diagram {
                id: "plot",
                title: "Plot of f(t) = a t\u{b2} + b t + c with its roots",
            },
        ]
    }

    fn diagram_ui(&mut self, id: &str, ui: &mut egui::Ui, _cx: &mut TopicContext<'_>) -> bool {
        match id {
            "section" => self.section_ui(ui),
            "plot" => panels::plot_ui(self, ui),
            _ => return false,
        }
        true
    }

    fn summary(&self) -> &'static str {
        "Drag a ray and a sphere; watch the quadratic, its roots and the hit."
    }

    fn save(&self, state: &mut AppState) {
        state.ray = self.state();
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
        vec![PLOT_SHEET]
    }

    fn handles(&self, frame: u64) -> Vec<(String, egui::Pos2)> {
        self.section.handles_drawn(frame)
    }

    fn sheet_ui(&mut self, name: &str, ui: &mut egui::Ui, _cx: &mut TopicContext<'_>) {
        if name == PLOT_SHEET {
            panels::plot_ui(self, ui);
        }
    }

    fn central_ui(&mut self, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) {
        let mut edit = self.edit;
        if self.history.handle_shortcuts(ui.ctx(), &mut edit) {
            self.edit = edit;
            self.recompute();
        }
        egui::Panel::top("ray view bar").show(ui, |ui| panels::view_bar_ui(self, ui));
        if !cx.layout.sheets_topic_panels() {
            egui::Panel::bottom("ray plot")
                .resizable(true)
                .default_size(190.0)
                .min_size(120.0)
                .show(ui, |ui| panels::plot_ui(self, ui));
        }
        egui::CentralPanel::no_frame().show(ui, |ui| match self.layout {
            Layout::CrossSection => self.section_ui(ui),
            Layout::ThreeD => self.viewport_ui(ui, cx),
            Layout::Both => {
                let width = ui.available_width();
                let height = ui.available_height();
                // (A view taller than wide on a desktop keeps them side by side.)
                if height > width && cx.layout != crate::layout::Layout::Wide {
                    // A view taller than wide (a phone upright): one above the other.
                    ui.vertical(|ui| {
                        ui.spacing_mut().item_spacing.y = 2.0;
                        let half = ((height - 2.0) * 0.5).max(16.0);
                        ui.allocate_ui(egui::vec2(width, half), |ui| self.section_ui(ui));
                        ui.allocate_ui(egui::vec2(width, half), |ui| self.viewport_ui(ui, cx));
                    });
                } else {
                    ui.horizontal(|ui| {
                        ui.spacing_mut().item_spacing.x = 2.0;
                        let half = ((width - 2.0) * 0.5).max(16.0);
                        ui.allocate_ui(egui::vec2(half, height), |ui| self.section_ui(ui));
                        ui.allocate_ui(egui::vec2(half, height), |ui| self.viewport_ui(ui, cx));
                    });
                }
            }
        });
    }
}

impl RayTopic {
    fn section_ui(&mut self, ui: &mut egui::Ui) {
        let query = self.edit.query;
        let result = self.shown().copied();
        if let Some(change) = self.section.ui(ui, &query, result.as_ref(), &self.practice) {
            self.propose(change.query, change.starts_drag);
        }
    }
}
