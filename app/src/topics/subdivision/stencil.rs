//! The stencil editor: a ring diagram of an extraordinary vertex with every
//! weight of its rule editable (drag a node up or down, or type), the running
//! sum, and the effective weights of the final edge and face points.

use egui::{Color32, Pos2, Rect, Sense, Stroke, Vec2};
use gfxlab_core::subdivision::{
    FaceRule, Params, Preset, RingWeights, RuleSet, Stencil, ValenceRule, effective_weights,
};

use super::SubdivisionTopic;
use crate::state::subdivision::Part;

/// One weight of a stencil.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    Centre,
    Q(usize),
    R(usize),
}

impl Slot {
    pub fn name(self) -> String {
        match self {
            Slot::Centre => "p".to_owned(),
            Slot::Q(i) => format!("q{i}"),
            Slot::R(i) => format!("r{i}"),
        }
    }
}

/// The weight that mirrors `slot` for valence `v`: through the line `p q_0` for
/// the straight stencil, through the face's bisector for the diagonal one.
pub fn mirror_index(part: Part, slot: Slot, v: usize) -> Slot {
    match (part, slot) {
        (_, Slot::Centre) => Slot::Centre,
        (Part::Straight, Slot::Q(i)) => Slot::Q((v - i % v) % v),
        (Part::Straight, Slot::R(i)) => Slot::R((2 * v - 1 - i % v) % v),
        (Part::Diagonal, Slot::Q(i)) => Slot::Q((v + 1 - i % v) % v),
        (Part::Diagonal, Slot::R(i)) => Slot::R((v - i % v) % v),
    }
}

fn weight_mut(s: &mut Stencil, slot: Slot) -> Option<&mut f64> {
    match slot {
        Slot::Centre => Some(&mut s.centre),
        Slot::Q(i) => s.q.get_mut(i),
        Slot::R(i) => s.r.get_mut(i),
    }
}

fn weight(s: &Stencil, slot: Slot) -> f64 {
    match slot {
        Slot::Centre => s.centre,
        Slot::Q(i) => s.q.get(i).copied().unwrap_or(0.0),
        Slot::R(i) => s.r.get(i).copied().unwrap_or(0.0),
    }
}

/// Editor state that is not saved.
#[derive(Default)]
pub struct EditorState {
    pub selected: Option<Slot>,
    /// The ring diagram's nodes by label where the frame drew them, and
    /// that frame's number.
    pub drawn_nodes: Option<(u64, Vec<(String, Pos2)>)>,
}

impl EditorState {
    /// The nodes where frame number `frame` drew them; none when it did
    /// not draw the diagram.
    pub fn nodes_drawn(&self, frame: u64) -> Vec<(String, Pos2)> {
        match &self.drawn_nodes {
            Some((drawn, nodes)) if *drawn == frame => nodes.clone(),
            _ => Vec::new(),
        }
    }
}

/// `x` as a short fraction when it is one (denominators up to 4096), else a decimal.
pub fn fraction(x: f64) -> String {
    if x == 0.0 {
        return "0".to_owned();
    }
    for d in 1..=4096u32 {
        let n = x * f64::from(d);
        if (n - n.round()).abs() < 1e-9 * f64::from(d) && n.round().abs() < 1e6 {
            let n = n.round() as i64;
            let sign = if n < 0 { "\u{2212}" } else { "" };
            return if d == 1 {
                format!("{sign}{}", n.abs())
            } else {
                format!("{sign}{}/{d}", n.abs())
            };
        }
    }
    format!("{x:.4}").replace('-', "\u{2212}")
}

fn stencil_of(rule: &ValenceRule, part: Part) -> &Stencil {
    match part {
        Part::Straight => &rule.straight,
        Part::Diagonal => &rule.diagonal,
    }
}

