//! The 2D cross-section: the plane through C that contains the ray, drawn
//! with egui's painter. Eye, direction tip, centre and radius are handles.

use egui::{Color32, Pos2, Rect, Sense, Stroke, Vec2, pos2, vec2};

use crate::labels;
use gfxlab_core::ray_sphere::{
    Case, Intersection, RaySphereQuery, closest_approach, cross_section_basis,
};
use glam::DVec3;

use super::{RayTopic, palette, panels::num, ray_reach};

/// What practice mode asks of the views: the answer hidden, and the
/// student's own roots and hit point marked beside the right ones.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct PracticeMarks {
    /// Roots, case, hit, normal and the distance l are not drawn.
    pub hidden: bool,
    /// The student's roots, by name (`t1`, `t2`).
    pub roots: Vec<(&'static str, f64)>,
    /// The student's hit point.
    pub point: Option<DVec3>,
}

impl PracticeMarks {
    /// Where the student's answers lie, by name ("t1", "t2", "P").
    pub fn positions(&self, query: &RaySphereQuery) -> Vec<(&'static str, DVec3)> {
        let mut marks: Vec<(&'static str, DVec3)> = self
            .roots
            .iter()
            .map(|(name, t)| (*name, query.eye + query.direction * *t))
            .filter(|(_, p)| p.is_finite())
            .collect();
        if let Some(p) = self.point.filter(|p| p.is_finite()) {
            marks.push(("P", p));
        }
        marks
    }
}

/// In-plane axes of the cross-section (world space), and the plane normal.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PlaneFrame {
    ex: DVec3,
    ey: DVec3,
}

impl PlaneFrame {
    /// A frame that depends only on the plane, so rotating the ray within the
    /// plane does not spin the picture.
    fn of(query: &RaySphereQuery) -> Self {
        let (u, v) = cross_section_basis(query).unwrap_or((DVec3::X, DVec3::Y));
        let mut normal = u.cross(v).normalize_or(DVec3::Z);
        // One side of the plane, chosen by a fixed reference direction.
        if normal.dot(DVec3::new(0.31, 0.52, 0.79)) < 0.0 {
            normal = -normal;
        }
        let project = |axis: DVec3| axis - normal * normal.dot(axis);
        let mut ex = project(DVec3::X);
        if ex.length_squared() < 0.1 {
            ex = project(DVec3::NEG_Z);
        }
        let ex = ex.normalize_or(u);
        let ey = normal.cross(ex).normalize_or(v);
        Self { ex, ey }
    }
}

/// Plane coordinates (relative to `origin`) to screen and back.
#[derive(Clone, Copy, Debug, PartialEq)]
struct View {
    frame: PlaneFrame,
    origin: DVec3,
    /// Plane point shown at the rect centre.
    centre_2d: [f64; 2],
    /// Points per world unit.
    scale: f64,
    rect_centre: Pos2,
}

impl View {
    fn screen_of(&self, p: DVec3) -> Pos2 {
        let d = p - self.origin;
        let x = d.dot(self.frame.ex) - self.centre_2d[0];
        let y = d.dot(self.frame.ey) - self.centre_2d[1];
        pos2(
            self.rect_centre.x + (x * self.scale) as f32,
            self.rect_centre.y - (y * self.scale) as f32,
        )
    }

    fn world_of(&self, p: Pos2) -> DVec3 {
        let x = f64::from(p.x - self.rect_centre.x) / self.scale + self.centre_2d[0];
        let y = -f64::from(p.y - self.rect_centre.y) / self.scale + self.centre_2d[1];
        self.origin + self.frame.ex * x + self.frame.ey * y
    }

    /// This view zoomed and moved by `closer` (none: as fitted).
    fn closer(mut self, closer: Option<Closer>) -> Self {
        if let Some(closer) = closer {
            self.scale *= closer.zoom;
            self.rect_centre += closer.pan;
        }
        self
    }

