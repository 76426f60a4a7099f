//! The stencil analysis panel: the local subdivision matrix's spectrum, Reif's
//! conditions in plain words, the characteristic map and a parameter sweep,
//! updated as the weights change.

use egui::{Color32, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoints, Points, VLine};
use gfxlab_core::subdivision::analysis::{
    CurvatureByLevel, LEVELS, StencilAnalysis, StencilPart, SweepParameter, SweepSample, Trend,
    WeightSlot, analyse_matrix, by_level, local_matrix, sweep,
};
use gfxlab_core::subdivision::{Params, Preset};

use super::SubdivisionTopic;
use super::stencil::Slot;
use crate::state::subdivision::{Part, SweepChoice};

/// Samples in a sweep (each one is a full spectrum).
const SWEEP_SAMPLES: usize = 33;

/// Cached results: recomputed only when their inputs change.
#[derive(Default)]
pub struct SpectrumCache {
    key: Option<(usize, Params)>,
    analysis: Option<Result<StencilAnalysis, String>>,
    /// The ring's Gaussian curvature level by level, for the same key.
    levels: Option<Result<CurvatureByLevel, String>>,
    sweep_key: Option<(usize, Params, SweepParameter, (u64, u64))>,
    sweep: Option<Result<Vec<SweepSample>, String>>,
}

impl SpectrumCache {
    /// The analysis of `valence` under `params` (cached).
    pub fn analysis(
        &mut self,
        valence: usize,
        params: &Params,
    ) -> &Result<StencilAnalysis, String> {
        let key = (valence, params.clone());
        if self.key.as_ref() != Some(&key) || self.analysis.is_none() {
            // One local matrix for both.
            let m = local_matrix(valence, params).map_err(|e| e.to_string());
            self.analysis = Some(
                m.clone()
                    .and_then(|m| analyse_matrix(&m, params).map_err(|e| e.to_string())),
            );
            self.levels = Some(m.and_then(|m| by_level(&m, LEVELS).map_err(|e| e.to_string())));
            self.key = Some(key);
        }
        self.analysis
            .get_or_insert_with(|| Err("not computed".to_owned()))
    }

    /// The ring's curvature by level for the last [`analysis`](Self::analysis).
    pub fn levels(&self) -> Option<&Result<CurvatureByLevel, String>> {
        self.levels.as_ref()
    }
}

fn part_of(part: Part) -> StencilPart {
    match part {
        Part::Straight => StencilPart::Straight,
        Part::Diagonal => StencilPart::Diagonal,
    }
}

fn slot_of(slot: Slot) -> WeightSlot {
    match slot {
        Slot::Centre => WeightSlot::Centre,
        Slot::Q(i) => WeightSlot::Q(i),
        Slot::R(i) => WeightSlot::R(i),
    }
}

/// The sweep parameter and its range for the current settings.
fn sweep_setup(topic: &SubdivisionTopic, valence: usize) -> Option<(SweepParameter, f64, f64)> {
    let params = topic.params();
    match topic.state.sweep {
        SweepChoice::Omega => Some((SweepParameter::KobbeltOmega, 0.0, 4.0)),
        SweepChoice::ExamFar => (valence >= 5).then_some((SweepParameter::ExamFarWeight, 0.0, 2.0)),
        SweepChoice::Tension => Some((SweepParameter::Tension, 0.0, 0.25)),
        SweepChoice::Selected => {
            let slot = topic.editor.selected?;
            let parameter = SweepParameter::Weight {
                valence,
                part: part_of(topic.state.editor_part),
                slot: slot_of(slot),
            };
            let current = parameter.current(&params, valence).unwrap_or(0.0);
            Some((parameter, current - 1.0, current + 1.0))
        }
    }
}

/// The analysis at the valence the editor shows, with that valence and the
/// rules it was made from; `None` when it could not be made, said in `ui`.
fn editor_analysis(
    topic: &mut SubdivisionTopic,
    ui: &mut egui::Ui,
) -> Option<(usize, Params, StencilAnalysis)> {
    let valence = topic.state.editor_valence.max(3);
    let params = topic.params();
    match topic.spectrum.analysis(valence, &params) {
        Ok(a) => {
            let analysis = a.clone();
            Some((valence, params, analysis))
        }
        Err(e) => {
            ui.colored_label(ui.visuals().error_fg_color, e.clone());
            None
        }
    }
}