/// Set `slot` (and its mirror image when mirroring) to `value` in the rule
/// for valence `v`, creating the table entry if needed.
pub fn set_weight(topic: &mut SubdivisionTopic, v: usize, part: Part, slot: Slot, value: f64) {
    let mirror = topic.state.mirror;
    let rules = &mut topic.state.params.rules;
    let mut rule = rules.rule(v);
    let stencil = match part {
        Part::Straight => &mut rule.straight,
        Part::Diagonal => &mut rule.diagonal,
    };
    let value = value.clamp(
        -gfxlab_core::subdivision::rules::MAX_WEIGHT,
        gfxlab_core::subdivision::rules::MAX_WEIGHT,
    );
    if let Some(w) = weight_mut(stencil, slot) {
        *w = value;
    }
    if mirror && let Some(w) = weight_mut(stencil, mirror_index(part, slot, v)) {
        *w = value;
    }
    rules.entries.insert(v, rule);
}

/// The editor for the valence chosen in the state: the ring diagram on the
/// left, the sum, buttons and effective weights on the right.
/// The editor: the ring diagram beside its details, or `stacked` (a
/// phone's sheet) the diagram above them, in the sheet's own scrolling.
pub fn editor_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui, stacked: bool) {
    let height = ui.available_height();
    if stacked {
        ui.vertical(|ui| {
            diagram_column_ui(topic, ui, true);
            ui.separator();
            details_column_ui(topic, ui);
        });
        return;
    }
    ui.horizontal_top(|ui| {
        ui.vertical(|ui| {
            ui.set_width(320.0_f32.min(ui.available_width() * 0.55));
            diagram_column_ui(topic, ui, false);
        });
        ui.separator();
        ui.vertical(|ui| {
            ui.set_width(ui.available_width());
            egui::ScrollArea::vertical()
                .id_salt("stencil details")
                .max_height(height)
                .auto_shrink([false, false])
                .show(ui, |ui| details_column_ui(topic, ui));
        });
    });
}

/// The valence and part selectors above the ring diagram.
fn diagram_column_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui, stacked: bool) {
    let v = topic.state.editor_valence.max(3);
    selectors_ui(topic, ui, v);
    let v = topic.state.editor_valence.max(3);
    let part = topic.state.editor_part;
    let rule = topic
        .tune_preview(v)
        .unwrap_or_else(|| topic.state.params.rules.rule(v));
    let size = if stacked {
        // Stacked: the screen's width, and as tall, for fingertip-sized nodes.
        Vec2::splat(ui.available_width().min(420.0))
    } else {
        Vec2::new(
            ui.available_width().min(320.0),
            ui.available_height().clamp(200.0, 300.0),
        )
    };
    diagram_ui(topic, ui, v, part, &rule, size);
}

/// The Weights, Spectrum and Tune tabs beside (or under) the diagram.
fn details_column_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        let tab = &mut topic.state.details_tab;
        ui.selectable_value(tab, super::DetailsTab::Weights, "Weights");
        ui.selectable_value(tab, super::DetailsTab::Spectrum, "Spectrum (C1 check)");
        ui.selectable_value(tab, super::DetailsTab::Tune, "Tune");
    });
    match topic.state.details_tab {
        super::DetailsTab::Weights => details_ui(topic, ui),
        super::DetailsTab::Spectrum => crate::walkthrough::highlight::section(
            ui,
            crate::walkthrough::highlight::SUBDIVISION_SPECTRUM,
            |ui| super::spectrum::spectrum_ui(topic, ui),
        ),
        super::DetailsTab::Tune => super::tune::tune_ui(topic, ui),
    }
}

