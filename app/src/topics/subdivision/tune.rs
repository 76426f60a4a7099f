//! The stencil editor's Tune tab: core's tuner run on a worker (slices of
//! a frame in the browser), its progress live, the result one undoable edit.

use std::sync::{Arc, Mutex, PoisonError};

use egui::{Color32, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoints};
use gfxlab_core::subdivision::analysis::tune::{
    Progress, Step, Symmetry, Target, Tuned, Tuner, Tuning,
};
use gfxlab_core::subdivision::{Preset, RuleSet, Scheme, StencilAnalysis};

use super::SubdivisionTopic;
use crate::worker::LatestWorker;

/// Nelder–Mead iterations between two looks at the worker's checkpoint:
/// about 5 ms at valence 8, so the browser's 8 ms slices stay short.
const SLICE: u64 = 8;

/// Which target the tab aims at (λ's value is kept beside it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TargetChoice {
    Regular,
    BoundedCurvature,
    Lambda,
    CurvatureVariation,
}

impl TargetChoice {
    /// The choice that shows `target`.
    pub fn of(target: Target) -> TargetChoice {
        match target {
            Target::Regular => TargetChoice::Regular,
            Target::BoundedCurvature => TargetChoice::BoundedCurvature,
            Target::Lambda(_) => TargetChoice::Lambda,
            Target::CurvatureVariation => TargetChoice::CurvatureVariation,
        }
    }
}

/// Where the weights start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StartChoice {
    /// The rules in use now (custom ones included).
    Current,
    /// A preset's weights.
    Preset(Preset),
}

/// What the worker shares while it runs: where λ and μ have been (one
/// point a slice) and the last slice's progress. Only the last keeps its
/// rules: a frame copies the points, never a rule set a slice.
#[derive(Default)]
struct Live {
    lambda: Vec<[f64; 2]>,
    mu: Vec<[f64; 2]>,
    last: Option<Progress>,
}

impl Live {
    fn push(&mut self, progress: Progress) {
        self.lambda.push(progress.lambda);
        self.mu.push([progress.mu, 0.0]);
        self.last = Some(progress);
    }

    fn clear(&mut self) {
        self.lambda.clear();
        self.mu.clear();
        self.last = None;
    }
}

/// A tune finished, with what it started from.
pub struct Finished {
    pub tuned: Tuned,
    pub target: Target,
    /// The preset the start's rules were, if they were one (a start from
    /// the current weights included): what the A/B view can show.
    pub start_preset: Option<Preset>,
}

/// The tab's state (presentation only: not saved, not in links).
pub struct TuneJob {
    worker: LatestWorker<Tuning, Result<Tuned, String>>,
    live: Arc<Mutex<Live>>,
    /// The running tune's target, and the preset its start's rules were.
    running: Option<(Target, Option<Preset>)>,
    pub finished: Option<Finished>,
    pub error: Option<String>,
    pub target: TargetChoice,
    pub lambda: f64,
    pub start: StartChoice,
}

impl Default for TuneJob {
    fn default() -> Self {
        let live = Arc::new(Mutex::new(Live::default()));
        let shared = Arc::clone(&live);
        TuneJob {
            worker: LatestWorker::new("stencil tuner", move |tuning: Tuning, checkpoint| {
                let live = Arc::clone(&shared);
                async move {
                    let mut tuner = Tuner::new(&tuning).map_err(|e| e.to_string())?;
                    loop {
                        match tuner.step(SLICE).map_err(|e| e.to_string())? {
                            Step::Done(tuned) => return Ok(*tuned),
                            Step::Running(progress) => {
                                live.lock()
                                    .unwrap_or_else(PoisonError::into_inner)
                                    .push(progress);
                                if checkpoint.pause().await {
                                    return Err("cancelled".to_owned());
                                }
                            }
                        }
                    }
                }
            }),
            live,
            running: None,
            finished: None,
            error: None,
            target: TargetChoice::Regular,
            lambda: 0.5,
            start: StartChoice::Current,
        }
    }
}

impl TuneJob {
    /// The target chosen in the tab.
    pub fn chosen_target(&self) -> Target {
        match self.target {
            TargetChoice::Regular => Target::Regular,
            TargetChoice::BoundedCurvature => Target::BoundedCurvature,
            TargetChoice::Lambda => Target::Lambda(self.lambda),
            TargetChoice::CurvatureVariation => Target::CurvatureVariation,
        }
    }

    /// True while a tune runs.
    pub fn is_running(&self) -> bool {
        self.running.is_some()
    }

    /// The running tune's last progress, and the way λ and μ went.
    fn path(&self) -> (Option<Progress>, Vec<[f64; 2]>, Vec<[f64; 2]>) {
        let live = self.live.lock().unwrap_or_else(PoisonError::into_inner);
        (live.last.clone(), live.lambda.clone(), live.mu.clone())
    }

