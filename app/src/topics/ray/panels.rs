//! The ray topic's panels: presets, numeric fields, the formula with the
//! exam's if-chain, the f(t) plot, the eye view and the precision explorer.

use egui::{Color32, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoints, Points, Text, VLine};
use gfxlab_core::ray_sphere::{
    Case, Intersection, Precision, Preset, RaySphereQuery, Solver, precision_sweep,
    textbook_f32_breakdown_distance,
};
use glam::DVec3;

use super::{Edit, Layout, RayTopic, eye_view, palette};
use crate::topic::TopicContext;
use crate::walkthrough::highlight;
use crate::widgets::swatch;

/// A number as the panels print it: up to 6 significant digits, no noise.
pub fn num(x: f64) -> String {
    if x == 0.0 {
        return "0".to_owned();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10();
    if !(-4.0..7.0).contains(&magnitude) {
        return format!("{x:.4e}");
    }
    let decimals = (5 - magnitude.floor() as i32).clamp(0, 9) as usize;
    let text = format!("{x:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}

fn vec_text(v: DVec3) -> String {
    format!("({}, {}, {})", num(v.x), num(v.y), num(v.z))
}

pub fn view_bar_ui(topic: &mut RayTopic, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        ui.label("View:");
        ui.selectable_value(&mut topic.layout, Layout::CrossSection, "Cross-section");
        ui.selectable_value(&mut topic.layout, Layout::ThreeD, "3D");
        ui.selectable_value(&mut topic.layout, Layout::Both, "Both");
        ui.separator();
        match &topic.result {
            Ok(_) if topic.practice.hidden => {
                ui.label(
                    RichText::new("Practice: the answer is hidden until you check it").strong(),
                );
            }
            Ok(result) => {
                let (text, color) = case_badge(result);
                ui.label(RichText::new(text).strong().color(color));
            }
            Err(error) => {
                ui.colored_label(Color32::from_rgb(230, 110, 110), error);
            }
        }
    });
}

fn case_badge(result: &Intersection) -> (String, Color32) {
    let tangent = if result.tangent {
        " (tangent: a double root)"
    } else {
        ""
    };
    match result.case {
        Case::Miss => ("Miss: no real roots".to_owned(), Color32::from_gray(170)),
        Case::Behind => (
            "No hit: the sphere is behind the eye".to_owned(),
            Color32::from_rgb(190, 150, 230),
        ),
        Case::Outside => (
            format!("Outside hit at t1{tangent}"),
            eye_view::case_color(Case::Outside),
        ),
        Case::Inside => (
            format!("Inside hit at t2{tangent}"),
            eye_view::case_color(Case::Inside),
        ),
    }
}

pub fn controls_ui(topic: &mut RayTopic, ui: &mut egui::Ui, _cx: &mut TopicContext<'_>) {
    ui.heading("Ray\u{2013}sphere intersection");
    ui.label("P(t) = E + tD meets the sphere |P \u{2212} C| = r where a t\u{b2} + b t + c = 0. Drag E, the tip of D, C or the radius handle in either view, or type exact values.");
    ui.horizontal(|ui| {
        if ui
            .add_enabled(topic.history.can_undo(), egui::Button::new("Undo"))
            .on_hover_text("Ctrl+Z")
            .clicked()
        {
            let mut edit = topic.edit;
            if let Some(previous) = topic.history.undo(&edit) {
                edit = previous;
                topic.edit = edit;
                topic.recompute();
            }
        }
        if ui
            .add_enabled(topic.history.can_redo(), egui::Button::new("Redo"))
            .on_hover_text("Ctrl+Shift+Z")
            .clicked()
            && let Some(next) = topic.history.redo(&topic.edit)
        {
            topic.edit = next;
            topic.recompute();
        }
    });
    ui.separator();

    highlight::section(ui, highlight::RAY_PRESETS, |ui| {
        egui::CollapsingHeader::new("Presets")
            .default_open(true)
            .show(ui, |ui| {
                ui.horizontal_wrapped(|ui| {
                    for preset in Preset::ALL {
                        let selected = topic.edit.query == preset.query();
                        if ui.selectable_label(selected, preset.title()).clicked() {
                            topic.apply_preset(preset);
                        }
                    }
                });
            })
    });

    highlight::section(ui, highlight::RAY_SOLVER, |ui| {
        egui::CollapsingHeader::new("Solver").default_open(true).show(ui, |ui| {
        let mut edit = topic.edit;
        ui.horizontal(|ui| {
            ui.label("Formula:");
            ui.radio_value(&mut edit.solver, Solver::Textbook, "Textbook").on_hover_text("(\u{2212}b \u{b1} \u{221a}(b\u{b2} \u{2212} 4ac)) / 2a, as in the exam");
            ui.radio_value(&mut edit.solver, Solver::Stable, "Stable").on_hover_text("Ray Tracing Gems ch. 7: discriminant from the distance of C to the ray; roots from q = \u{2212}\u{bd}(b + sign(b)\u{221a}disc)");
        });
        ui.horizontal(|ui| {
            ui.label("Arithmetic:");
            ui.radio_value(&mut edit.precision, Precision::F32, "f32 (single)");
            ui.radio_value(&mut edit.precision, Precision::F64, "f64 (double)");
        });
        topic.set_edit(edit, true);
    })
    });

    highlight::section(ui, highlight::RAY_SCENE, |ui| {
        egui::CollapsingHeader::new("Scene")
            .default_open(true)
            .show(ui, |ui| scene_fields_ui(topic, ui))
    });
    highlight::section(ui, highlight::RAY_QUADRATIC, |ui| {
        egui::CollapsingHeader::new("The quadratic")
            .default_open(true)
            .show(ui, |ui| formula_ui(topic, ui))
    });
    egui::CollapsingHeader::new("Eye view").default_open(true).show(ui, |ui| {
        ui.label(RichText::new("Ray-traced from E looking along D with the same intersection code; shaded by N\u{b7}L.").small());
        if topic.practice.hidden {
            ui.label(HIDDEN);
            return;
        }
        let Edit { query, solver, precision } = topic.edit;
        topic.eye_view.ui(ui, &query, solver, precision);
    });
    highlight::section(ui, highlight::RAY_PRECISION, |ui| {
        egui::CollapsingHeader::new("Precision explorer")
            .default_open(false)
            .show(ui, |ui| precision_ui(topic, ui))
    });
}

fn vec_row(ui: &mut egui::Ui, name: &str, v: &mut DVec3, speed: f64) {
    ui.label(name);
    ui.horizontal(|ui| {
        for (axis, value) in [("x", &mut v.x), ("y", &mut v.y), ("z", &mut v.z)] {
            let response = ui
                .add(
                    egui::DragValue::new(value)
                        .speed(speed)
                        .max_decimals(6)
                        .prefix(format!("{axis} ")),
                )
                .on_hover_text(format!("{name}, {axis} component"));
            name_for_screen_readers(ui, &response, &format!("{name}, {axis}"));
        }
    });
    ui.end_row();
}

/// Names a number box in the accessibility tree by what it edits ("Eye E,
/// x"), not only by its visible prefix ("x"), so a screen reader (and a
/// test) can tell the nine coordinate boxes apart.
fn name_for_screen_readers(ui: &egui::Ui, response: &egui::Response, name: &str) {
    ui.ctx()
        .accesskit_node_builder(response.id, |node| node.set_label(name));
}

fn scene_fields_ui(topic: &mut RayTopic, ui: &mut egui::Ui) {
    let mut query: RaySphereQuery = topic.edit.query;
    let scale = (query.radius.abs() + (query.centre - query.eye).length()).max(1e-3);
    let speed = scale * 0.005;
    let mut any_started = false;
    egui::Grid::new("ray scene fields")
        .num_columns(2)
        .show(ui, |ui| {
            vec_row(ui, "Eye E", &mut query.eye, speed);
            vec_row(ui, "Direction D", &mut query.direction, speed);
            vec_row(ui, "Centre C", &mut query.centre, speed);
            ui.label("Radius r");
            let response = ui.add(
                egui::DragValue::new(&mut query.radius)
                    .speed(speed)
                    .max_decimals(6)
                    .prefix("r "),
            );
            name_for_screen_readers(ui, &response, "Radius r");
            any_started |= response.drag_started() || response.gained_focus();
            ui.end_row();
        });
    if query != topic.edit.query {
        // One undo step per field edit, not per pixel of a drag.
        let dragging = ui.ctx().input(|i| i.pointer.any_down());
        topic.propose(query, !dragging || any_started);
    }
    if let Some(reason) = &topic.rejection {
        ui.colored_label(Color32::from_rgb(230, 130, 90), reason);
    }
    ui.label(
        RichText::new(format!(
            "|D| = {}",
            num(topic.edit.query.direction.length())
        ))
        .small(),
    );
}

fn branch_line(ui: &mut egui::Ui, taken: bool, text: &str) {
    let rich = RichText::new(text);
    if taken {
        egui::Frame::new()
            .fill(Color32::from_rgb(60, 110, 60))
            .corner_radius(3.0)
            .inner_margin(egui::Margin::symmetric(4, 1))
            .show(ui, |ui| ui.label(rich.color(Color32::WHITE).strong()));
    } else {
        ui.label(rich.weak());
    }
}

/// What a panel says in place of what would give a practice answer away.
const HIDDEN: &str = "Hidden while you answer the practice question: check your answer or show the working to see it.";

fn formula_ui(topic: &RayTopic, ui: &mut egui::Ui) {
    if topic.practice.hidden {
        ui.label(HIDDEN);
        return;
    }
    let q = topic.edit.query;
    let Ok(result) = &topic.result else {
        ui.label("No valid scene.");
        return;
    };
    let quad = result.quadratic;
    egui::Grid::new("ray formula")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            // Each symbol's definition on hover (the name and its value).
            let mut row = |name: &str, value: String, meaning: &str| {
                ui.label(RichText::new(name).monospace()).on_hover_text(meaning);
                ui.label(RichText::new(value).monospace()).on_hover_text(meaning);
                ui.end_row();
            };
            row(
                "a = D\u{b7}D",
                num(quad.a),
                "a: the coefficient of t\u{b2}, the squared length of the direction D (never 0 for a real ray)",
            );
            row(
                "b = 2(E\u{2212}C)\u{b7}D",
                num(quad.b),
                "b: the coefficient of t, twice the dot product of E \u{2212} C (from the centre C to the eye E) with D",
            );
            row(
                "c = |E\u{2212}C|\u{b2} \u{2212} r\u{b2}",
                num(quad.c),
                "c: the squared distance of the eye E from the centre C, less the squared radius r\u{b2}; negative when the eye is inside",
            );
            let disc_name = match result.solver {
                Solver::Textbook => "b\u{b2} \u{2212} 4ac",
                Solver::Stable => "4a(r\u{b2} \u{2212} l\u{b2})",
            };
            row(
                &format!("disc = {disc_name}"),
                num(quad.discriminant),
                "The discriminant b\u{b2} \u{2212} 4ac: negative when the ray's line misses the sphere, 0 when it touches it (tangent). The stable solver computes it as 4a(r\u{b2} \u{2212} l\u{b2}), with l the distance from C to the line.",
            );
            match result.roots {
                Some((t1, t2)) => {
                    row("t1", num(t1), "t1: the smaller root, where the line enters the sphere (t < 0 is behind the eye)");
                    row("t2", num(t2), "t2: the larger root, where the line leaves the sphere");
                }
                None => row(
                    "t1, t2",
                    "no real roots".to_owned(),
                    "The roots t of a t\u{b2} + b t + c = 0: none when the discriminant is negative",
                ),
            }
            if let Some(hit) = result.hit {
                row(
                    "P = E + tD",
                    vec_text(hit.point),
                    "P: the hit point, E + t1\u{b7}D from outside, E + t2\u{b7}D from inside",
                );
                row(
                    "N (unit)",
                    vec_text(hit.normal),
                    "N: the normal at P, made unit length: P \u{2212} C (outward) when the eye is outside, C \u{2212} P (inward, facing the eye) when inside",
                );
            }
        });
    ui.add_space(4.0);
    ui.label("The exam's algorithm (sorted roots t1 \u{2264} t2):");
    let case = result.case;
    branch_line(
        ui,
        case == Case::Miss,
        "1. b\u{b2} \u{2212} 4ac < 0: no intersection (miss)",
    );
    branch_line(
        ui,
        case == Case::Behind,
        "2. t1 \u{2264} t2 < 0: sphere behind the eye, no hit",
    );
    branch_line(
        ui,
        case == Case::Outside,
        "3. 0 \u{2264} t1: eye outside: P = E + t1\u{b7}D, N = P \u{2212} C",
    );
    branch_line(
        ui,
        case == Case::Inside,
        "4. t1 < 0 \u{2264} t2: eye inside: P = E + t2\u{b7}D, N = C \u{2212} P",
    );
    if result.tangent {
        ui.label(
            RichText::new("b\u{b2} = 4ac: a double root, the ray grazes the sphere (tangent).")
                .italics(),
        );
    }
    let _ = q;
}