fn selectors_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui, v: usize) {
    ui.horizontal(|ui| {
        ui.label("Valence:");
        for n in [3usize, 5] {
            if ui.selectable_label(v == n, n.to_string()).clicked() {
                topic.state.editor_valence = n;
            }
        }
        let mut n = if v >= 6 { v } else { 6 };
        let label = ui.selectable_label(v >= 6, "n =");
        if label.clicked() {
            topic.state.editor_valence = n;
        }
        if ui
            .add(egui::DragValue::new(&mut n).range(6..=16).speed(0.05))
            .labelled_by(label.id)
            .changed()
        {
            topic.state.editor_valence = n;
        }
    });
    ui.horizontal_wrapped(|ui| {
        let part = &mut topic.state.editor_part;
        ui.selectable_value(part, Part::Straight, "Straight on (edges)");
        ui.selectable_value(part, Part::Diagonal, "Diagonal (faces)");
    });
}

fn details_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui) {
    let v = topic.state.editor_valence.max(3);
    let part = topic.state.editor_part;
    ui.label(match part {
        Part::Straight => "How the missing vertex s straight on beyond p (opposite q0) is made \
             from p's ring. The edge point of p q0 is 9/16 (p + q0) \u{2212} 1/16 (s + q0'). \
             Drag a node up or down to change its weight."
            .to_owned(),
        Part::Diagonal => "How the missing vertex d diagonally beyond p (opposite the face \
             p q0 r0 q1) is made. It takes the 1/256 of that face's point. Drag a node up or \
             down to change its weight."
            .to_owned(),
    });
    if part == Part::Diagonal && topic.state.params.rules.faces == FaceRule::FromEdgePoints {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            "These rules make face points as Kobbelt does, by the 4-point rule on the new \
             edge points, so this diagonal stencil is not used: editing it changes nothing \
             on the surface. (A rule file with \"faces\": \"tensor-product\" uses it.)",
        );
    }
    let (exam, opposite) = (
        RuleSet::preset(Preset::Exam),
        RuleSet::preset(Preset::Opposite),
    );
    let rules = &topic.state.params.rules;
    if exam.same_stencils_at(&opposite, v) && rules.same_stencils_at(&exam, v) {
        ui.label(format!(
            "At valence {v} the exam's proposal and opposite-only are the same stencils, \
             so they give the same surface and spectrum here; they differ from valence 6 on."
        ));
    }
    let rule = topic.state.params.rules.rule(v);
    let stencil = stencil_of(&rule, part);
    let sum = stencil.sum();
    if (sum - 1.0).abs() < 1e-9 {
        ui.label(format!("Sum = {} (affine invariant)", fraction(sum)))
            .on_hover_text(AFFINE);
    } else {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            format!("Sum = {sum:.4}, not 1: the surface will not follow the mesh when it moves."),
        )
        .on_hover_text(AFFINE);
        if ui
            .button("Normalize")
            .on_hover_text("Scale every weight so they sum to 1")
            .clicked()
        {
            let normalized = stencil.normalized();
            topic.edit(|p| {
                let mut rule = p.rules.rule(v);
                match part {
                    Part::Straight => rule.straight = normalized,
                    Part::Diagonal => rule.diagonal = normalized,
                }
                p.rules.entries.insert(v, rule);
            });
        }
    }
    ui.horizontal_wrapped(|ui| {
        ui.checkbox(&mut topic.state.mirror, "Mirror-symmetric");
        if ui
            .button("Reset")
            .on_hover_text("This valence back to the preset's formula")
            .clicked()
        {
            let base = topic.state.params.rules.base;
            topic.edit(|p| {
                p.rules.entries.insert(v, base.rule(v));
            });
        }
    });
    ui.horizontal(|ui| super::panels::undo_redo_ui(topic, ui));
    weights_grid_ui(topic, ui, v, part);
    ui.add_space(4.0);
    effective_ui(ui, v, &topic.state.params.to_params());
}