    /// The running tune's iterations so far.
    fn iteration(&self) -> u64 {
        let live = self.live.lock().unwrap_or_else(PoisonError::into_inner);
        live.last.as_ref().map_or(0, |p| p.iteration)
    }

    fn cancel(&mut self) {
        self.worker.cancel();
        self.running = None;
    }
}

impl SubdivisionTopic {
    /// Starts a tune at the editor's valence with `target`, from the
    /// tab's start; the result is applied when it comes.
    pub fn start_tune(&mut self, ctx: &egui::Context, target: Target) {
        let valence = self.state.editor_valence.max(3);
        let mut start = self.params();
        if let StartChoice::Preset(preset) = self.tune.start {
            start.rules = RuleSet::preset(preset);
        }
        let tuning = Tuning {
            valence,
            start,
            target,
            symmetry: if self.state.mirror {
                Symmetry::Mirror
            } else {
                Symmetry::Free
            },
        };
        self.tune
            .live
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clear();
        self.tune.error = None;
        let start_preset = tuning
            .start
            .rules
            .is_preset()
            .then_some(tuning.start.rules.base);
        match self.tune.worker.submit(tuning, Some(ctx)) {
            Ok(()) => {
                self.tune.running = Some((target, start_preset));
            }
            Err(e) => self.tune.error = Some(e),
        }
    }

    /// Takes a finished tune: its rules become the topic's in one undoable
    /// edit.
    pub fn poll_tune(&mut self, ctx: &egui::Context) {
        let Some((target, start_preset)) = self.tune.running else {
            return;
        };
        match self.tune.worker.poll() {
            None => ctx.request_repaint_after(std::time::Duration::from_millis(50)),
            Some(result) => {
                self.tune.running = None;
                match result.and_then(|r| r) {
                    Ok(tuned) => {
                        let rules = tuned.params.rules.clone();
                        self.edit(|p| p.rules = rules);
                        self.tune.finished = Some(Finished {
                            tuned,
                            target,
                            start_preset,
                        });
                    }
                    Err(e) => self.tune.error = Some(format!("The tune stopped: {e}.")),
                }
            }
        }
    }

    /// The rule at valence `v` with the best weights so far, while a tune
    /// runs (the editor draws it, so the nodes move as the tune goes).
    pub fn tune_preview(&self, v: usize) -> Option<gfxlab_core::subdivision::ValenceRule> {
        self.tune.running?;
        let live = self
            .tune
            .live
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        live.last.as_ref().map(|p| p.rules.rule(v))
    }

    /// True while the Tune tab's tune runs.
    pub fn is_tuning(&self) -> bool {
        self.tune.is_running()
    }

    /// What the tuner is doing, for figures that wait for it.
    pub fn tune_busy(&self) -> Option<String> {
        self.tune.running.map(|(target, _)| {
            let iteration = self.tune.iteration();
            format!("tuning towards {} (iteration {iteration})", target.id())
        })
    }
}

/// The Tune tab.
pub fn tune_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui) {
    let v = topic.state.editor_valence.max(3);
    let what = match topic.state.params.scheme {
        Scheme::Interpolating => "the straight and diagonal stencils",
        Scheme::CatmullClark => "Catmull–Clark's vertex rule",
    };
    ui.label(format!(
        "Finds {what} at valence {v} by optimisation (Nelder–Mead) against a target for \
         the spectrum, keeping the weights affine{} and the surface C1.",
        if topic.state.mirror {
            " and mirror-symmetric"
        } else {
            ""
        }
    ));
    let running = topic.tune.is_running();
    ui.add_enabled_ui(!running, |ui| {
        ui.horizontal_wrapped(|ui| {
            ui.label("Target:");
            let t = &mut topic.tune.target;
            ui.selectable_value(t, TargetChoice::Regular, "Regular spectrum")
                .on_hover_text(
                    "\u{3bb} = \u{bd} double and every other eigenvalue but 1 at most \u{bc} in \
                     modulus: the spectrum of a regular vertex.",
                );
            ui.selectable_value(t, TargetChoice::BoundedCurvature, "Bounded curvature")
                .on_hover_text(
                    "\u{3bc} = \u{3bb}\u{b2}: the quadratic modes 0, 2 and n \u{2212} 2 meet \
                     \u{3bb}\u{b2}, the others stay at or below it.",
                );
            ui.selectable_value(t, TargetChoice::Lambda, "\u{3bb} =")
                .on_hover_text("A chosen subdominant eigenvalue, double.");
            ui.add(
                egui::DragValue::new(&mut topic.tune.lambda)
                    .range(0.05..=0.95)
                    .speed(0.001)
                    .max_decimals(4),
            )
            .on_hover_text("The subdominant eigenvalue to aim at (0 < \u{3bb} < 1).");
            ui.selectable_value(
                &mut topic.tune.target,
                TargetChoice::CurvatureVariation,
                "Even curvature",
            )
            .on_hover_text(
                "The least spread of the Gaussian curvature around the vertex over levels \
                     1\u{2013}6 of the plot in the Spectrum tab (after Augsd\u{f6}rfer, Dodgson & \
                     Sabin 2006), C1 kept: reached when the search settles on a minimum, which \
                     depends on the start.",
            );
        });
        ui.horizontal_wrapped(|ui| {
            ui.label("Start from:");
            let s = &mut topic.tune.start;
            ui.selectable_value(s, StartChoice::Current, "Current weights");
            for preset in Preset::ALL {
                ui.selectable_value(s, StartChoice::Preset(preset), preset.title());
            }
        });
    });
    ui.horizontal(|ui| {
        if running {
            ui.spinner();
            if ui.button("Cancel").clicked() {
                topic.tune.cancel();
            }
        } else if ui
            .button("Tune the weights")
            .on_hover_text("Start the tune; the result replaces the weights (Ctrl+Z undoes it).")
            .clicked()
        {
            let target = topic.tune.chosen_target();
            topic.start_tune(ui.ctx(), target);
        }
    });
    if let Some(error) = &topic.tune.error {
        ui.colored_label(ui.visuals().warn_fg_color, error.as_str());
    }
    if running {
        let (last, lambda, mu) = topic.tune.path();
        if let Some(p) = last {
            ui.label(format!(
                "Iteration {} \u{b7} objective {:.3e} \u{b7} \u{3bb} = {:.6} \u{b7} \u{3bc} = {:.6}",
                p.iteration, p.objective, p.lambda[0], p.mu
            ));
        }
        path_plot(ui, lambda, mu);
        return;
    }
    finished_ui(topic, ui);
}

