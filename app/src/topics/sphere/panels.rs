//! The sphere topic's panels: method and budget, the step-through, the
//! metrics table and the comparison of every method at the same budget.

use egui::{Color32, RichText};
use egui_plot::{Line, Plot, Points};
use gfxlab_core::tessellation::{
    Base, Comparison, Criterion, Fit, MAX_TRIANGLES, Method, Metrics, SphereSpec, budget_share,
    compare, comparison_of, comparison_row, generate, metrics, plan,
};

use super::{Coloring, FULL_DRAW_UP_TO, RADIUS, SphereTopic, Stage, ramp};
use crate::topic::TopicContext;
use crate::walkthrough::highlight;
use crate::worker::LatestWorker;

/// Budgets above this are compared on a worker thread.
const COMPARE_IN_BACKGROUND_ABOVE: u64 = 100_000;

fn criterion_title(c: Criterion) -> &'static str {
    match c {
        Criterion::MaxDeviation => "largest distance from the sphere",
        Criterion::MeanDeviation => "mean distance from the sphere",
        Criterion::AreaRatio => "largest/smallest triangle area",
        Criterion::MinAngle => "smallest angle (larger is better)",
    }
}

pub fn percent(x: f64) -> String {
    format!("{:+.4}%", x * 100.0)
}

/// The comparison table for one budget (computed off the UI thread when big)
/// and the error-against-count curves (computed once).
pub struct ComparisonCache {
    pub criterion: Criterion,
    key: Option<(u64, Fit, Criterion)>,
    pub table: Option<Result<Comparison, String>>,
    /// Compares large budgets off the UI thread, the newest budget only.
    worker: LatestWorker<(u64, Fit, Criterion), Result<Comparison, String>>,
    curves: Option<Vec<(Method, Vec<[f64; 2]>)>>,
}

impl Default for ComparisonCache {
    fn default() -> Self {
        Self {
            criterion: Criterion::MaxDeviation,
            key: None,
            table: None,
            // One method at a time, pausing between them (in the browser,
            // each gets its own slice of a frame).
            worker: LatestWorker::new(
                "sphere comparison",
                |(budget, fit, criterion), checkpoint| async move {
                    let mut rows = Vec::new();
                    for method in Method::ALL {
                        rows.extend(
                            comparison_row(method, budget, fit, RADIUS)
                                .map_err(|e| e.to_string())?,
                        );
                        if checkpoint.pause().await {
                            return Err("overtaken by a newer comparison".to_owned());
                        }
                    }
                    Ok(comparison_of(rows, criterion))
                },
            ),
            curves: None,
        }
    }
}

impl ComparisonCache {
    fn refresh(&mut self, budget: u64, fit: Fit, ctx: &egui::Context) {
        let key = (budget, fit, self.criterion);
        if self.key != Some(key) {
            self.key = Some(key);
            self.table = None;
            if budget > COMPARE_IN_BACKGROUND_ABOVE {
                if let Err(error) = self.worker.submit(key, Some(ctx)) {
                    self.table = Some(Err(error));
                }
            } else {
                self.worker.cancel();
                self.table =
                    Some(compare(budget, fit, self.criterion, RADIUS).map_err(|e| e.to_string()));
            }
        }
        if let Some(answer) = self.worker.poll() {
            self.table = Some(answer.and_then(|result| result));
        } else if self.worker.is_busy() {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
    }

    /// True while the comparison is measured in the background.
    pub fn is_busy(&self) -> bool {
        self.worker.is_busy()
    }

    /// Largest deviation against triangle count for each method.
    fn curves(&mut self) -> &[(Method, Vec<[f64; 2]>)] {
        self.curves.get_or_insert_with(|| error_curves().clone())
    }
}

/// Largest distance from the sphere against triangle count, for each method,
/// for meshes up to 8000 triangles. The same for every run, so computed once.
fn error_curves() -> &'static Vec<(Method, Vec<[f64; 2]>)> {
    static CURVES: std::sync::OnceLock<Vec<(Method, Vec<[f64; 2]>)>> = std::sync::OnceLock::new();
    CURVES.get_or_init(|| {
        let budgets = [
            4u64, 8, 12, 20, 32, 48, 80, 128, 200, 320, 512, 800, 1280, 2000, 3200, 5120, 8000,
        ];
        Method::ALL
            .iter()
            .map(|&method| {
                let mut specs: Vec<SphereSpec> = budgets
                    .iter()
                    .filter_map(|b| plan(method, *b, Fit::Under).ok())
                    .collect();
                specs.dedup();
                let points = specs
                    .iter()
                    .filter_map(|spec| {
                        let mesh = generate(spec, RADIUS).ok()?;
                        let m = metrics(&mesh, RADIUS);
                        Some([(m.faces as f64).log10(), m.max_deviation.max(1e-12).log10()])
                    })
                    .collect();
                (method, points)
            })
            .collect()
    })
}