/// The panel for the valence the editor shows.
pub fn spectrum_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui) {
    let Some((valence, params, analysis)) = editor_analysis(topic, ui) else {
        return;
    };
    let good = Color32::from_rgb(90, 200, 120);
    let bad = ui.visuals().warn_fg_color;
    ui.label(
        RichText::new(analysis.verdict.to_string())
            .strong()
            .color(if analysis.c1() { good } else { bad }),
    );
    ui.label(format!(
        "Local subdivision matrix S: {0} \u{d7} {0} ({1} rings around the vertex, {2}).",
        analysis.size,
        analysis.rings,
        analysis.scheme.title()
    ))
    .on_hover_text(
        "S maps the points of the rings around the vertex to the same rings one level \
         finer: subdividing near the vertex is multiplying by S again and again, so its \
         eigenvalues decide how the surface looks there in the limit.",
    );
    let c = analysis.verdict.conditions();
    let e = &analysis.verdict.explanations();
    egui::Grid::new("spectrum conditions")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            for (name, holds, text) in [
                (
                    "Affine: eigenvalue 1, constant eigenvector",
                    c.affine,
                    &e.affine,
                ),
                (
                    "\u{3bb}1 = \u{3bb}2, real",
                    c.subdominant_real_double,
                    &e.subdominant_real_double,
                ),
                ("\u{3bb}1 > |\u{3bb}3|", c.dominant_gap, &e.dominant_gap),
                (
                    "Characteristic map regular",
                    c.characteristic_map_regular,
                    &e.characteristic_map_regular,
                ),
            ] {
                ui.label(
                    RichText::new(if holds { "holds" } else { "fails" })
                        .color(if holds { good } else { bad })
                        .strong(),
                );
                ui.vertical(|ui| {
                    ui.label(RichText::new(name).strong());
                    ui.label(text.as_str());
                });
                ui.end_row();
            }
        });
    let sub = &analysis.subdominant;
    ui.label(format!(
        "\u{3bb}1 = {:.6}, \u{3bb}2 = {:.6}, |\u{3bb}3| = {:.6}",
        sub.lambda1.re, sub.lambda2.re, sub.lambda3.modulus
    ))
    .on_hover_text(SUBDOMINANT);
    curvature_ui(ui, &analysis, good, bad);
    match topic.spectrum.levels() {
        Some(Ok(levels)) => levels_ui(ui, &analysis, levels, bad),
        Some(Err(e)) => {
            ui.colored_label(ui.visuals().error_fg_color, e.clone());
        }
        None => {}
    }
    ui.add_space(4.0);
    ui.columns(2, |columns| {
        let [left, right] = columns else { return };
        left.strong("Eigenvalues in the complex plane");
        spectrum_plot(left, &analysis, 200.0);
        right.strong("Characteristic map, levels 0\u{2013}2");
        map_plot(right, &analysis);
    });
    moduli_ui(ui, &analysis);
    ui.add_space(4.0);
    sweep_ui(topic, ui, valence, &params);
}

/// The curvature verdict: μ against λ², with what each means on hover.
fn curvature_ui(ui: &mut egui::Ui, a: &StencilAnalysis, good: Color32, bad: Color32) {
    use gfxlab_core::subdivision::analysis::CurvatureVerdict;
    let c = &a.curvature;
    let colour = match c.verdict {
        CurvatureVerdict::Bounded => good,
        CurvatureVerdict::Unbounded | CurvatureVerdict::Zero => bad,
    };
    ui.horizontal_wrapped(|ui| {
        ui.label(
            RichText::new(format!("Curvature {}", c.verdict.id()))
                .strong()
                .color(colour),
        )
        .on_hover_text(CURVATURE);
        ui.label(format!(
            "\u{3bc} = {:.6}, \u{3bb}\u{b2} = {:.6}, \u{3bc}/\u{3bb}\u{b2} = {:.4}",
            c.mu, c.lambda_squared, c.ratio
        ))
        .on_hover_text(MU);
    });
    ui.label(c.verdict.sentence());
}