/// The f(t) = a t² + b t + c plot with the roots, t = 0 and the vertex.
pub fn plot_ui(topic: &RayTopic, ui: &mut egui::Ui) {
    if topic.practice.hidden {
        ui.label(RichText::new("f(t) = a t\u{b2} + b t + c").strong());
        ui.label(HIDDEN);
        return;
    }
    let Ok(result) = &topic.result else {
        ui.label("No valid scene.");
        return;
    };
    let q = result.quadratic;
    let vertex_t = if q.a == 0.0 { 0.0 } else { -q.b / (2.0 * q.a) };
    let mut marks = vec![0.0, vertex_t];
    if let Some((t1, t2)) = result.roots {
        marks.extend([t1, t2]);
    }
    let f = |t: f64| q.a * t * t + q.b * t + q.c;
    let legend_inside = crate::widgets::legend_fits(ui.available_size());
    let title = RichText::new("f(t) = a t\u{b2} + b t + c").strong();
    let Some(window) = plot_window(&marks, f) else {
        ui.label(title);
        ui.label(
            "The numbers of this quadratic are too far apart to plot \
             (the curve's values overflow or its range rounds to a point).",
        );
        return;
    };
    let curve: PlotPoints<'_> = (0..=240)
        .map(|i| {
            let t = window.t_min + (window.t_max - window.t_min) * f64::from(i) / 240.0;
            [t, f(t)]
        })
        .collect();
    let mut plot = Plot::new("ray quadratic plot");
    if legend_inside {
        ui.label(title);
        plot = plot.legend(Legend::default().position(egui_plot::Corner::LeftTop));
    } else {
        use crate::widgets::KeyMark;
        let mut key = vec![
            (palette::RAY, KeyMark::Line, "f(t)"),
            (Color32::from_gray(120), KeyMark::Line, "f = 0"),
            (palette::EYE, KeyMark::Dashed, "t = 0 (the eye)"),
        ];
        if result.roots.is_some() {
            key.push((palette::ROOT, KeyMark::Dot, "roots t1, t2"));
        }
        key.push((palette::PERPENDICULAR, KeyMark::Dot, "vertex \u{2212}b/2a"));
        crate::widgets::plot_key(ui, title, &key);
    }
    // A pinch (or Ctrl+wheel) zooms, a double tap or click fits it again;
    // the wheel alone scrolls the panel.
    plot.allow_scroll(false)
        .allow_zoom(true)
        .allow_drag(false)
        .x_axis_label("t")
        .include_x(window.t_min)
        .include_x(window.t_max)
        .include_y(window.f_min)
        .include_y(window.f_max)
        .show(ui, |plot| {
            plot.line(Line::new("f(t)", curve).color(palette::RAY).width(2.0));
            plot.hline(egui_plot::HLine::new("f = 0", 0.0).color(Color32::from_gray(120)));
            plot.vline(
                VLine::new("t = 0 (the eye)", 0.0)
                    .color(palette::EYE)
                    .style(egui_plot::LineStyle::dashed_loose()),
            );
            if let Some((t1, t2)) = result.roots {
                plot.points(
                    Points::new("roots t1, t2", vec![[t1, 0.0], [t2, 0.0]])
                        .radius(5.0)
                        .color(palette::ROOT),
                );
                plot.text(
                    Text::new("", [t1, 0.0].into(), "t1")
                        .anchor(egui::Align2::RIGHT_BOTTOM)
                        .color(palette::ROOT),
                );
                plot.text(
                    Text::new("", [t2, 0.0].into(), "t2")
                        .anchor(egui::Align2::LEFT_BOTTOM)
                        .color(palette::ROOT),
                );
            }
            plot.points(
                Points::new("vertex \u{2212}b/2a", vec![[vertex_t, f(vertex_t)]])
                    .radius(4.0)
                    .color(palette::PERPENDICULAR),
            );
        });
}