/// Screen positions of p, the q's, the r's and the virtual point.
fn layout(rect: Rect, v: usize, part: Part) -> (Pos2, Vec<Pos2>, Vec<Pos2>, Pos2) {
    let c = rect.center();
    let radius = rect.height().min(rect.width()) * 0.29;
    let at = |angle: f32, r: f32| c + Vec2::new(angle.cos(), -angle.sin()) * r;
    let step = std::f32::consts::TAU / v as f32;
    let q = (0..v).map(|i| at(i as f32 * step, radius)).collect();
    let r = (0..v)
        .map(|i| at((i as f32 + 0.5) * step, radius * 1.45))
        .collect();
    let virtual_point = match part {
        Part::Straight => at(std::f32::consts::PI, radius * 0.62),
        Part::Diagonal => at(std::f32::consts::PI + 0.5 * step, radius * 0.85),
    };
    (c, q, r, virtual_point)
}

/// The ring diagram of the stencil chosen in the editor (valence and part)
/// as a figure: a title naming them, then the diagram filling the rest.
pub fn figure_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui) {
    let v = topic.state.editor_valence.max(3);
    let part = topic.state.editor_part;
    let rule = topic.state.params.rules.rule(v);
    let what = match part {
        Part::Straight => "Straight stencil (edge points)",
        Part::Diagonal => "Diagonal stencil (face points)",
    };
    ui.strong(format!(
        "{what} at a valence-{v} vertex, {} rules",
        topic.state.params.rules.id()
    ));
    let size = ui.available_size().max(Vec2::splat(16.0));
    diagram_ui(topic, ui, v, part, &rule, size);
}

fn diagram_ui(
    topic: &mut SubdivisionTopic,
    ui: &mut egui::Ui,
    v: usize,
    part: Part,
    rule: &ValenceRule,
    size: Vec2,
) {
    let (rect, _) = ui.allocate_exact_size(size, Sense::hover());
    let painter = ui.painter_at(rect);
    let visuals = ui.visuals().clone();
    painter.rect_filled(rect, 4.0, visuals.extreme_bg_color);
    let (p, q, r, virt) = layout(rect, v, part);
    let faint = Stroke::new(1.0, visuals.weak_text_color());
    let accent = Color32::from_rgb(255, 170, 60);
    for i in 0..v {
        let (Some(&a), Some(&b), Some(&d)) = (q.get(i), r.get(i), q.get((i + 1) % v)) else {
            continue;
        };
        let highlight = part == Part::Diagonal && i == 0;
        if highlight {
            painter.add(egui::Shape::convex_polygon(
                vec![p, a, b, d],
                accent.gamma_multiply(0.18),
                Stroke::NONE,
            ));
        }
        painter.line_segment([p, a], faint);
        painter.line_segment([a, b], faint);
        painter.line_segment([b, d], faint);
    }
    if part == Part::Straight
        && let Some(&q0) = q.first()
    {
        painter.line_segment([p, q0], Stroke::new(3.0, accent));
    }
    painter.line_segment([p, virt], Stroke::new(1.0, accent));
    painter.circle_stroke(virt, 6.0, Stroke::new(1.5, accent));
    painter.text(
        virt + Vec2::new(0.0, -10.0),
        egui::Align2::CENTER_BOTTOM,
        if part == Part::Straight { "s" } else { "d" },
        egui::FontId::proportional(13.0),
        accent,
    );
    let stencil = stencil_of(rule, part).clone();
    let mut nodes: Vec<(Slot, Pos2)> = vec![(Slot::Centre, p)];
    nodes.extend(q.iter().enumerate().map(|(i, &x)| (Slot::Q(i), x)));
    nodes.extend(r.iter().enumerate().map(|(i, &x)| (Slot::R(i), x)));
    let reach = ui.spacing().interact_size.y.max(22.0);
    let places: Vec<Pos2> = nodes.iter().map(|(_, pos)| *pos).collect();
    topic.editor.drawn_nodes = Some((
        ui.ctx().cumulative_frame_nr(),
        nodes
            .iter()
            .map(|(slot, pos)| (slot.name(), *pos))
            .collect(),
    ));
    for (slot, pos) in nodes {
        let w = weight(&stencil, slot);
        let id = ui.scope_id().with(("stencil node", slot.name()));
        // A fingertip's reach where the layout asks for taller controls,
        // short of a neighbour's: squares of side d/√2 about points d apart
        // never overlap.
        let room = places
            .iter()
            .map(|other| other.distance(pos))
            .filter(|d| *d > 0.0)
            .fold(f32::INFINITY, f32::min)
            / std::f32::consts::SQRT_2;
        let hit = Rect::from_center_size(pos, Vec2::splat(reach.min(room)));
        let response = ui
            .interact(hit, id, Sense::click_and_drag())
            .on_hover_text(format!(
                "{} = {}: drag up or down to change",
                slot.name(),
                fraction(w)
            ));
        response.widget_info(|| {
            egui::WidgetInfo::labeled(
                egui::Role::SpinButton,
                true,
                format!("weight {}", slot.name()),
            )
        });
        // What a screen reader says of it: "= −1/32".
        ui.ctx().accesskit_node_builder(response.id, |node| {
            node.set_value(fraction(w));
            node.set_numeric_value(w);
        });
        if response.clicked() || response.drag_started() {
            topic.editor.selected = Some(slot);
        }
        if response.drag_started() {
            let before = topic.state.params.clone();
            topic.history.record(&before);
        }
        if response.dragged() {
            let delta = -f64::from(response.drag_delta().y) * 0.005;
            if delta != 0.0 {
                let current = weight(stencil_of(&topic.state.params.rules.rule(v), part), slot);
                set_weight(topic, v, part, slot, current + delta);
            }
        }
        let fill = if w > 1e-12 {
            Color32::from_rgb(90, 160, 255)
        } else if w < -1e-12 {
            Color32::from_rgb(255, 100, 100)
        } else {
            visuals.faint_bg_color
        };
        let radius = 4.0 + (w.abs().sqrt() as f32 * 9.0).min(10.0);
        let selected = topic.editor.selected == Some(slot);
        painter.circle(
            pos,
            radius,
            fill,
            Stroke::new(
                if selected || response.hovered() {
                    2.5
                } else {
                    1.0
                },
                visuals.strong_text_color(),
            ),
        );
        painter.text(
            pos + Vec2::new(0.0, radius + 2.0),
            egui::Align2::CENTER_TOP,
            format!("{} = {}", slot.name(), fraction(w)),
            egui::FontId::proportional(11.0),
            visuals.text_color(),
        );
    }
}