pub fn view_bar_ui(topic: &mut SphereTopic, ui: &mut egui::Ui) {
    // Wrapped, and the build's progress and Cancel first, so they stay in
    // sight however narrow the view is.
    ui.horizontal_wrapped(|ui| {
        if topic.is_busy() {
            ui.spinner();
            ui.label("Building the mesh\u{2026}");
            if ui
                .button("Cancel")
                .on_hover_text("Stop building; the mesh on screen stays")
                .clicked()
            {
                topic.cancel_job();
            }
        } else if let (Some(wanted), Some(shown)) = (topic.cancelled, &topic.shown)
            && shown.spec != wanted
        {
            ui.colored_label(
                Color32::from_rgb(230, 170, 90),
                format!(
                    "Building was cancelled: the view still shows {} ({} triangles).",
                    shown.spec.label(),
                    shown.spec.triangle_count()
                ),
            );
        }
        match (&topic.planned, topic.current_spec()) {
            (Ok(_), Some(spec))
                if topic.answer_hidden && !matches!(spec, SphereSpec::Split { level: 0, .. }) =>
            {
                ui.label(
                    RichText::new(if matches!(spec, SphereSpec::Uv { .. }) {
                        "Practice: the UV sphere is hidden until you answer (its lines could be counted)"
                    } else {
                        "Practice: this mesh's parameters and counts are hidden until you answer"
                    })
                    .strong(),
                );
            }
            (Ok(_), Some(spec)) => {
                ui.label(RichText::new(spec.label()).strong());
                ui.label(format!(
                    "{} triangles, {} vertices",
                    spec.triangle_count(),
                    spec.vertex_count()
                ));
                if let Some(shown) = &topic.shown
                    && shown.spec == spec
                    && matches!(spec, SphereSpec::Split { level, .. } if level > 0)
                {
                    ui.label(match shown.stage {
                        Stage::Split => RichText::new("midpoints on the flat faces")
                            .color(Color32::from_rgb(255, 150, 80)),
                        Stage::Pushed => RichText::new("midpoints pushed onto the sphere")
                            .color(Color32::from_rgb(130, 200, 130)),
                    });
                }
            }
            (Err(error), _) => {
                ui.colored_label(Color32::from_rgb(230, 120, 100), error.to_string());
            }
            _ => {}
        }
    });
    if let Some(spec) = topic.current_spec()
        && spec.triangle_count() > FULL_DRAW_UP_TO
    {
        ui.label(
            RichText::new(format!(
                "This mesh has {} triangles: above {FULL_DRAW_UP_TO} the view draws it smooth-shaded from shared vertices, without the wireframe, colours or new-vertex marks.",
                spec.triangle_count(),
            ))
            .small(),
        );
    }
}

fn method_combo(ui: &mut egui::Ui, method: &mut Method) -> bool {
    let mut changed = false;
    egui::ComboBox::from_label("Method")
        .selected_text(method.title())
        .width(220.0)
        .show_ui(ui, |ui| {
            for m in Method::ALL {
                changed |= ui.selectable_value(method, m, m.title()).changed();
            }
        });
    changed
}

/// What the panel says in place of what would give a practice answer away.
const HIDDEN: &str =
    "The chosen level and the counts are hidden while you answer the practice question.";