/// The geometric evidence: the ring's Gaussian curvature against the level,
/// its largest |K| as a line and its range as bars, and whether its trend
/// is what the verdict says.
fn levels_ui(ui: &mut egui::Ui, a: &StencilAnalysis, levels: &CurvatureByLevel, bad: Color32) {
    let agrees = levels.trend.agrees_with(a.curvature.verdict);
    ui.horizontal_wrapped(|ui| {
        ui.strong("Gaussian curvature around the vertex, levels 1\u{2013}6:")
            .on_hover_text(RING_CURVATURE);
        let trend = match levels.trend {
            Trend::Grows => "grows",
            Trend::Settles => "settles",
            Trend::Fades => "fades",
        };
        ui.label(
            RichText::new(format!(
                "{trend} (\u{d7}{:.3} a level over levels 3\u{2013}6), {}",
                levels.last_ratio,
                if agrees {
                    "as the verdict says"
                } else {
                    "not yet what the verdict says"
                }
            ))
            .color(if agrees {
                ui.visuals().text_color()
            } else {
                bad
            }),
        );
    });
    let largest: PlotPoints = levels
        .levels
        .iter()
        .map(|l| [f64::from(l.level), l.max_abs])
        .collect();
    let range = Color32::from_rgb(120, 170, 255);
    let plot = Plot::new("ring curvature by level")
        .height(120.0)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .include_x(0.5)
        .include_x(f64::from(LEVELS) + 0.5)
        .include_y(0.0)
        .x_axis_label("level")
        .y_axis_label("K")
        .legend(Legend::default().position(egui_plot::Corner::LeftBottom))
        .show(ui, |plot| {
            for l in &levels.levels {
                let x = f64::from(l.level);
                plot.line(
                    Line::new("range of K", PlotPoints::from(vec![[x, l.min], [x, l.max]]))
                        .color(range)
                        .width(4.0),
                );
            }
            plot.line(
                Line::new("largest |K|", largest)
                    .color(Color32::from_rgb(255, 170, 60))
                    .width(2.0),
            );
        });
    for l in &levels.levels {
        crate::widgets::accessible_part(
            ui,
            plot.response.id.with(l.level),
            egui::accesskit::Role::ListItem,
            &format!(
                "level {}: largest |K| {:.4}, K from {:.4} to {:.4}",
                l.level, l.max_abs, l.min, l.max
            ),
            plot.response.rect,
        );
    }
}

/// What the ring-curvature plot shows.
const RING_CURVATURE: &str = "The net around the vertex starts on the quadric \
    y = 0.3x\u{b2} + 0.2z\u{b2} (Gaussian curvature 0.24 at the vertex) and is subdivided \
    level by level with these rules. At each level the Gaussian curvature of the net is \
    estimated at the vertices of the first ring around the vertex (angle defect over a \
    quarter of the area of the quads there). It grows when \u{3bc} > \u{3bb}\u{b2}, \
    settles when \u{3bc} = \u{3bb}\u{b2} and fades when \u{3bc} < \u{3bb}\u{b2}; \
    the trend is judged on the larger of the largest |K| and the range's width, \
    settled within 2 % a level.";

/// What the curvature verdicts mean.
const CURVATURE: &str = "How the surface bends near the vertex (Peters & Reif, Subdivision \
    Surfaces, 2008, ch. 7). Each level shrinks the tangent part of the surface by \u{3bb} and \
    the next part by \u{3bc}, so its curvature changes by \u{3bc}/\u{3bb}\u{b2} a level. \
    unbounded: \u{3bc} > \u{3bb}\u{b2}, it grows without limit towards the vertex. bounded: \
    \u{3bc} = \u{3bb}\u{b2} (within 1e-6), as at a regular vertex. zero: \u{3bc} < \
    \u{3bb}\u{b2}, every surface is flat at the vertex.";

/// What μ and λ² are.
const MU: &str = "\u{3bc}: the largest |eigenvalue| of S after 1 and the subdominant pair \
    (here |\u{3bb}3|). \u{3bb}\u{b2}: the subdominant eigenvalue squared. Bounded curvature \
    needs \u{3bc} = \u{3bb}\u{b2}, with \u{3bc}'s eigenvectors the quadratics of the \
    characteristic map (rotational modes 0, 2 and n \u{2212} 2).";