fn weights_grid_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui, v: usize, part: Part) {
    egui::CollapsingHeader::new("Weights as numbers")
        .id_salt("stencil weights")
        .default_open(false)
        .show(ui, |ui| {
            egui::Grid::new("stencil weight grid")
                .num_columns(4)
                .spacing([8.0, 2.0])
                .show(ui, |ui| {
                    let mut slots = vec![Slot::Centre];
                    for i in 0..v {
                        slots.push(Slot::Q(i));
                        slots.push(Slot::R(i));
                    }
                    for (k, slot) in slots.into_iter().enumerate() {
                        let mut w =
                            weight(stencil_of(&topic.state.params.rules.rule(v), part), slot);
                        let label = ui.label(slot.name());
                        let response = ui
                            .add(egui::DragValue::new(&mut w).speed(0.002).max_decimals(6))
                            .labelled_by(label.id);
                        if response.drag_started() || (response.changed() && !response.dragged()) {
                            let before = topic.state.params.clone();
                            topic.history.record(&before);
                        }
                        if response.changed() {
                            set_weight(topic, v, part, slot, w);
                        }
                        if k % 2 == 0 {
                            ui.end_row();
                        }
                    }
                });
        });
}

/// What the sum of a stencil's weights says.
const AFFINE: &str = "The sum of the weights that make a new point. When it is 1 the rule is \
    affine invariant: moving, turning or scaling the mesh moves every new point the same way.";