pub fn controls_ui(topic: &mut SphereTopic, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) {
    ui.heading("Sphere tessellation");
    ui.label("Approximate a sphere with at most D triangles. A platonic solid split 1-to-4 has N0\u{b7}4^n faces (N0 = 4, 8 or 20); a latitude/longitude sphere with n rings and m segments has 2m(n \u{2212} 2).");
    ui.separator();

    let mut replan = highlight::section(ui, highlight::SPHERE_METHOD, |ui| {
        method_combo(ui, &mut topic.state.method)
    });
    highlight::section(ui, highlight::SPHERE_BUDGET, |ui| {
        ui.horizontal(|ui| {
            let label = ui.label("Budget D");
            let edit = ui
                .add(egui::TextEdit::singleline(&mut topic.budget_text).desired_width(90.0))
                .labelled_by(label.id);
            if edit.lost_focus() || (edit.changed() && !edit.has_focus()) {
                match topic.budget_text.trim().replace(['_', ','], "").parse::<u64>() {
                    Ok(value) if (1..=MAX_TRIANGLES).contains(&value) => {
                        topic.state.budget = value;
                        replan = true;
                    }
                    _ => {
                        cx.notices.error(format!(
                            "The budget must be a whole number of triangles from 1 to {MAX_TRIANGLES}, not \u{201c}{}\u{201d}.",
                            topic.budget_text.trim()
                        ));
                        topic.budget_text = topic.state.budget.to_string();
                    }
                }
            }
            ui.label("triangles");
        });
        let mut budget = topic.state.budget.clamp(4, 10_000_000) as f64;
        if ui
            .add(
                egui::Slider::new(&mut budget, 4.0..=1e7)
                    .logarithmic(true)
                    .integer()
                    .text("budget (log scale)"),
            )
            .changed()
        {
            topic.state.budget = budget.round() as u64;
            topic.budget_text = topic.state.budget.to_string();
            replan = true;
        }
    });
    ui.horizontal(|ui| {
        ui.label("Fit:");
        replan |= ui
            .radio_value(&mut topic.state.fit, Fit::Under, "at most D")
            .changed();
        replan |= ui
            .radio_value(&mut topic.state.fit, Fit::Nearest, "nearest to D")
            .changed();
    });
    if replan {
        topic.state.shown_level = None;
        topic.replan();
        topic.viewport.request_frame();
    }
    if topic.answer_hidden {
        ui.label(HIDDEN);
    } else if let Ok(spec) = &topic.planned {
        let share = budget_share(spec, topic.state.budget);
        ui.label(format!("Chosen: {}", spec.label()));
        ui.add(egui::ProgressBar::new(share.min(1.0) as f32).text(format!(
            "{} of {} triangles ({:.1}% of the budget)",
            spec.triangle_count(),
            topic.state.budget,
            share * 100.0
        )));
    }

    ui.horizontal(|ui| {
        let enabled = topic.current_spec().is_some() && !topic.is_exporting();
        if ui
            .add_enabled(enabled, egui::Button::new("Export mesh\u{2026}"))
            .on_hover_text("Save the mesh on screen as .glb, .gltf or .obj")
            .clicked()
        {
            topic.start_export();
        }
        if topic.is_exporting() {
            ui.spinner();
        }
    });

    highlight::section(ui, highlight::SPHERE_STEP, |ui| {
        egui::CollapsingHeader::new("Step through")
            .default_open(true)
            .show(ui, |ui| step_ui(topic, ui))
    });
    egui::CollapsingHeader::new("Display")
        .default_open(true)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.label("Colour by:");
                ui.radio_value(&mut topic.state.coloring, Coloring::Plain, "nothing");
                ui.radio_value(&mut topic.state.coloring, Coloring::Area, "area");
                ui.radio_value(&mut topic.state.coloring, Coloring::Deviation, "distance");
            });
            if topic.state.coloring != Coloring::Plain {
                ui.horizontal(|ui| {
                    for (t, name) in [(0.0, "low"), (0.5, ""), (1.0, "high")] {
                        crate::widgets::swatch(ui, ramp(t));
                        if !name.is_empty() {
                            ui.label(RichText::new(name).small());
                        }
                    }
                });
            }
            ui.checkbox(
                &mut topic.state.reference_sphere,
                "True sphere as a faint reference",
            );
        });
    highlight::section(ui, highlight::SPHERE_MEASURES, |ui| {
        egui::CollapsingHeader::new("Measures of this mesh")
            .default_open(true)
            .show(ui, |ui| match &topic.shown {
                Some(_) if topic.answer_hidden => {
                    ui.label(HIDDEN);
                }
                Some(shown) => metrics_grid(ui, &shown.metrics),
                None => {
                    ui.label("No mesh yet.");
                }
            })
    });
}