/// What the subdominant eigenvalues are.
const SUBDOMINANT: &str = "The eigenvalues of S by size: \u{3bb}0 = 1 (affine rules), then \
    \u{3bb}1 and \u{3bb}2, the subdominant pair, which set the tangent plane, then |\u{3bb}3|, \
    the largest of the rest. For a C1 surface \u{3bb}1 = \u{3bb}2 must be real and larger \
    than |\u{3bb}3|.";

/// The eigenvalues of the local subdivision matrix at the editor's valence
/// as a figure: a title with the subdominant pair, then the plane filling
/// the rest.
pub fn eigenvalues_figure_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui) {
    let Some((valence, _, analysis)) = editor_analysis(topic, ui) else {
        return;
    };
    let sub = &analysis.subdominant;
    ui.strong(format!(
        "Eigenvalues of S at valence {valence}, {}: \u{3bb}1 = {:.6}, \u{3bb}2 = {:.6}, |\u{3bb}3| = {:.6}",
        analysis.scheme.title(),
        sub.lambda1.re,
        sub.lambda2.re,
        sub.lambda3.modulus
    ));
    let height = ui.available_height().max(16.0);
    spectrum_plot(ui, &analysis, height);
}

fn spectrum_plot(ui: &mut egui::Ui, a: &StencilAnalysis, height: f32) {
    let circle: PlotPoints = (0..=96)
        .map(|i| {
            let t = std::f64::consts::TAU * f64::from(i) / 96.0;
            [t.cos(), t.sin()]
        })
        .collect();
    let all: Vec<[f64; 2]> = a
        .spectrum
        .eigenvalues
        .iter()
        .map(|e| [e.re, e.im])
        .collect();
    let sub = vec![
        [a.subdominant.lambda1.re, a.subdominant.lambda1.im],
        [a.subdominant.lambda2.re, a.subdominant.lambda2.im],
    ];
    let plane = Plot::new("spectrum plane")
        .height(height)
        .data_aspect(1.0)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .legend(Legend::default().position(egui_plot::Corner::LeftBottom))
        .show(ui, |plot| {
            plot.line(Line::new("|z| = 1", circle).color(Color32::from_gray(120)));
            plot.points(
                Points::new("eigenvalues", all)
                    .radius(2.5)
                    .color(Color32::from_rgb(120, 170, 255)),
            );
            plot.points(
                Points::new("\u{3bb}1, \u{3bb}2", sub)
                    .radius(5.0)
                    .color(Color32::from_rgb(255, 170, 60)),
            );
        });
    // The subdominant pair as nodes for screen readers.
    let complex = |z: &gfxlab_core::subdivision::analysis::Eigenvalue| {
        if z.im.abs() < 1e-12 {
            format!("{:.6}", z.re)
        } else {
            format!(
                "{:.6} {} {:.6}i",
                z.re,
                if z.im < 0.0 { '\u{2212}' } else { '+' },
                z.im.abs()
            )
        }
    };
    for (name, z) in [
        ("\u{3bb}1", &a.subdominant.lambda1),
        ("\u{3bb}2", &a.subdominant.lambda2),
    ] {
        crate::widgets::accessible_part(
            ui,
            plane.response.id.with(name),
            egui::accesskit::Role::ListItem,
            &format!("eigenvalue {name} = {}", complex(z)),
            plane.response.rect,
        );
    }
}

fn map_plot(ui: &mut egui::Ui, a: &StencilAnalysis) {
    let map = &a.characteristic_map;
    let colors = [
        Color32::from_rgb(255, 170, 60),
        Color32::from_rgb(120, 170, 255),
        Color32::from_rgb(140, 220, 140),
    ];
    Plot::new("characteristic map")
        .height(200.0)
        .data_aspect(1.0)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .show(ui, |plot| {
            for (level, color) in (0..3u32).zip(colors) {
                let points = map.level(level);
                for (k, quad) in map.quads.iter().enumerate() {
                    let ring: Vec<[f64; 2]> = quad
                        .iter()
                        .chain(quad.first())
                        .filter_map(|&i| points.get(i).copied())
                        .collect();
                    let folded = map.check.folded_quads.contains(&k);
                    plot.line(
                        Line::new(format!("level {level}"), PlotPoints::from(ring))
                            .color(if folded { Color32::RED } else { color })
                            .width(if level == 0 { 1.5 } else { 1.0 }),
                    );
                }
            }
        });
}