/// What the ring's names stand for.
const RING_NAMES: [(&str, &str); 3] = [
    ("p", "p: the extraordinary vertex itself"),
    (
        "q",
        "q0, q1, \u{2026}: p's neighbours along its edges, q0 the one the new edge point is on",
    ),
    (
        "r",
        "r0, r1, \u{2026}: the vertices across p's faces, diagonally from p (r0 in the face of q0 and q1)",
    ),
];

fn ring_name_meaning(name: &str) -> &'static str {
    RING_NAMES
        .iter()
        .find(|(start, _)| name.starts_with(start))
        .map_or("a vertex of the ring beyond p's faces", |(_, meaning)| {
            meaning
        })
}

fn effective_ui(ui: &mut egui::Ui, v: usize, params: &Params) {
    ui.strong("Effective weights of the real vertices");
    let (edge, face) = match effective_weights(v, params) {
        Ok(weights) => weights,
        Err(e) => {
            ui.label(format!("The effective weights could not be found: {e}."));
            return;
        }
    };
    ui.label(
        "What each vertex of p's ring finally gets in the new points (the exam states its \
         answer this way).",
    );
    let show = |ui: &mut egui::Ui, id: &str, w: &RingWeights| {
        egui::Grid::new(id)
            .num_columns(2)
            .striped(true)
            .show(ui, |ui| {
                let row = |ui: &mut egui::Ui, name: String, x: f64, meaning: &str| {
                    ui.label(name).on_hover_text(meaning);
                    ui.label(fraction(x)).on_hover_text(meaning);
                    ui.end_row();
                };
                row(ui, "p".to_owned(), w.centre, ring_name_meaning("p"));
                for (i, x) in w.q.iter().enumerate() {
                    row(ui, format!("q{i}"), *x, ring_name_meaning("q"));
                }
                for (i, x) in w.r.iter().enumerate() {
                    row(ui, format!("r{i}"), *x, ring_name_meaning("r"));
                }
                for (name, x) in &w.outer {
                    row(
                        ui,
                        name.replace('_', ""),
                        *x,
                        "a vertex of the next ring out, beyond p's faces",
                    );
                }
                row(ui, "sum".to_owned(), w.sum(), AFFINE);
            });
    };
    egui::CollapsingHeader::new(format!("Edge point p q0 (valence {v})"))
        .id_salt("effective edge")
        .default_open(true)
        .show(ui, |ui| {
            show(ui, "effective edge grid", &edge);
        });
    egui::CollapsingHeader::new(format!("Face point of p q0 r0 q1 (valence {v})"))
        .id_salt("effective face")
        .default_open(false)
        .show(ui, |ui| {
            show(ui, "effective face grid", &face);
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_indices_pair_up_as_the_presets_are_symmetric() {
        for v in 3..=12 {
            for i in 0..v {
                for part in [Part::Straight, Part::Diagonal] {
                    for slot in [Slot::Q(i), Slot::R(i)] {
                        let m = mirror_index(part, slot, v);
                        assert_eq!(mirror_index(part, m, v), slot, "{part:?} {slot:?} v={v}");
                    }
                }
            }
            assert_eq!(mirror_index(Part::Straight, Slot::Q(0), v), Slot::Q(0));
            assert_eq!(mirror_index(Part::Straight, Slot::Q(1), v), Slot::Q(v - 1));
            assert_eq!(mirror_index(Part::Diagonal, Slot::Q(0), v), Slot::Q(1));
            assert_eq!(mirror_index(Part::Diagonal, Slot::R(0), v), Slot::R(0));
        }
    }

    #[test]
    fn fractions_read_like_the_exam() {
        assert_eq!(fraction(-1.0 / 32.0), "\u{2212}1/32");
        assert_eq!(fraction(9.0 / 16.0), "9/16");
        assert_eq!(fraction(-1.0 / 48.0), "\u{2212}1/48");
        assert_eq!(fraction(1.0), "1");
        assert_eq!(fraction(0.0), "0");
        assert_eq!(fraction(std::f64::consts::PI), "3.1416");
    }
}