fn step_ui(topic: &mut SphereTopic, ui: &mut egui::Ui) {
    let Some((shown, planned)) = topic.levels() else {
        ui.label("Step-through is for the split methods (tetrahedron, octahedron, icosahedron).");
        return;
    };
    ui.horizontal(|ui| {
        if ui.button("< Back").on_hover_text("Left arrow").clicked() {
            topic.step(false);
        }
        if topic.answer_hidden {
            ui.label(format!("level {shown}"));
        } else {
            ui.label(format!("level {shown} of {planned}"));
        }
        if ui.button("Next >").on_hover_text("Right arrow").clicked() {
            topic.step(true);
        }
    });
    if shown > 0 {
        ui.horizontal(|ui| {
            ui.label("Sub-step:");
            ui.radio_value(
                &mut topic.state.stage,
                Stage::Split,
                "1. split on the flat faces",
            );
        });
        ui.horizontal(|ui| {
            ui.label("");
            ui.radio_value(
                &mut topic.state.stage,
                Stage::Pushed,
                "2. push onto the sphere",
            );
        });
        ui.label(RichText::new("New vertices of this step are marked in orange.").small());
    }
}

pub fn metrics_grid(ui: &mut egui::Ui, m: &Metrics) {
    let yes_no = if m.closed_manifold { "yes" } else { "no" };
    crate::widgets::explained_grid(
        ui,
        "sphere metrics",
        &[
            (
                "Vertices V",
                m.vertices.to_string(),
                "V: the corners of the mesh; F/2 + 2 for a closed triangle mesh of genus 0",
            ),
            (
                "Edges E",
                m.edges.to_string(),
                "E: each shared by two triangles when closed, so E = 3F/2",
            ),
            (
                "Faces F",
                m.faces.to_string(),
                "F: the triangles; N0\u{b7}4^n for a platonic solid split n times, 2m(n \u{2212} 2) for a UV sphere",
            ),
            (
                "Euler characteristic",
                m.euler.to_string(),
                "V \u{2212} E + F: 2 for any closed surface without holes, as a sphere",
            ),
            (
                "Closed and manifold",
                yes_no.to_owned(),
                "Every edge between exactly two triangles, and every vertex's triangles one fan",
            ),
            (
                "Largest distance from sphere",
                format!("{:.6} r", m.max_deviation),
                "The farthest any point of the mesh lies from the true sphere, in radii (at a face's centre for these meshes)",
            ),
            (
                "Mean distance (area-weighted)",
                format!("{:.6} r", m.mean_deviation),
                "The mean distance of the mesh's surface from the true sphere, each triangle counted by its area, in radii",
            ),
            (
                "Surface area error",
                percent(m.area_error),
                "The mesh's area against the sphere's 4\u{3c0}r\u{b2}",
            ),
            (
                "Volume error",
                percent(m.volume_error),
                "The volume the mesh encloses against the sphere's (4/3)\u{3c0}r\u{b3}",
            ),
            (
                "Largest/smallest triangle area",
                format!("{:.4}", m.area_ratio),
                "How uneven the triangles are: 1 when all have the same area",
            ),
            (
                "Smallest angle",
                format!("{:.2}\u{b0}", m.min_angle_deg),
                "The sharpest corner of any triangle (60\u{b0} when all are equilateral; slivers near 0\u{b0})",
            ),
            (
                "Largest angle",
                format!("{:.2}\u{b0}", m.max_angle_deg),
                "The widest corner of any triangle",
            ),
        ],
    );
}

fn method_color(method: Method) -> Color32 {
    match method {
        Method::Split(Base::Tetrahedron) => Color32::from_rgb(230, 90, 90),
        Method::Split(Base::Octahedron) => Color32::from_rgb(240, 160, 60),
        Method::Split(Base::Icosahedron) => Color32::from_rgb(240, 220, 80),
        Method::Uv => Color32::from_rgb(120, 200, 120),
        Method::Geodesic(Base::Tetrahedron) => Color32::from_rgb(90, 200, 200),
        Method::Geodesic(Base::Octahedron) => Color32::from_rgb(90, 150, 240),
        Method::Geodesic(Base::Icosahedron) => Color32::from_rgb(160, 120, 240),
        Method::NormalizedCube => Color32::from_rgb(230, 120, 200),
        Method::SpherifiedCube => Color32::from_rgb(200, 200, 200),
    }
}