/// The way λ and μ went during the tune, in the eigenvalue plane.
fn path_plot(ui: &mut egui::Ui, lambda: Vec<[f64; 2]>, mu: Vec<[f64; 2]>) {
    let (lambda, mu) = (PlotPoints::from(lambda), PlotPoints::from(mu));
    Plot::new("tune path")
        .height(140.0)
        .data_aspect(1.0)
        .legend(Legend::default())
        .allow_drag(false)
        .allow_scroll(false)
        .show(ui, |plot| {
            plot.line(Line::new("\u{3bb}1", lambda).color(Color32::from_rgb(240, 160, 60)));
            plot.line(Line::new("\u{3bc}", mu).color(Color32::from_rgb(110, 160, 240)));
        });
}

/// The rows of the result's table: what, and its value for `a`.
fn rows(a: &StencilAnalysis) -> [(&'static str, String); 5] {
    [
        ("\u{3bb}1", format!("{:.9}", a.subdominant.lambda1.re)),
        ("\u{3bc}", format!("{:.9}", a.curvature.mu)),
        (
            "\u{3bb}\u{b2}",
            format!("{:.9}", a.curvature.lambda_squared),
        ),
        ("curvature", a.curvature.verdict.id().to_owned()),
        ("C1", if a.c1() { "holds" } else { "fails" }.to_owned()),
    ]
}

fn finished_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui) {
    let Some(done) = &topic.tune.finished else {
        return;
    };
    let t = &done.tuned;
    let a = &t.analysis;
    let good = Color32::from_rgb(90, 200, 120);
    let bad = ui.visuals().warn_fg_color;
    ui.label(
        RichText::new(if t.reached {
            format!("Target {} reached", done.target.id())
        } else {
            format!("Target {} not reached", done.target.id())
        })
        .strong()
        .color(if t.reached { good } else { bad }),
    );
    egui::Grid::new("tune result")
        .num_columns(3)
        .show(ui, |ui| {
            ui.label("");
            ui.strong("start");
            ui.strong("tuned");
            ui.end_row();
            let (start, tuned) = (rows(&t.start), rows(a));
            for ((name, before), (_, after)) in start.into_iter().zip(tuned) {
                ui.label(name);
                ui.label(before);
                ui.label(after);
                ui.end_row();
            }
        });
    ui.label(format!(
        "{} iterations, {} analyses, objective {:.3e}.",
        t.iterations, t.evaluations, t.objective
    ));
    for miss in &t.misses {
        let why = if miss.unmoved {
            "the free weights cannot move it"
        } else {
            "the best the optimiser found"
        };
        ui.colored_label(
            bad,
            format!("Missed: {} (off by {:.3e}; {why}).", miss.what, miss.by),
        );
    }
    // The A/B view shows presets: a start from custom weights has none.
    let compare = done
        .start_preset
        .filter(|_| topic.state.params.scheme == Scheme::Interpolating);
    ui.horizontal_wrapped(|ui| {
        if let Some(preset) = compare
            && ui
                .button(format!("Compare with {}", preset.title()))
                .on_hover_text("Show the start beside the tuned surface (A/B view).")
                .clicked()
        {
            topic.state.compare = Some(crate::state::subdivision::Compare::Preset(preset));
        }
        if ui.button("Save rules\u{2026}").clicked() {
            topic.start_save_rules();
        }
    });
}