/// What the f(t) plot shows: a t range around `marks` and the range of f on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotWindow {
    pub t_min: f64,
    pub t_max: f64,
    pub f_min: f64,
    pub f_max: f64,
}

/// The window for the f(t) plot: every mark (t = 0, the vertex, the roots)
/// with a margin, and f's values there and at the ends with 0 included.
/// `None` when the numbers cannot be drawn: a mark or a value of f is not
/// finite, or the range is too narrow for its magnitude to have distinct
/// ends (a plot needs a width and a height above zero).
pub fn plot_window(marks: &[f64], f: impl Fn(f64) -> f64) -> Option<PlotWindow> {
    let lo = marks.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = marks.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    // A margin that is visible whatever the magnitude of the numbers.
    let magnitude = lo.abs().max(hi.abs());
    let pad = ((hi - lo) * 0.35).max(1.0).max(magnitude * 1e-6);
    let (t_min, t_max) = (lo - pad, hi + pad);
    let mut f_min = 0.0_f64;
    let mut f_max = 0.0_f64;
    let samples = (0..=240).map(|i| t_min + (t_max - t_min) * f64::from(i) / 240.0);
    for t in samples.chain(marks.iter().copied()) {
        let y = f(t);
        if !y.is_finite() {
            return None;
        }
        f_min = f_min.min(y);
        f_max = f_max.max(y);
    }
    if f_max <= f_min {
        // A flat curve along f = 0 (both ends still 0) gets a visible height.
        f_max = f_min + 1.0;
    }
    let usable = |a: f64, b: f64| a.is_finite() && b.is_finite() && (b - a).is_finite() && b > a;
    // The plot divides its width and height into pixels: each must be wider
    // than the numbers' own rounding step.
    let distinct = |a: f64, b: f64| (b - a) > a.abs().max(b.abs()) * 1e-9;
    (usable(t_min, t_max)
        && usable(f_min, f_max)
        && distinct(t_min, t_max)
        && distinct(f_min, f_max))
    .then_some(PlotWindow {
        t_min,
        t_max,
        f_min,
        f_max,
    })
}