/// The comparison of every method: the table beside the chart, or
/// `stacked` one above the other (a phone's sheet).
pub fn comparison_ui(topic: &mut SphereTopic, ui: &mut egui::Ui, stacked: bool) {
    if topic.answer_hidden {
        ui.label(RichText::new("Every method at this budget").strong());
        ui.label(HIDDEN);
        return;
    }
    let budget = topic.state.budget;
    let fit = topic.state.fit;
    topic.comparison.refresh(budget, fit, ui.ctx());
    let heading = |ui: &mut egui::Ui, topic: &mut SphereTopic| {
        ui.label(RichText::new(format!("Every method at D = {budget}")).strong());
        egui::ComboBox::from_label("best by")
            .selected_text(criterion_title(topic.comparison.criterion))
            .show_ui(ui, |ui| {
                for c in Criterion::ALL {
                    ui.selectable_value(&mut topic.comparison.criterion, c, criterion_title(c));
                }
            });
    };
    if stacked {
        heading(ui, topic);
        table_ui(topic, ui);
        let size = egui::vec2(ui.available_width(), 220.0);
        ui.allocate_ui(size, |ui| chart_ui(topic, ui, false));
        return;
    }
    ui.horizontal(|ui| heading(ui, topic));
    ui.columns(2, |columns| {
        let [left, right] = columns else { return };
        table_ui(topic, left);
        chart_ui(topic, right, false);
    });
}

/// The table of every method's measures at the budget, scrolling.
fn table_ui(topic: &mut SphereTopic, ui: &mut egui::Ui) {
    let current = topic.current_spec();
    egui::ScrollArea::both()
        .id_salt("comparison table")
        .show(ui, |ui| match &topic.comparison.table {
            None => {
                ui.horizontal(|ui| {
                    ui.spinner();
                    ui.label("Measuring every method\u{2026}");
                });
            }
            Some(Err(error)) => {
                ui.colored_label(Color32::from_rgb(230, 120, 100), error);
            }
            Some(Ok(table)) => {
                egui::Grid::new("comparison grid")
                    .striped(true)
                    .num_columns(6)
                    .show(ui, |ui| {
                        for head in [
                            "method",
                            "triangles",
                            "max dist",
                            "mean dist",
                            "area ratio",
                            "min angle",
                        ] {
                            ui.label(RichText::new(head).strong());
                        }
                        ui.end_row();
                        for (i, (spec, m)) in table.rows.iter().enumerate() {
                            let best = table.best == Some(i);
                            ui.horizontal(|ui| {
                                crate::widgets::swatch(ui, method_color(spec.method()));
                                let mut name = RichText::new(spec.label());
                                if best {
                                    name = name.strong().color(Color32::from_rgb(120, 220, 120));
                                }
                                if Some(*spec) == current {
                                    name = name.underline();
                                }
                                let response = ui.label(name);
                                if best {
                                    response.on_hover_text(
                                        "best for this budget by the chosen measure",
                                    );
                                }
                            });
                            ui.label(m.faces.to_string());
                            ui.label(format!("{:.5}", m.max_deviation));
                            ui.label(format!("{:.5}", m.mean_deviation));
                            ui.label(format!("{:.2}", m.area_ratio));
                            ui.label(format!("{:.1}\u{b0}", m.min_angle_deg));
                            ui.end_row();
                        }
                    });
            }
        });
}

/// The chart of every method's largest distance against its triangles
/// (log-log), with the mesh on screen marked; `legend` names the curves
/// (the comparison table beside it gives their colours otherwise).
pub fn chart_ui(topic: &mut SphereTopic, ui: &mut egui::Ui, legend: bool) {
    let curves = topic.comparison.curves().to_vec();
    let marker = topic.shown.as_ref().map(|s| {
        [
            (s.metrics.faces as f64).log10(),
            s.metrics.max_deviation.max(1e-12).log10(),
        ]
    });
    let marker_colour = if ui.visuals().dark_mode {
        Color32::WHITE
    } else {
        Color32::BLACK
    };
    // A pinch (or Ctrl+wheel) zooms, a double tap or click fits it again.
    let mut plot = Plot::new("sphere error chart")
        .allow_scroll(false)
        .allow_zoom(true)
        .allow_drag(false)
        .x_axis_label("log10 triangles")
        .y_axis_label("log10 largest distance");
    if legend {
        plot = plot.legend(egui_plot::Legend::default().position(egui_plot::Corner::RightTop));
    }
    plot.show(ui, |plot| {
        for (method, points) in curves {
            plot.line(
                Line::new(method.id(), points)
                    .color(method_color(method))
                    .width(1.5),
            );
        }
        if let Some(marker) = marker {
            plot.points(
                Points::new("current mesh", vec![marker])
                    .radius(6.0)
                    .color(marker_colour),
            );
        }
    });
}