    /// Fit the sphere, the eye and the direction tip into `rect`.
    fn fit(query: &RaySphereQuery, rect: Rect) -> Self {
        let frame = PlaneFrame::of(query);
        let origin = query.centre;
        let coords = |p: DVec3| {
            let d = p - origin;
            [d.dot(frame.ex), d.dot(frame.ey)]
        };
        let mut min = [-query.radius, -query.radius];
        let mut max = [query.radius, query.radius];
        for p in [query.eye, query.eye + query.direction] {
            let c = coords(p);
            for k in 0..2 {
                min[k] = min[k].min(c[k]);
                max[k] = max[k].max(c[k]);
            }
        }
        let size = [(max[0] - min[0]).max(1e-9), (max[1] - min[1]).max(1e-9)];
        let usable = (rect.size() - vec2(60.0, 60.0)).max(vec2(20.0, 20.0));
        let scale = (f64::from(usable.x) / size[0]).min(f64::from(usable.y) / size[1]);
        Self {
            frame,
            origin,
            centre_2d: [(min[0] + max[0]) * 0.5, (min[1] + max[1]) * 0.5],
            scale: if scale.is_finite() && scale > 0.0 {
                scale
            } else {
                1.0
            },
            rect_centre: rect.center(),
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Drag {
    handle: usize,
    view: View,
    /// Handle position minus pointer position at the start (screen).
    offset: Vec2,
}

/// A change the user made in the cross-section.
pub struct SectionChange {
    pub query: RaySphereQuery,
    /// True on the first frame of a drag (the undo step starts here).
    pub starts_drag: bool,
}

/// The cross-section zoomed from its fit, and moved.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Closer {
    zoom: f64,
    /// Points the fitted centre moved on the screen.
    pan: Vec2,
}

impl Default for Closer {
    fn default() -> Self {
        Self {
            zoom: 1.0,
            pan: Vec2::ZERO,
        }
    }
}

/// How far the cross-section zooms from its fit, in and out.
const ZOOM_RANGE: (f64, f64) = (0.05, 1000.0);

#[derive(Default)]
pub struct SectionView {
    drag: Option<Drag>,
    /// The handle the arrow keys move (E, E + D, C, radius): the one last
    /// clicked or dragged; Esc lets it go.
    selected: Option<usize>,
    /// Screen positions of the handles (E, E + D, C, radius) in the last frame.
    last_handles: Vec<Pos2>,
    /// How far a pinch, Ctrl+wheel or a drag off the handles zoomed and
    /// moved the view from its fit; a double tap or click fits it again.
    closer: Option<Closer>,
    /// The frame they were drawn in.
    drawn_frame: Option<u64>,
}

const HANDLE_RADIUS: f32 = 7.0;
/// How far from a handle a press picks it (further in the compact layout).
const PICK_RADIUS: f32 = 11.0;
/// The handles by number, as the arrow keys move them.
const NUDGED: [&str; 4] = ["E", "the tip of D", "C", "r"];
/// The radius handle's number.
const RADIUS_HANDLE: usize = 3;

impl SectionView {
    /// Screen positions of the handles (E, E + D, C, radius) in the last frame.
    pub fn last_handles(&self) -> &[Pos2] {
        &self.last_handles
    }

    /// The handles by name (E, D for the tip of D, C, r) where frame
    /// number `frame` drew them; none when it did not draw the view.
    pub fn handles_drawn(&self, frame: u64) -> Vec<(String, Pos2)> {
        if self.drawn_frame != Some(frame) {
            return Vec::new();
        }
        ["E", "D", "C", "r"]
            .iter()
            .zip(&self.last_handles)
            .map(|(name, at)| ((*name).to_owned(), *at))
            .collect()
    }

    /// The handle the arrow keys move, if one is selected.
    pub fn selected(&self) -> Option<usize> {
        self.selected
    }

    /// Selects the handle the arrow keys move (`None`: none).
    pub fn select(&mut self, handle: Option<usize>) {
        self.selected = handle.filter(|&h| h < NUDGED.len());
    }

    /// The selected handle moved by the arrow keys pressed this frame: a
    /// tenth of a unit along the cross-section's axes (Shift: a hundredth);
    /// the radius handle grows with Right or Up. Each press is one undo step.
    fn nudge(
        &mut self,
        ui: &egui::Ui,
        query: &RaySphereQuery,
        handles: &[DVec3],
    ) -> Option<SectionChange> {
        let handle = self.selected?;
        if ui.ctx().egui_wants_keyboard_input() {
            return None;
        }
        if ui.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::Escape)) {
            self.selected = None;
            return None;
        }
        let frame = PlaneFrame::of(query);
        let mut moved = None;
        // Shift first: a plain key's match also takes a shifted press.
        for shift in [true, false] {
            let modifiers = if shift {
                egui::Modifiers::SHIFT
            } else {
                egui::Modifiers::NONE
            };
            let step = if shift { 0.01 } else { 0.1 };
            for (key, along) in [
                (egui::Key::ArrowRight, frame.ex),
                (egui::Key::ArrowLeft, -frame.ex),
                (egui::Key::ArrowUp, frame.ey),
                (egui::Key::ArrowDown, -frame.ey),
            ] {
                if ui.input_mut(|i| i.consume_key(modifiers, key)) {
                    let at = moved.map_or_else(
                        || handles.get(handle).copied(),
                        |q: RaySphereQuery| {
                            RayTopic::handles(&q, self.radius_direction(&q))
                                .get(handle)
                                .copied()
                        },
                    )?;
                    let base = moved.unwrap_or(*query);
                    let target = if handle == RADIUS_HANDLE {
                        // The radius grows with Right and Up, whichever way
                        // its handle points.
                        let out = (at - base.centre).normalize_or(DVec3::X);
                        let grow = if along == frame.ex || along == frame.ey {
                            1.0
                        } else {
                            -1.0
                        };
                        at + out * step * grow
                    } else {
                        at + along * step
                    };
                    moved = Some(RayTopic::moved_handle(&base, handle, target));
                }
            }
        }
        moved.map(|query| SectionChange {
            query,
            starts_drag: true,
        })
    }