/// The explorer's curves (241 distances from 1 to 10^6 radii) and the
/// breakdown distance: the same in every run, so computed once, not per frame.
fn precision_curves() -> (&'static [gfxlab_core::ray_sphere::PrecisionSample], f64) {
    static CURVES: std::sync::OnceLock<(Vec<gfxlab_core::ray_sphere::PrecisionSample>, f64)> =
        std::sync::OnceLock::new();
    let (sweep, breakdown) = CURVES.get_or_init(|| {
        let distances: Vec<f64> = (0..=240)
            .map(|i| 10f64.powf(6.0 * f64::from(i) / 240.0))
            .collect();
        (
            precision_sweep(&distances),
            textbook_f32_breakdown_distance(),
        )
    });
    (sweep, *breakdown)
}

fn precision_ui(topic: &mut RayTopic, ui: &mut egui::Ui) {
    ui.label("A unit sphere straight ahead at a distance d (in radii). In f32 the textbook formula loses r entirely once d > 4096: it sees a tangent or a miss where the true roots are d \u{2212} 1 and d + 1.");
    ui.add(
        egui::Slider::new(&mut topic.far_distance_radii, 1.0..=1e6)
            .logarithmic(true)
            .text("distance d (radii)"),
    );
    let (sweep, breakdown) = precision_curves();
    let d = topic.far_distance_radii;
    let here = precision_sweep(&[d]);
    if let Some(sample) = here.first() {
        egui::Grid::new("precision here")
            .num_columns(2)
            .show(ui, |ui| {
                let show =
                    |e: Option<f64>| e.map_or_else(|| "no hit".to_owned(), |e| format!("{e:.2e}"));
                ui.label("relative error in t1, textbook f32");
                ui.label(show(sample.textbook_f32));
                ui.end_row();
                ui.label("stable f32");
                ui.label(show(sample.stable_f32));
                ui.end_row();
                ui.label("textbook f64");
                ui.label(show(sample.textbook_f64));
                ui.end_row();
                ui.label("textbook f32 reports");
                ui.label(if sample.textbook_f32_tangent {
                    "a tangent".to_owned()
                } else {
                    sample.textbook_f32_case.describe().to_owned()
                });
                ui.end_row();
            });
    }
    // Errors of exactly 0 cannot go on a log axis: show them at 1e-18.
    let series =
        |pick: fn(&gfxlab_core::ray_sphere::PrecisionSample) -> Option<f64>| -> Vec<[f64; 2]> {
            sweep
                .iter()
                .filter_map(|s| pick(s).map(|e| [s.distance_radii.log10(), e.max(1e-18).log10()]))
                .collect()
        };
    let curves = [
        (
            "textbook f32",
            Color32::from_rgb(240, 110, 90),
            series(|s| s.textbook_f32),
        ),
        (
            "stable f32",
            Color32::from_rgb(110, 200, 120),
            series(|s| s.stable_f32),
        ),
        (
            "textbook f64",
            Color32::from_rgb(120, 160, 255),
            series(|s| s.textbook_f64),
        ),
    ];
    Plot::new("precision plot")
        .height(190.0)
        .allow_scroll(false)
        .allow_zoom(false)
        .allow_drag(false)
        .include_y(-18.0)
        .include_y(0.5)
        .x_axis_label("log10 d (radii)")
        .y_axis_label("log10 error")
        .show(ui, |plot| {
            for (name, color, points) in curves.clone() {
                plot.line(Line::new(name, points).color(color));
            }
            plot.vline(
                VLine::new("breakdown", breakdown.log10())
                    .color(Color32::from_rgb(240, 110, 90))
                    .style(egui_plot::LineStyle::dashed_loose()),
            );
            plot.vline(VLine::new("d", d.log10()).color(palette::EYE));
        });
    ui.horizontal_wrapped(|ui| {
        for (name, color, _) in &curves {
            swatch(ui, *color);
            ui.label(*name);
        }
        swatch(ui, palette::EYE);
        ui.label("current d");
    });
    ui.label(RichText::new("Relative error in t1 against a stable f64 reference; an exact result is drawn at 1e-18. A gap means that solver saw no hit.").small());
    ui.label(format!(
        "Textbook f32 stops reporting two roots at d \u{2248} {}.",
        num(breakdown)
    ));
    if ui
        .button("Put this sphere in the scene")
        .on_hover_text("E = 0, D = (0, 0, 1), C = (0, 0, d), r = 1")
        .clicked()
    {
        let query = RaySphereQuery {
            eye: DVec3::ZERO,
            direction: DVec3::Z,
            centre: DVec3::new(0.0, 0.0, d),
            radius: 1.0,
        };
        topic.propose(query, true);
        topic.viewport.request_frame();
    }
}

