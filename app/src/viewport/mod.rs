//! The shared 3D viewport: any topic hands it a [`Scene`] of plain data and
//! gets back what the user did (camera gestures are handled here; handle
//! drags are reported so the topic can move its own data).

pub mod camera;
pub mod gpu;
pub mod scene;

use egui::{Color32, Pos2, Rect, Sense, Vec2};
use glam::{Mat4, Vec3};

pub use camera::{OrbitCamera, WorldRay};
pub use gpu::EXPANDED_UP_TO;

fn transparent_key() -> egui::Id {
    egui::Id::unique("viewport transparent background")
}

/// Leave the 3D views' background transparent (figures for slides), or
/// draw it (`false`, as always in the window).
pub fn set_transparent_background(ctx: &egui::Context, transparent: bool) {
    ctx.data_mut(|d| d.insert_temp(transparent_key(), transparent));
}

fn transparent_background(ctx: &egui::Context) -> bool {
    ctx.data(|d| d.get_temp::<bool>(transparent_key()).unwrap_or(false))
}
use gpu::{FrameSpec, ViewportRenderer, project_to_pixels};
pub use scene::{
    Depth, Framing, Label, LineSet, LineStyle, Material, MeshColors, PointSet, Scene, SceneMesh,
    Shading, Surface, Wireframe,
};

/// How close (in points) the pointer must be to grab a handle.
pub const HANDLE_PICK_RADIUS: f32 = 8.0;

/// A handle drag in progress: where the handle should move to now.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandleDrag {
    pub index: usize,
    pub position: Vec3,
}

/// What happened in the viewport this frame.
pub struct ViewportResponse {
    pub response: egui::Response,
    /// Screen rect of the image.
    pub rect: Rect,
    pub clip_from_world: Mat4,
    /// The world-space ray under the pointer, when the pointer is over the viewport.
    pub pointer_ray: Option<WorldRay>,
    /// The handle under the pointer (within [`HANDLE_PICK_RADIUS`]).
    pub hovered_handle: Option<usize>,
    /// The handle being dragged and where it goes.
    pub handle_drag: Option<HandleDrag>,
    /// True when a gesture this frame (orbit, pan, zoom, frame or reset keys,
    /// double-click) changed the camera; framing a newly opened scene and
    /// [`Viewport::set_camera`] do not count. A view linked to this one copies
    /// [`Viewport::camera`] when it is set.
    pub camera_changed_by_user: bool,
    /// How many of the scene's [`Scene::optional_labels`] were left out
    /// because they would have overlapped.
    pub labels_left_out: usize,
}

impl ViewportResponse {
    /// Screen position (egui points) of a world point, if in front of the camera.
    pub fn project(&self, point: Vec3) -> Option<Pos2> {
        project_to_pixels(&self.clip_from_world, point, self.rect.size())
            .map(|p| p + self.rect.min.to_vec2())
    }
}