    /// World direction from C to the radius handle (45° in the plane).
    pub fn radius_direction(&self, query: &RaySphereQuery) -> DVec3 {
        let frame = self
            .drag
            .map_or_else(|| PlaneFrame::of(query), |d| d.view.frame);
        (frame.ex + frame.ey).normalize_or(DVec3::X)
    }

    /// Two fingers pan and pinch the view (about their centre), and
    /// Ctrl+wheel zooms it about the pointer; a handle drag in progress
    /// ends when a second finger comes down.
    fn zoom_and_pan(&mut self, ui: &egui::Ui, response: &egui::Response, rect: Rect, fit: Pos2) {
        let touch = ui
            .input(egui::InputState::multi_touch)
            .filter(|touch| rect.contains(touch.center_pos));
        let (spread, about, moved) = match touch {
            Some(touch) => {
                self.drag = None;
                (touch.zoom_delta, touch.center_pos, touch.translation_delta)
            }
            None => match response.hover_pos() {
                Some(pointer) => (ui.input(egui::InputState::zoom_delta), pointer, Vec2::ZERO),
                None => return,
            },
        };
        if !spread.is_finite()
            || spread <= 0.0
            || ((spread - 1.0).abs() < 1e-6 && moved == Vec2::ZERO)
        {
            return;
        }
        let closer = self.closer.unwrap_or_default();
        let zoom = (closer.zoom * f64::from(spread)).clamp(ZOOM_RANGE.0, ZOOM_RANGE.1);
        let applied = (zoom / closer.zoom) as f32;
        // What was under the fingers' centre stays under it as it moves.
        let centre = fit + closer.pan;
        let was = about - moved;
        let moved_to = about + (centre - was) * applied;
        self.closer = Some(Closer {
            zoom,
            pan: moved_to - fit,
        });
    }

    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        query: &RaySphereQuery,
        result: Option<&Intersection>,
        practice: &PracticeMarks,
    ) -> Option<SectionChange> {
        let size = ui.available_size().max(vec2(16.0, 16.0));
        let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
        let dark = ui.visuals().dark_mode;
        let painter = ui.painter_at(rect);
        painter.rect_filled(
            rect,
            0.0,
            if dark {
                Color32::from_rgb(30, 32, 38)
            } else {
                Color32::from_rgb(236, 237, 240)
            },
        );
        let fitted = View::fit(query, rect);
        self.zoom_and_pan(ui, &response, rect, fitted.rect_centre);
        let view = self
            .drag
            .map_or_else(|| fitted.closer(self.closer), |d| d.view);
        let handles = RayTopic::handles(query, self.radius_direction(query));
        let screen: Vec<Pos2> = handles.iter().map(|h| view.screen_of(*h)).collect();
        let pointer = response.hover_pos();
        // A fingertip's reach where the layout asks for taller controls.
        let reach = PICK_RADIUS.max(ui.spacing().interact_size.y * 0.5);
        let hovered = pointer.and_then(|p| nearest(&screen, p, reach));

        // Gestures: a drag that starts on a handle moves it; the view stays
        // fixed while dragging so the handle follows the pointer exactly.
        let mut starts_drag = false;
        // Pick where the button went down: a drag only "starts" after the
        // pointer has already moved a few pixels.
        let press = ui.input(|i| i.pointer.press_origin());
        let pressed_on = press.and_then(|p| nearest(&screen, p, reach));
        // Two fingers zoom and pan (above): neither picks up a handle.
        let touching = ui.input(egui::InputState::multi_touch).is_some();
        if response.drag_started()
            && !touching
            && let (Some(handle), Some(p)) = (pressed_on, press)
        {
            self.drag = Some(Drag {
                handle,
                view,
                offset: screen.get(handle).map_or(Vec2::ZERO, |s| *s - p),
            });
            self.selected = Some(handle);
            starts_drag = true;
        }
        if response.clicked() {
            // A click selects the handle under it, or lets the selection go.
            self.selected = pressed_on;
        }
        if pressed_on.is_none() && self.drag.is_none() {
            if response.double_clicked() {
                self.closer = None;
            } else if response.dragged() && !touching {
                let closer = self.closer.unwrap_or_default();
                self.closer = Some(Closer {
                    pan: closer.pan + response.drag_delta(),
                    ..closer
                });
            }
        }
        let mut change = self.nudge(ui, query, &handles);
        if response.dragged()
            && let (Some(drag), Some(p)) = (self.drag, response.interact_pointer_pos())
        {
            let world = drag.view.world_of(p + drag.offset);
            change = Some(SectionChange {
                query: RayTopic::moved_handle(query, drag.handle, world),
                starts_drag,
            });
        }
        if !response.dragged() {
            self.drag = None;
        }
        let highlighted = self.drag.map(|d| d.handle).or(hovered);
        if highlighted.is_some() {
            ui.ctx().set_cursor_icon(egui::CursorIcon::Grab);
        }
        Self::draw(
            &painter,
            rect,
            &view,
            query,
            result,
            practice,
            &screen,
            highlighted,
            dark,
        );
        if let Some(at) = self.selected.and_then(|h| screen.get(h)) {
            painter.circle_stroke(
                *at,
                HANDLE_RADIUS + 5.0,
                Stroke::new(2.0, crate::walkthrough::highlight::COLOR),
            );
        }
        let hint = self
            .selected
            .and_then(|h| NUDGED.get(h))
            .map(|name| format!("Arrow keys move {name} (Shift: finer, Esc: done)"));
        // Screen readers hear what the keys do.
        let label = hint.as_ref().map_or_else(
            || "Cross-section view".to_owned(),
            |hint| format!("Cross-section view. {hint}"),
        );
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, &label));
        // Each handle is a node of its own, with its value.
        let text = |v: DVec3| format!("({}, {}, {})", num(v.x), num(v.y), num(v.z));
        let spoken = [
            format!("eye E {}", text(query.eye)),
            format!("tip of D, E + D {}", text(query.eye + query.direction)),
            format!("centre C {}", text(query.centre)),
            format!("radius r = {}", num(query.radius)),
        ];
        for (i, (at, said)) in screen.iter().zip(&spoken).enumerate() {
            crate::widgets::accessible_part(
                ui,
                response.id.with(("handle", i)),
                egui::accesskit::Role::Button,
                said,
                // Where a press picks it (the nearest handle wins where two reach).
                Rect::from_center_size(*at, Vec2::splat(2.0 * reach)),
            );
        }
        if let Some(hint) = hint {
            painter.text(
                rect.left_bottom() + vec2(8.0, -8.0),
                egui::Align2::LEFT_BOTTOM,
                hint,
                egui::FontId::proportional(12.0),
                crate::walkthrough::highlight::COLOR,
            );
        }
        self.last_handles = screen;
        self.drawn_frame = Some(ui.ctx().cumulative_frame_nr());
        change
    }

    #[expect(
        clippy::too_many_arguments,
        reason = "one drawing pass over the pieces of one view"
    )]
    fn draw(
        painter: &egui::Painter,
        rect: Rect,
        view: &View,
        query: &RaySphereQuery,
        result: Option<&Intersection>,
        practice: &PracticeMarks,
        handles: &[Pos2],
        highlighted: Option<usize>,
        dark: bool,
    ) {
        let text_color = if dark {
            Color32::from_gray(220)
        } else {
            Color32::from_gray(30)
        };
        let font = egui::FontId::proportional(13.0);
        // Labels are placed once everything is drawn (see the end).
        let mut labels: Vec<Wanted> = Vec::new();
        let mut handle_labels: Vec<Wanted> = Vec::new();
        let mut obstacles: Vec<Rect> = Vec::new();
        let c = view.screen_of(query.centre);
        let r_px = (query.radius * view.scale) as f32;
        painter.circle(
            c,
            r_px,
            palette::SPHERE.gamma_multiply(0.18),
            Stroke::new(2.0, palette::SPHERE),
        );
        // The ray: solid where t >= 0, dashed behind the eye.
        let reach = ray_reach(query, result) / query.direction.length().max(1e-300);
        let e = view.screen_of(query.eye);
        let ahead = view.screen_of(query.eye + query.direction * reach);
        let behind = view.screen_of(query.eye - query.direction * reach);
        painter.line_segment([e, ahead], Stroke::new(2.0, palette::RAY));
        painter.extend(egui::Shape::dashed_line(
            &[e, behind],
            Stroke::new(1.5, palette::RAY),
            7.0,
            6.0,
        ));
        painter.arrow(
            e,
            view.screen_of(query.eye + query.direction) - e,
            Stroke::new(3.0, palette::RAY),
        );

        // What the discriminant measures: the distance from C to the ray's line.
        if let Ok((_, foot, distance)) = closest_approach(query)
            && distance > query.radius * 1e-6
            && !practice.hidden
        {
            let f = view.screen_of(foot);
            painter.extend(egui::Shape::dashed_line(
                &[c, f],
                Stroke::new(1.5, palette::PERPENDICULAR),
                4.0,
                4.0,
            ));
            let mid = c + (f - c) * 0.5;
            labels.push(Wanted::new(
                painter,
                mid,
                mid + vec2(6.0, 0.0),
                egui::Align2::LEFT_CENTER,
                format!("l = {}", num(distance)),
                &font,
                palette::PERPENDICULAR,
            ));
        }
        if let Some(result) = result {
            if let Some((t1, t2)) = result.roots {
                let p1 = view.screen_of(query.eye + query.direction * t1);
                let p2 = view.screen_of(query.eye + query.direction * t2);
                let same = p1.distance(p2) < 14.0;
                for (name, t, p, dir) in [("t1", t1, p1, -1.0f32), ("t2", t2, p2, 1.0)] {
                    if !rect.expand(40.0).contains(p) {
                        continue;
                    }
                    painter.circle(p, 4.5, palette::ROOT, Stroke::new(1.0, Color32::BLACK));
                    obstacles.push(labels::Layout::dot(p, 4.5));
                    let label = if same && name == "t2" {
                        continue;
                    } else if same {
                        format!("t1 = t2 = {}", num(t))
                    } else {
                        format!("{name} = {}", num(t))
                    };
                    labels.push(Wanted::new(
                        painter,
                        p,
                        p + vec2(0.0, 16.0 * dir),
                        egui::Align2::CENTER_CENTER,
                        label,
                        &font,
                        palette::ROOT,
                    ));
                }
            }
            if let Some(hit) = result.hit {
                let p = view.screen_of(hit.point);
                let tip = view.screen_of(hit.point + hit.normal * query.radius * 0.6);
                painter.arrow(p, tip - p, Stroke::new(2.5, palette::NORMAL));
                labels.push(Wanted::new(
                    painter,
                    tip,
                    tip + (tip - p).normalized() * 12.0,
                    egui::Align2::CENTER_CENTER,
                    if result.case == Case::Inside {
                        "N = C − P"
                    } else {
                        "N = P − C"
                    },
                    &font,
                    palette::NORMAL,
                ));
                painter.circle(p, 6.0, palette::HIT, Stroke::new(1.5, Color32::BLACK));
                obstacles.push(labels::Layout::dot(p, 6.0));
            }
        }
        for (name, position) in practice.positions(query) {
            let p = view.screen_of(position);
            if !rect.expand(40.0).contains(p) {
                continue;
            }
            painter.circle_stroke(p, 7.0, Stroke::new(2.5, palette::STUDENT));
            labels.push(Wanted::new(
                painter,
                p,
                p + vec2(10.0, 10.0),
                egui::Align2::LEFT_TOP,
                format!("your {name}"),
                &font,
                palette::STUDENT,
            ));
        }
        // Handles on top.
        let colors = [palette::EYE, palette::RAY, palette::CENTRE, palette::SPHERE];
        let names = ["E", "E + D", "C", "r"];
        for (i, (p, color)) in handles.iter().zip(colors).enumerate() {
            let radius = if highlighted == Some(i) {
                HANDLE_RADIUS + 2.0
            } else {
                HANDLE_RADIUS
            };
            painter.circle(*p, radius, color, Stroke::new(1.5, Color32::BLACK));
            obstacles.push(labels::Layout::dot(*p, HANDLE_RADIUS));
            if let Some(name) = names.get(i) {
                handle_labels.push(Wanted::new(
                    painter,
                    *p,
                    *p + vec2(10.0, -10.0),
                    egui::Align2::LEFT_BOTTOM,
                    *name,
                    &font,
                    text_color,
                ));
            }
        }
        // The handles' names first (they are what a user grabs), then the
        // rest in the order drawn; none covers another or a handle.
        let mut layout = labels::Layout::new(rect.shrink(2.0), obstacles);
        for label in handle_labels.into_iter().chain(labels) {
            let placed = layout.place(label.point, label.rect);
            labels::draw(painter, placed, label.galley, label.color);
        }
        painter.text(
            rect.left_top() + vec2(8.0, 8.0),
            egui::Align2::LEFT_TOP,
            "Cross-section: the plane through C that contains the ray",
            egui::FontId::proportional(12.0),
            text_color.gamma_multiply(0.8),
        );
    }
}

/// The handle nearest to `p` within the pick radius.
fn nearest(handles: &[Pos2], p: Pos2, reach: f32) -> Option<usize> {
    handles
        .iter()
        .enumerate()
        .map(|(i, s)| (i, s.distance(p)))
        .filter(|(_, d)| *d <= reach)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// A label of the cross-section waiting to be placed: the point it names,
/// its text laid out, and where it would go without placement.
struct Wanted {
    point: Pos2,
    galley: std::sync::Arc<egui::Galley>,
    rect: Rect,
    color: Color32,
}

impl Wanted {
    fn new(
        painter: &egui::Painter,
        point: Pos2,
        pos: Pos2,
        align: egui::Align2,
        text: impl Into<String>,
        font: &egui::FontId,
        color: Color32,
    ) -> Self {
        let (galley, rect) = labels::measure(painter, text, font.clone(), color, pos, align);
        Self {
            point,
            galley,
            rect,
            color,
        }
    }
}