fn moduli_ui(ui: &mut egui::Ui, a: &StencilAnalysis) {
    egui::CollapsingHeader::new("Eigenvalues by modulus")
        .id_salt("spectrum moduli")
        .default_open(false)
        .show(ui, |ui| {
            egui::Grid::new("spectrum moduli grid")
                .num_columns(3)
                .striped(true)
                .show(ui, |ui| {
                    ui.strong("|\u{3bb}|");
                    ui.strong("\u{3bb}");
                    ui.strong("times");
                    ui.end_row();
                    for g in a.spectrum.groups.iter().take(16) {
                        ui.label(format!("{:.6}", g.modulus));
                        ui.label(if g.im.abs() < 1e-12 {
                            format!("{:.6}", g.re)
                        } else {
                            format!("{:.5} \u{b1} {:.5}i", g.re, g.im.abs())
                        });
                        ui.label(g.multiplicity.to_string());
                        ui.end_row();
                    }
                });
        });
}

fn sweep_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui, valence: usize, params: &Params) {
    ui.horizontal(|ui| {
        ui.strong("Sweep:");
        for choice in SweepChoice::ALL {
            ui.selectable_value(&mut topic.state.sweep, choice, choice.title());
        }
    });
    let Some((parameter, lo, hi)) = sweep_setup(topic, valence) else {
        ui.label(match topic.state.sweep {
            SweepChoice::ExamFar => "The exam's far-neighbour share exists from valence 5 on.",
            _ => "Click a weight in the ring diagram to sweep it.",
        });
        return;
    };
    let key = (
        valence,
        params.clone(),
        parameter,
        (lo.to_bits(), hi.to_bits()),
    );
    let dragging = ui.input(|i| i.pointer.any_down());
    let cache = &mut topic.spectrum;
    // Each sample is a full spectrum: recompute when the inputs settle.
    if cache.sweep_key.as_ref() != Some(&key) && !dragging {
        cache.sweep = Some(
            sweep(valence, params, parameter, lo..=hi, SWEEP_SAMPLES).map_err(|e| e.to_string()),
        );
        cache.sweep_key = Some(key);
    }
    let samples = match &cache.sweep {
        Some(Ok(s)) => s.clone(),
        Some(Err(e)) => {
            ui.colored_label(ui.visuals().error_fg_color, e);
            return;
        }
        None => return,
    };
    let line = |f: fn(&SweepSample) -> f64| -> PlotPoints {
        samples.iter().map(|s| [s.value, f(s)]).collect()
    };
    let current = parameter.current(params, valence);
    ui.label(format!(
        "\u{3bb}1, \u{3bb}2 and |\u{3bb}3| against {}",
        parameter.title()
    ));
    Plot::new("spectrum sweep")
        .height(180.0)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .legend(Legend::default().position(egui_plot::Corner::RightTop))
        .x_axis_label(parameter.title())
        .show(ui, |plot| {
            plot.line(
                Line::new("\u{3bb}1", line(|s| s.lambda1[0]))
                    .color(Color32::from_rgb(255, 170, 60))
                    .width(2.0),
            );
            plot.line(
                Line::new("\u{3bb}2", line(|s| s.lambda2[0]))
                    .color(Color32::from_rgb(120, 170, 255)),
            );
            plot.line(
                Line::new("|\u{3bb}3|", line(|s| s.lambda3_modulus))
                    .color(Color32::from_rgb(140, 220, 140)),
            );
            if let Some(x) = current {
                plot.vline(
                    VLine::new("current", x)
                        .color(Color32::from_gray(200))
                        .style(egui_plot::LineStyle::dashed_loose()),
                );
            }
        });
    if let (SweepChoice::Omega, false) = (
        topic.state.sweep,
        matches!(params.rules.base, Preset::Kobbelt { .. }),
    ) {
        ui.label("(The sweep uses the Kobbelt preset; the current rules are not Kobbelt's.)");
    }
}