/// The nearest of `points` to `pointer` within `max_distance` (screen points).
pub fn nearest_on_screen(
    clip_from_world: &Mat4,
    rect: Rect,
    points: &[Vec3],
    pointer: Pos2,
    max_distance: f32,
) -> Option<usize> {
    points
        .iter()
        .enumerate()
        .filter_map(|(i, p)| {
            let screen = project_to_pixels(clip_from_world, *p, rect.size())? + rect.min.to_vec2();
            let d = screen.distance(pointer);
            (d <= max_distance).then_some((i, d))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

#[derive(Clone, Copy, Debug)]
struct Grab {
    index: usize,
    /// Plane the handle moves in: through its start position, facing the camera.
    plane_point: Vec3,
    plane_normal: Vec3,
    /// Handle position minus the pointer ray's hit when the grab started.
    offset: Vec3,
}

/// Camera, GPU target and gesture state of one 3D view.
///
/// Each `Viewport` owns its renderer (colour and depth targets, egui texture,
/// uniform buffers), so several can be drawn in one frame. Two views with a
/// linked camera copy the camera of the one the user moved into the other:
///
/// ```ignore
/// let left_moved = left.ui(ui, rs, &scene_a, &[]).camera_changed_by_user;
/// let right_moved = right.ui(ui, rs, &scene_b, &[]).camera_changed_by_user;
/// if left_moved {
///     right.set_camera(left.camera());
///     ui.ctx().request_repaint(); // `right` was drawn before the change
/// } else if right_moved {
///     left.set_camera(right.camera());
///     ui.ctx().request_repaint();
/// }
/// ```
pub struct Viewport {
    pub camera: OrbitCamera,
    pub background: Color32,
    renderer: Option<ViewportRenderer>,
    grab: Option<Grab>,
    /// Frame the scene on the next draw (after a new mesh was opened).
    frame_pending: bool,
    /// The last automatic framing, while the camera is as it left it.
    auto_framed: Option<AutoFrame>,
    /// Whether the last [`Viewport::ui`] call moved the camera by a gesture.
    camera_changed_by_user: bool,
    /// Where the last [`Viewport::ui`] call drew the view, and in which
    /// frame (egui's frame count), for figures of the 3D view alone.
    drawn: Option<(u64, Rect)>,
}

/// An automatic framing: the view's aspect then, and the camera it gave.
#[derive(Clone, Copy, Debug)]
struct AutoFrame {
    aspect: f32,
    camera: OrbitCamera,
}

impl Default for Viewport {
    fn default() -> Self {
        Self::new(OrbitCamera::default())
    }
}

impl Viewport {
    pub fn new(camera: OrbitCamera) -> Self {
        Self {
            camera: camera.sanitized(),
            background: Color32::from_rgb(30, 32, 38),
            renderer: None,
            grab: None,
            frame_pending: false,
            auto_framed: None,
            camera_changed_by_user: false,
            drawn: None,
        }
    }

    /// Where the view was drawn in the frame that `ctx` finished last;
    /// `None` when it was not drawn then (a topic showing another view).
    pub fn drawn_in_last_frame(&self, ctx: &egui::Context) -> Option<Rect> {
        let (frame, rect) = self.drawn?;
        (frame + 1 == ctx.cumulative_frame_nr()).then_some(rect)
    }

    /// The egui texture the view is shown with; `None` before its first
    /// draw on a GPU.
    pub fn texture_id(&self) -> Option<egui::TextureId> {
        self.renderer.as_ref()?.texture_id()
    }

    /// The camera (a copy; the camera state is plain data).
    pub fn camera(&self) -> OrbitCamera {
        self.camera
    }

    /// Replace the camera, e.g. with that of a linked view. Non-finite or out
    /// of range values are replaced by defaults; a pending "frame the scene"
    /// is dropped, since the caller chose the view. This is not a user
    /// change: [`Viewport::camera_changed_by_user`] stays as it was.
    pub fn set_camera(&mut self, camera: OrbitCamera) {
        self.camera = camera.sanitized();
        self.frame_pending = false;
        self.auto_framed = None;
    }

    /// Whether the last [`Viewport::ui`] call changed the camera by a user
    /// gesture (the same as that call's
    /// [`ViewportResponse::camera_changed_by_user`]).
    pub fn camera_changed_by_user(&self) -> bool {
        self.camera_changed_by_user
    }

    /// Frame the scene on the next draw.
    pub fn request_frame(&mut self) {
        self.frame_pending = true;
    }

    /// The camera worth saving: `None` while the view still waits to be framed
    /// (a topic never shown), so the next start frames it too.
    pub fn saved_camera(&self) -> Option<OrbitCamera> {
        (!self.frame_pending).then_some(self.camera)
    }

    /// Back to the default orientation, framed, on the next draw.
    pub fn request_reset(&mut self) {
        self.camera = OrbitCamera::default();
        self.frame_pending = true;
    }

    /// Draw `scene` filling the available space. `handles` are the points a
    /// user may drag; `render_state` is `None` when no GPU adapter exists.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        render_state: Option<&egui_wgpu::RenderState>,
        scene: &Scene,
        handles: &[Vec3],
    ) -> ViewportResponse {
        let size = ui.available_size().max(Vec2::splat(16.0));
        let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
        self.drawn = Some((ui.ctx().cumulative_frame_nr(), rect));
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "3D viewport"));
        let aspect = rect.width() / rect.height().max(1.0);

        // Framed once there is something to frame: a mesh built in the
        // background is framed when it arrives, as one built at once is.
        // Until the camera is moved, the framing follows the view's shape
        // (the side panels settling in the first frames, a window resized),
        // any change of it: a mesh framed at the start is not cut off by a
        // narrower view, and the framing is the one of the view as drawn.
        if self.frame_pending
            && let Some((centre, radius)) = scene.bounding_sphere()
        {
            self.frame_pending = false;
            self.camera.frame_sphere(centre, radius, aspect);
            self.auto_framed = Some(AutoFrame {
                aspect,
                camera: self.camera,
            });
        } else if let Some(framed) = self.auto_framed {
            if framed.camera != self.camera {
                self.auto_framed = None;
            } else if framed.aspect.to_bits() != aspect.to_bits()
                && let Some((centre, radius)) = scene.bounding_sphere()
            {
                self.camera.frame_sphere(centre, radius, aspect);
                self.auto_framed = Some(AutoFrame {
                    aspect,
                    camera: self.camera,
                });
            }
        }

        // Camera gestures.
        let camera_before_gestures = self.camera;
        let pointer = response
            .hover_pos()
            .or_else(|| response.interact_pointer_pos());
        let ray_at = |camera: &OrbitCamera, pos: Pos2| {
            let uv = (pos - rect.min) / rect.size();
            camera.ray_through(glam::Vec2::new(uv.x, uv.y), aspect)
        };
        let clip_before = self.camera.clip_from_world(aspect);
        // A fingertip's reach where the layout asks for taller controls.
        let reach = HANDLE_PICK_RADIUS.max(ui.spacing().interact_size.y * 0.5);
        let hovered_handle =
            pointer.and_then(|p| nearest_on_screen(&clip_before, rect, handles, p, reach));
        // Two fingers or more on the view: they pan and pinch, and the
        // first finger's drag neither orbits nor moves a handle.
        let touches = ui
            .input(egui::InputState::multi_touch)
            .filter(|touch| rect.contains(touch.center_pos));
        if touches.is_some() {
            self.grab = None;
        }

        if touches.is_none() && response.drag_started_by(egui::PointerButton::Primary) {
            // Pick where the button went down: a drag only "starts" after the
            // pointer has already moved a few pixels.
            let press = ui.input(|i| i.pointer.press_origin());
            let pressed_on =
                press.and_then(|p| nearest_on_screen(&clip_before, rect, handles, p, reach));
            self.grab = pressed_on.and_then(|index| {
                let start = *handles.get(index)?;
                let pos = press?;
                let ray = ray_at(&self.camera, pos);
                let normal = self.camera.backward();
                let hit = ray.hit_plane(start, normal)?;
                Some(Grab {
                    index,
                    plane_point: start,
                    plane_normal: normal,
                    offset: start - hit,
                })
            });
        }
        if !response.dragged() {
            self.grab = None;
        }
        let mut handle_drag = None;
        if let Some(grab) = self.grab {
            if let Some(pos) = response.interact_pointer_pos() {
                let ray = ray_at(&self.camera, pos);
                if let Some(hit) = ray.hit_plane(grab.plane_point, grab.plane_normal) {
                    let position = hit + grab.offset;
                    if position.is_finite() {
                        handle_drag = Some(HandleDrag {
                            index: grab.index,
                            position,
                        });
                    }
                }
            }
        } else if let Some(touch) = touches {
            let delta = touch.translation_delta;
            self.camera
                .pan(glam::Vec2::new(delta.x, delta.y), rect.height());
        } else {
            let delta = response.drag_delta();
            let delta = glam::Vec2::new(delta.x, delta.y);
            let panning = response.dragged_by(egui::PointerButton::Secondary)
                || response.dragged_by(egui::PointerButton::Middle)
                || (response.dragged_by(egui::PointerButton::Primary)
                    && ui.input(|i| i.modifiers.shift));
            if panning {
                self.camera.pan(delta, rect.height());
            } else if response.dragged_by(egui::PointerButton::Primary) {
                self.camera.orbit(delta);
            }
        }
        if let Some(touch) = touches {
            // The pinch's spread: the scene under the fingers grows with it.
            let spread = touch.zoom_delta;
            if spread.is_finite() && spread > 0.0 && (spread - 1.0).abs() > 1e-6 {
                let toward = ray_at(&self.camera, touch.center_pos)
                    .hit_plane(self.camera.target, self.camera.backward());
                self.camera.zoom_toward(1.0 / spread, toward);
            }
        } else if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y + i.zoom_delta().ln() * 400.0);
            if scroll.abs() > 0.0 {
                let factor = (-scroll * 0.002).exp();
                let toward = pointer.and_then(|p| {
                    ray_at(&self.camera, p).hit_plane(self.camera.target, self.camera.backward())
                });
                self.camera.zoom_toward(factor, toward);
            }
        }
        let keys_free = !ui.ctx().egui_wants_keyboard_input();
        let frame_now =
            response.double_clicked() || (keys_free && ui.input(|i| i.key_pressed(egui::Key::F)));
        if frame_now && let Some((centre, radius)) = scene.bounding_sphere() {
            self.camera.frame_sphere(centre, radius, aspect);
        }
        if keys_free && ui.input(|i| i.key_pressed(egui::Key::R)) {
            self.camera.reset(scene.bounding_sphere(), aspect);
        }

        self.camera_changed_by_user = self.camera != camera_before_gestures;

        let clip_from_world = self.camera.clip_from_world(aspect);
        let pointer_ray = response.hover_pos().map(|p| ray_at(&self.camera, p));

        // Draw.
        let painter = ui.painter_at(rect);
        if let Some(render_state) = render_state {
            let renderer = self
                .renderer
                .get_or_insert_with(|| ViewportRenderer::new(render_state));
            let ppp = ui.ctx().pixels_per_point();
            let size_px = [
                (rect.width() * ppp).round().max(1.0) as u32,
                (rect.height() * ppp).round().max(1.0) as u32,
            ];
            let texture = renderer.render(
                render_state,
                &FrameSpec {
                    size: size_px,
                    camera: self.camera,
                    background: if transparent_background(ui.ctx()) {
                        Color32::TRANSPARENT
                    } else {
                        self.background
                    },
                    scale: ppp,
                },
                scene,
            );
            painter.image(
                texture,
                rect,
                Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                Color32::WHITE,
            );
        } else {
            painter.rect_filled(rect, 0.0, self.background);
            painter.text(
                    rect.center(),
                    egui::Align2::CENTER_CENTER,
                    "The 3D view needs a graphics adapter (Vulkan, Metal, DirectX or OpenGL),\nand none was found.",
                    egui::FontId::proportional(14.0),
                    Color32::LIGHT_GRAY,
                );
        }

        let mut result = ViewportResponse {
            response,
            rect,
            clip_from_world,
            pointer_ray,
            hovered_handle: self.grab.map(|g| g.index).or(hovered_handle),
            handle_drag,
            camera_changed_by_user: self.camera_changed_by_user,
            labels_left_out: 0,
        };
        result.labels_left_out = draw_labels(&painter, &result, scene, handles);
        draw_axes_gizmo(&painter, rect, &self.camera);
        result
    }
}