#[cfg(test)]
mod tests {
    use super::{num, plot_window};

    #[test]
    fn numbers_print_without_noise() {
        assert_eq!(num(0.0), "0");
        assert_eq!(num(4.0), "4");
        assert_eq!(num(-2.5), "-2.5");
        assert_eq!(num(4_099.000_000_1), "4099");
        assert_eq!(num(0.333_333_333), "0.333333");
        assert_eq!(num(1e-7), "1.0000e-7");
    }

    fn quadratic(a: f64, b: f64, c: f64) -> impl Fn(f64) -> f64 {
        move |t| a * t * t + b * t + c
    }

    #[test]
    fn the_plot_window_holds_every_mark_and_the_curve() {
        // The outside-hit preset: t1 = 4, t2 = 6, vertex 5.
        let f = quadratic(1.0, -10.0, 24.0);
        let w = plot_window(&[0.0, 5.0, 4.0, 6.0], &f).expect("plottable");
        assert!(w.t_min < 0.0 && w.t_max > 6.0, "{w:?}");
        for t in [w.t_min, 0.0, 4.0, 5.0, 6.0, w.t_max] {
            assert!((w.f_min..=w.f_max).contains(&f(t)), "f({t}) outside {w:?}");
        }
        assert!(
            (w.f_min + 1.0).abs() < 1e-12,
            "the vertex f(5) = -1 is the lowest point: {w:?}"
        );
    }

    #[test]
    fn a_quadratic_too_wide_to_plot_is_refused_not_drawn() {
        // f's values overflow f64 on the plotted range.
        assert_eq!(
            plot_window(&[0.0, 1e200], quadratic(1.0, -2e200, 1.0)),
            None
        );
        // A mark that is not finite.
        assert_eq!(
            plot_window(&[0.0, f64::INFINITY], quadratic(1.0, 0.0, 0.0)),
            None
        );
        assert_eq!(
            plot_window(&[0.0, f64::NAN], quadratic(1.0, 0.0, 0.0)),
            None
        );
    }

    #[test]
    fn the_margin_scales_with_the_numbers() {
        // Marks far from 0 and close together: the window still has ends
        // that differ at that magnitude.
        let w = plot_window(&[1e20, 1e20], |_| 1.0e3).expect("plottable");
        assert!(w.t_max - w.t_min > 1e14, "{w:?}");
        // A flat curve along f = 0 gets a height.
        let flat = plot_window(&[0.0, 1.0], |_| 0.0).expect("plottable");
        assert_eq!((flat.f_min, flat.f_max), (0.0, 1.0));
    }
}