/// The labels of the scene, each up and to the right of its point unless
/// that covers another label, a handle or a labelled point (then moved
/// nearby with a leader line; see [`crate::labels`]); then the optional
/// labels where they fit. How many optional labels were left out.
fn draw_labels(
    painter: &egui::Painter,
    viewport: &ViewportResponse,
    scene: &Scene,
    handles: &[Vec3],
) -> usize {
    /// The part of a handle or a labelled point a label must leave clear:
    /// its centre (a label may touch its own point's dot, as drawn before).
    const DOT: f32 = 1.5;
    let font = egui::FontId::proportional(13.0);
    let points: Vec<Option<egui::Pos2>> = scene
        .labels
        .iter()
        .chain(&scene.optional_labels)
        .map(|label| viewport.project(label.position))
        .collect();
    let obstacles = handles
        .iter()
        .filter_map(|h| viewport.project(*h))
        .chain(points.iter().flatten().copied())
        .map(|p| crate::labels::Layout::dot(p, DOT));
    let mut layout = crate::labels::Layout::new(viewport.rect, obstacles);
    let required = scene.labels.len();
    let mut left_out = 0;
    let labels = scene.labels.iter().chain(&scene.optional_labels);
    for (i, (label, point)) in labels.zip(points).enumerate() {
        let Some(point) = point else {
            continue;
        };
        let (galley, wanted) = crate::labels::measure(
            painter,
            label.text.clone(),
            font.clone(),
            label.color,
            point + egui::vec2(6.0, -6.0),
            egui::Align2::LEFT_BOTTOM,
        );
        // The backdrop is part of the label.
        let placed = if i < required {
            layout.place(point, wanted.expand(2.0))
        } else if let Some(placed) = layout.place_if_free(point, wanted.expand(2.0)) {
            placed
        } else {
            left_out += 1;
            continue;
        };
        let text_rect = placed.rect.shrink(2.0);
        if let Some(leader) = placed.leader {
            painter.line_segment(
                leader,
                egui::Stroke::new(1.0, label.color.gamma_multiply(0.7)),
            );
        }
        painter.rect_filled(placed.rect, 3.0, Color32::from_black_alpha(150));
        painter.galley(text_rect.min, galley, label.color);
    }
    left_out
}

/// Small X/Y/Z axes in the bottom-left corner showing the camera's orientation.
fn draw_axes_gizmo(painter: &egui::Painter, rect: Rect, camera: &OrbitCamera) {
    let centre = rect.left_bottom() + egui::vec2(34.0, -34.0);
    let view = camera.view_from_world();
    let mut axes = [
        (Vec3::X, Color32::from_rgb(230, 80, 80), "X"),
        (Vec3::Y, Color32::from_rgb(110, 200, 90), "Y"),
        (Vec3::Z, Color32::from_rgb(90, 140, 240), "Z"),
    ];
    // Draw the axis pointing away from the viewer first.
    axes.sort_by(|a, b| {
        let za = view.transform_vector3(a.0).z;
        let zb = view.transform_vector3(b.0).z;
        za.total_cmp(&zb)
    });
    for (axis, color, name) in axes {
        let v = view.transform_vector3(axis);
        let tip = centre + egui::vec2(v.x, -v.y) * 24.0;
        painter.line_segment([centre, tip], egui::Stroke::new(2.0, color));
        painter.text(
            tip + egui::vec2(v.x, -v.y) * 6.0,
            egui::Align2::CENTER_CENTER,
            name,
            egui::FontId::proportional(11.0),
            color,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Draws `scene` in a view `width` points wide (no GPU) and returns the
    /// camera after it.
    fn draw(
        viewport: &mut Viewport,
        ctx: &egui::Context,
        scene: &Scene,
        width: f32,
    ) -> OrbitCamera {
        let input = egui::RawInput {
            screen_rect: Some(Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(width, 300.0),
            )),
            ..Default::default()
        };
        let mut output = ctx.run_ui(input, |ui| {
            egui::CentralPanel::no_frame().show(ui, |ui| viewport.ui(ui, None, scene, &[]));
        });
        output.textures_delta.clear();
        viewport.camera()
    }

    fn ball() -> Scene {
        let mut points = PointSet::new(
            vec![Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0)],
            Color32::WHITE,
            3.0,
        );
        points.framing = Framing::Include;
        Scene {
            points: vec![points],
            ..Scene::default()
        }
    }

    #[test]
    fn an_automatic_framing_follows_the_view_until_the_camera_is_moved() {
        let ctx = egui::Context::default();
        let scene = ball();
        let mut viewport = Viewport::default();
        viewport.request_frame();
        let wide = draw(&mut viewport, &ctx, &scene, 600.0);
        // The side panels take more room in the next frame: a narrower view
        // (taller than wide) backs off to keep the ball in it.
        let narrow = draw(&mut viewport, &ctx, &scene, 200.0);
        assert!(
            narrow.distance > wide.distance * 1.2,
            "{narrow:?} vs {wide:?}"
        );
        let mut expected = wide;
        expected.frame_sphere(Vec3::ZERO, 1.0, 200.0 / 300.0);
        assert_eq!(narrow, expected);
        // Once the camera is moved (or set) it stays where it was put.
        let mut moved = narrow;
        moved.yaw += 0.5;
        viewport.set_camera(moved);
        assert_eq!(draw(&mut viewport, &ctx, &scene, 600.0), moved);
        // A restored camera (no framing asked for) is never reframed.
        let mut restored = Viewport::new(moved);
        assert_eq!(draw(&mut restored, &ctx, &scene, 200.0), moved);
    }

    #[test]
    fn nearest_handle_within_the_pick_radius() {
        let camera = OrbitCamera::default();
        let rect = Rect::from_min_size(egui::pos2(100.0, 50.0), egui::vec2(400.0, 300.0));
        let clip = camera.clip_from_world(rect.width() / rect.height());
        let handles = [camera.target, camera.target + Vec3::new(0.3, 0.0, 0.0)];
        let centre = rect.center();
        assert_eq!(
            nearest_on_screen(&clip, rect, &handles, centre, HANDLE_PICK_RADIUS),
            Some(0)
        );
        let far = centre + egui::vec2(150.0, 100.0);
        assert_eq!(
            nearest_on_screen(&clip, rect, &handles, far, HANDLE_PICK_RADIUS),
            None
        );
        // A handle behind the camera is never picked.
        let behind = [camera.eye() + camera.backward()];
        assert_eq!(nearest_on_screen(&clip, rect, &behind, centre, 1e6), None);
    }
}
