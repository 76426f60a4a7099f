//! The tuner: extraordinary-vertex weights found by optimisation against
//! the eigenvalue targets of the literature.
//!
//! Barthe & Kobbelt ("Subdivision scheme tuning around extraordinary
//! vertices", CAGD 2004) and Augsdörfer, Dodgson & Sabin (Eurographics 2006)
//! choose a scheme's free weights at one valence by minimising the distance
//! of its local subdivision matrix's spectrum from a target. Here:
//!
//! * **Free weights** ([`FreeWeights`]): for the interpolating scheme the
//!   two stencils the stencil editor edits at that valence (straight on and,
//!   when the tensor-product face rule uses it, diagonal), each kept affine
//!   (the weight on `p` is `1 −` the rest) and, by default, mirror-symmetric
//!   like the editor. The exam's, Kobbelt's and Li–Ma–Bao's rules are
//!   points of this space. For Catmull–Clark the vertex rule
//!   `α p + β Σ q_i + γ Σ r_i` with `α + nβ + nγ = 1` (the face and edge
//!   rules have no free weight).
//! * **Targets** ([`Target`]): `regular` (`λ = ½` double, every other
//!   eigenvalue but 1 of modulus at most `¼`: the regular 4-point
//!   spectrum), `bounded-curvature` (`μ = λ²`,
//!   [`curvature`](super::Curvature)), `lambda=X` (`λ = X` double),
//!   `curvature-variation` (the least spread of the Gaussian curvature of
//!   the net around the vertex over its first levels,
//!   [`variation`](super::variation), after Augsdörfer, Dodgson & Sabin).
//!   C1 by Reif's conditions is a constraint of all of them: a result that
//!   breaks it is never reported as reached.
//! * **The optimiser**: argmin's Nelder–Mead (eigenvalues are not smooth
//!   functions of the weights where they cross, and there are at most a few
//!   dozen weights), in two phases. First mode by mode: a weight pattern
//!   `cos(2πk(i − c)/n)` about a stencil's mirror `c` has Fourier parts
//!   `±k` only, so it moves the block of rotational mode `k` and no other;
//!   each mode's terms are searched over its (at most four) patterns,
//!   evaluating that block's eigenvalues alone, mode 1 (the subdominant
//!   pair) first. The phase's weights are kept only if the whole objective
//!   beats the start's (it never sees C1's characteristic map). Then the
//!   whole search over every free weight, from a simplex around the best
//!   point, restarted until a restart gains nothing (for the curvature
//!   variation, which is not a sum over modes, and for free weights, only
//!   this). Nothing is random: the same start and target give the same
//!   bits.
//!
//! The objective is a sum of squares of what is off, mode by mode: the
//! eigenvalues of mode `k` depend only on the stencils' mode-`k` part, so
//! each mode's largest remaining eigenvalue `μ_k` (after 1 and the
//! subdominant pair) is held to the target separately. For
//! `bounded-curvature` the quadratic modes `0, 2, n − 2` should meet `λ²`
//! and the others stay at or below it. What the free weights cannot move
//! is reported ([`Miss::unmoved`]): Catmull–Clark's vertex rule moves mode 0
//! alone, so at valence 5 its saddle eigenvalue `0.340107 > λ²` (mode 2)
//! stays where it was.

use std::cell::{Cell, RefCell};

use argmin::core::{
    CostFunction, Error as ArgminError, Executor, IterState, State, TerminationReason,
    TerminationStatus,
};
use argmin::solver::neldermead::NelderMead;
use serde::Serialize;

use super::spectrum::{C64, mode_eigenvalues};
use super::{AnalysisError, MAX_VALENCE, MIN_VALENCE, StencilAnalysis, local_matrix};
use crate::subdivision::{Params, RuleSet, SubdivisionError};

mod objective;
mod weights;

pub use objective::mode_maxima;
use objective::{Scored, describe, misses, mode_objective, mode_order, objective, score};
pub use weights::FreeWeights;

/// How close the subdominant eigenvalue must come to its target.
pub const LAMBDA_TOLERANCE: f64 = 1e-6;

/// How far above its bound another eigenvalue may be.
pub const BOUND_TOLERANCE: f64 = 1e-5;

/// An objective at or below this meets every term: each is then below
/// `1e-7`, inside every tolerance, and C1 holds (its penalty is 1).
pub const GOOD_ENOUGH: f64 = 1e-14;

/// Nelder–Mead stops when its simplex's objectives spread less than this:
/// far below the squares of the tolerances, so that a term that can still
/// move keeps moving under one that cannot (Catmull–Clark's vertex rule
/// takes mode 0 to `λ²` within 1e-9 beside the stuck saddle term).
const SD_TOLERANCE: f64 = 1e-24;

/// The most Nelder–Mead iterations a tune runs, over all its restarts.
pub const MAX_ITERATIONS: u64 = 60_000;

/// What the tuner aims at.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Target {
    /// `λ = ½` double and every other eigenvalue but 1 at most `¼`.
    Regular,
    /// `μ = λ²`: bounded curvature.
    BoundedCurvature,
    /// `λ = X` double.
    Lambda(f64),
    /// The least spread of Gaussian curvature around the vertex over the
    /// first [`VARIATION_LEVELS`](super::VARIATION_LEVELS) levels ([`variation`](super::variation)), as Augsdörfer,
    /// Dodgson & Sabin tune by; reached when the search has settled on a
    /// minimum with C1.
    CurvatureVariation,
}

impl Target {
    /// The id: `regular`, `bounded-curvature` or `lambda=X`.
    pub fn id(self) -> String {
        match self {
            Target::Regular => "regular".to_owned(),
            Target::BoundedCurvature => "bounded-curvature".to_owned(),
            Target::Lambda(x) => format!("lambda={x}"),
            Target::CurvatureVariation => "curvature-variation".to_owned(),
        }
    }

    /// Reads an id; `lambda=X` wants `0 < X < 1`.
    pub fn parse(text: &str) -> Result<Target, TuneError> {
        match text {
            "regular" => Ok(Target::Regular),
            "bounded-curvature" => Ok(Target::BoundedCurvature),
            "curvature-variation" => Ok(Target::CurvatureVariation),
            _ => {
                let Some(x) = text.strip_prefix("lambda=") else {
                    return Err(TuneError::UnknownTarget(text.to_owned()));
                };
                let x: f64 = x
                    .trim()
                    .parse()
                    .map_err(|_| TuneError::UnknownTarget(text.to_owned()))?;
                if x.is_finite() && x > 0.0 && x < 1.0 {
                    Ok(Target::Lambda(x))
                } else {
                    Err(TuneError::LambdaOutOfRange(x))
                }
            }
        }
    }
}

/// Whether the free weights are kept mirror-symmetric.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Symmetry {
    /// Symmetric about the edge (straight) or the face (diagonal), as the
    /// stencil editor keeps them by default.
    Mirror,
    /// Every weight free.
    Free,
}

/// Why a tune could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TuneError {
    /// Not a target the tuner knows.
    #[error(
        "there is no target called \u{201c}{0}\u{201d}; choose regular, bounded-curvature, lambda=X or curvature-variation"
    )]
    UnknownTarget(String),
    /// `lambda=X` outside `(0, 1)`.
    #[error("lambda={0} is not a subdominant eigenvalue a C1 scheme can have; choose 0 < X < 1")]
    LambdaOutOfRange(f64),
    /// A valence outside the analysis's range, or 4 (no rule to tune).
    #[error(
        "valence {0} has no extraordinary-vertex rule to tune; choose {MIN_VALENCE} or {five} to {MAX_VALENCE}",
        five = MIN_VALENCE + 2
    )]
    Valence(usize),
    /// The starting weights cannot be analysed.
    #[error("the starting weights cannot be analysed: {0}")]
    Start(AnalysisError),
    /// The user stopped it.
    #[error("the tune was cancelled")]
    Cancelled,
    /// The optimiser refused its set-up (a bug, not the user's input).
    #[error("the optimiser stopped: {0}")]
    Optimiser(String),
}

/// A target the result misses.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Miss {
    /// What should hold, in words.
    pub what: String,
    /// By how much it is off.
    pub by: f64,
    /// The free weights did not move it at all during the tune: it is out
    /// of their reach, not a matter of more iterations.
    pub unmoved: bool,
}

/// Where a tune is.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Progress {
    /// Nelder–Mead iterations so far.
    pub iteration: u64,
    /// The objective at the best weights so far.
    pub objective: f64,
    /// `λ1` there, `[re, im]`.
    pub lambda: [f64; 2],
    /// `μ` there.
    pub mu: f64,
    /// The rules with the best weights so far (the stencil editor draws them
    /// while it tunes).
    pub rules: RuleSet,
}

/// Whether the tune goes on after a progress report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// Go on.
    Continue,
    /// Stop: the tune ends with [`TuneError::Cancelled`].
    Cancel,
}

/// One tune: what is free and what it aims at.
#[derive(Clone, Debug, PartialEq)]
pub struct Tuning {
    /// The valence tuned.
    pub valence: usize,
    /// Scheme, tension and the starting rules (the weights at `valence`
    /// are the start; the rest is kept).
    pub start: Params,
    /// The target.
    pub target: Target,
    /// Mirror-symmetric weights or all free.
    pub symmetry: Symmetry,
}

/// The result of a tune.
#[derive(Clone, Debug, PartialEq)]
pub struct Tuned {
    /// The start's rules with the tuned weights at the valence.
    pub params: Params,
    /// The analysis of the tuned weights.
    pub analysis: StencilAnalysis,
    /// The analysis of the start.
    pub start: StencilAnalysis,
    /// Every target term met within its tolerance, and C1.
    pub reached: bool,
    /// The objective at the result.
    pub objective: f64,
    /// Nelder–Mead iterations, over all restarts.
    pub iterations: u64,
    /// Analyses made.
    pub evaluations: u64,
    /// What is missed (empty when reached).
    pub misses: Vec<Miss>,
    /// The curvature variation ([`variation`](super::variation)) of the result.
    pub variation: f64,
    /// The curvature variation of the start.
    pub start_variation: f64,
}

/// The objective as argmin sees it: weights in, a number out. It counts
/// its evaluations and keeps the best analysis it saw (for progress).
struct Problem {
    free: FreeWeights,
    tuning: Tuning,
    evaluations: Cell<u64>,
    best: RefCell<Option<(f64, Progress)>>,
}

impl Problem {
    fn evaluate(&self, x: &[f64]) -> Option<(Params, Scored)> {
        self.evaluations.set(self.evaluations.get() + 1);
        let params = self.free.write(&self.tuning.start, x);
        if params.rules.validate().is_err() {
            return None;
        }
        let target = self.tuning.target;
        let scored = score(
            self.tuning.valence,
            &params,
            target == Target::CurvatureVariation,
        )
        .ok()?;
        Some((params, scored))
    }
}

/// The objective of weights the analysis refuses (out of range, no
/// spectrum): worse than any it accepts.
const REFUSED: f64 = 1e6;

impl CostFunction for &Problem {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, ArgminError> {
        let Some((params, scored)) = self.evaluate(x) else {
            return Ok(REFUSED);
        };
        let value = objective(&scored, self.tuning.target);
        let a = &scored.analysis;
        let mut best = self.best.borrow_mut();
        if best.as_ref().is_none_or(|(b, _)| value < *b) {
            *best = Some((
                value,
                Progress {
                    iteration: 0,
                    objective: value,
                    lambda: a.subdominant.lambda1.pair(),
                    mu: a.curvature.mu,
                    rules: params.rules,
                },
            ));
        }
        Ok(value)
    }
}

/// The simplex around `x`: `x` and one step along each axis.
fn simplex(x: &[f64], step: f64) -> Vec<Vec<f64>> {
    let mut out = vec![x.to_vec()];
    for i in 0..x.len() {
        let mut v = x.to_vec();
        if let Some(w) = v.get_mut(i) {
            *w += step;
        }
        out.push(v);
    }
    out
}

type Simplex = NelderMead<Vec<f64>, f64>;
type SimplexState = IterState<Vec<f64>, (), (), (), (), f64>;

/// One Nelder–Mead run in progress: its solver, its state and the
/// iteration at which it must end.
struct Run {
    solver: Simplex,
    state: SimplexState,
    limit: u64,
    /// A search of one mode's directions (the first phase), or of every
    /// free weight.
    mode: Option<ModeSearch>,
}

/// One mode's search: its directions from a base point, and `λ²` for the
/// bounded-curvature target (the mode-1 search sets it).
#[derive(Clone, Debug)]
struct ModeSearch {
    k: usize,
    base: Vec<f64>,
    directions: Vec<Vec<f64>>,
    lambda_squared: f64,
}

impl ModeSearch {
    /// The free weights at amplitudes `a` of the directions.
    fn point(&self, a: &[f64]) -> Vec<f64> {
        let mut x = self.base.clone();
        for (direction, &amount) in self.directions.iter().zip(a) {
            for (xi, di) in x.iter_mut().zip(direction) {
                *xi += amount * di;
            }
        }
        x
    }
}

/// A mode's part of the objective as argmin sees it: amplitudes in, the
/// terms of that mode out, from its block's eigenvalues alone.
struct ModeCost<'a> {
    problem: &'a Problem,
    search: &'a ModeSearch,
}

impl CostFunction for ModeCost<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, a: &Self::Param) -> Result<f64, ArgminError> {
        let problem = self.problem;
        problem.evaluations.set(problem.evaluations.get() + 1);
        let params = problem
            .free
            .write(&problem.tuning.start, &self.search.point(a));
        if params.rules.validate().is_err() {
            return Ok(REFUSED);
        }
        let Ok(m) = local_matrix(problem.tuning.valence, &params) else {
            return Ok(REFUSED);
        };
        let Ok(values) = mode_eigenvalues(&m, self.search.k) else {
            return Ok(REFUSED);
        };
        Ok(mode_objective(
            problem.tuning.target,
            problem.tuning.valence,
            self.search.k,
            values,
            self.search.lambda_squared,
        ))
    }
}

/// Runs of Nelder–Mead per mode in the first phase (each from the last's
/// best with a simplex a tenth the size).
const MODE_RUNS: u32 = 3;

/// A mode's terms at or below this count as met (a share of
/// [`GOOD_ENOUGH`], so that all modes together stay below it).
const MODE_GOOD_ENOUGH: f64 = GOOD_ENOUGH / 32.0;

/// Runs Nelder–Mead on `cost` from `state` until iteration `until` or a
/// cost at most `good`.
fn advance<C>(
    cost: C,
    solver: Simplex,
    state: SimplexState,
    until: u64,
    good: f64,
) -> Result<(Simplex, SimplexState), TuneError>
where
    C: CostFunction<Param = Vec<f64>, Output = f64>,
{
    let result = Executor::new(cost, solver)
        .configure(|_| state.max_iters(until).target_cost(good))
        .run()
        .map_err(|e| TuneError::Optimiser(e.to_string()))?;
    Ok((result.solver, result.state))
}

/// A tune that runs a slice at a time ([`Tuner::step`]), so that a caller
/// can report progress, cancel by not calling again, or (in the browser)
/// give the frame back between slices. Slices change nothing: a tune cut
/// into slices of any size gives the same bits as one run.
pub struct Tuner {
    problem: Problem,
    start: Scored,
    x: Vec<f64>,
    best: f64,
    /// Nelder–Mead iterations of the runs that ended.
    done: u64,
    /// The restart simplex's size.
    step: f64,
    restarts: u32,
    run: Option<Run>,
    finished: bool,
    /// The search ended because restarts stopped gaining (or every term
    /// was met), not because its budget ran out.
    settled: bool,
    /// The first phase's modes still to search, and the runs made of the
    /// first of them.
    modes: Vec<usize>,
    mode_runs: u32,
    /// `λ²` after the mode-1 search.
    lambda_squared: f64,
    /// The weights and objective before the first phase: kept if the
    /// phase ends worse (it sees one mode at a time, never C1's map).
    before_modes: Option<(Vec<f64>, f64)>,
}

/// What one slice of a tune ended with.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// Still going; where it is.
    Running(Progress),
    /// Finished.
    Done(Box<Tuned>),
}

/// The most restarts of Nelder–Mead a tune makes.
const MAX_RESTARTS: u32 = 40;

impl Tuner {
    /// A tune of `tuning`, not yet started.
    pub fn new(tuning: &Tuning) -> Result<Tuner, TuneError> {
        let n = tuning.valence;
        if !(MIN_VALENCE..=MAX_VALENCE).contains(&n) || n == 4 {
            return Err(TuneError::Valence(n));
        }
        let free = FreeWeights::new(n, &tuning.start, tuning.symmetry);
        let x = free.read(&tuning.start);
        // The start as the search writes weights (symmetrised, an editable
        // entry of the rule set), so that the result is always a point the
        // search scored.
        let written = free.write(&tuning.start, &x);
        written
            .rules
            .validate()
            .map_err(|e| TuneError::Start(AnalysisError::Params(SubdivisionError::Rules(e))))?;
        let start = score(n, &written, true).map_err(TuneError::Start)?;
        let best = objective(&start, tuning.target);
        let modes = if free.mode_directions(1, tuning.symmetry).is_some() {
            mode_order(n, tuning.target)
        } else {
            Vec::new()
        };
        let lambda_squared = start.analysis.curvature.lambda_squared;
        let before_modes = (!modes.is_empty()).then(|| (x.clone(), best));
        Ok(Tuner {
            problem: Problem {
                free,
                tuning: tuning.clone(),
                evaluations: Cell::new(0),
                best: RefCell::new(None),
            },
            start,
            x,
            best,
            done: 0,
            step: 0.05,
            restarts: 0,
            run: None,
            finished: false,
            settled: false,
            before_modes,
            modes,
            mode_runs: 0,
            lambda_squared,
        })
    }

    /// Nelder–Mead iterations so far.
    pub fn iterations(&self) -> u64 {
        self.done + self.run.as_ref().map_or(0, |r| r.state.get_iter())
    }

    /// Runs at most `iterations` more Nelder–Mead iterations.
    pub fn step(&mut self, iterations: u64) -> Result<Step, TuneError> {
        let mut left = iterations.max(1);
        while left > 0 && !self.finished {
            let next = match self.run.take() {
                Some(run) => Some(run),
                None => self.begin_run()?,
            };
            let Some(mut run) = next else {
                self.finished = true;
                break;
            };
            let before = run.state.get_iter();
            let mut state = std::mem::take(&mut run.state);
            state.termination_status = TerminationStatus::NotTerminated;
            let until = (before + left).min(run.limit);
            let (solver, state) = match &run.mode {
                Some(search) => advance(
                    ModeCost {
                        problem: &self.problem,
                        search,
                    },
                    run.solver,
                    state,
                    until,
                    MODE_GOOD_ENOUGH,
                )?,
                None => advance(&self.problem, run.solver, state, until, GOOD_ENOUGH)?,
            };
            left = left.saturating_sub(state.get_iter() - before);
            let sliced = state.get_termination_reason()
                == Some(&TerminationReason::MaxItersReached)
                && state.get_iter() < run.limit;
            if sliced {
                self.run = Some(Run {
                    solver,
                    state,
                    ..run
                });
            } else if let Some(search) = run.mode {
                self.end_mode_run(&search, &state);
            } else {
                self.end_run(&state);
            }
        }
        if self.finished {
            return Ok(Step::Done(Box::new(self.result())));
        }
        let mut progress = self
            .problem
            .best
            .borrow()
            .as_ref()
            .map_or_else(|| self.progress_at_start(), |(_, p)| p.clone());
        progress.iteration = self.iterations();
        Ok(Step::Running(progress))
    }

    fn progress_at_start(&self) -> Progress {
        Progress {
            iteration: 0,
            objective: self.best,
            lambda: self.start.analysis.subdominant.lambda1.pair(),
            mu: self.start.analysis.curvature.mu,
            rules: self.problem.tuning.start.rules.clone(),
        }
    }

    /// The next restart from the best point, or `None` when the tune is over.
    fn begin_run(&mut self) -> Result<Option<Run>, TuneError> {
        let budget_left = MAX_ITERATIONS.saturating_sub(self.done);
        while let Some(&k) = self.modes.first() {
            if budget_left == 0 || self.best <= GOOD_ENOUGH {
                self.modes.clear();
                break;
            }
            if let Some(run) = self.begin_mode_run(k, budget_left)? {
                return Ok(Some(run));
            }
        }
        self.close_phase();
        if self.best <= GOOD_ENOUGH || self.step < 1e-7 {
            self.settled = true;
            return Ok(None);
        }
        if budget_left == 0 || self.restarts >= MAX_RESTARTS {
            return Ok(None);
        }
        self.restarts += 1;
        // The curvature variation has no zero to aim at: a run has
        // converged when its simplex agrees to a billionth of the best.
        let sd = match self.problem.tuning.target {
            Target::CurvatureVariation => (self.best * 1e-9).max(SD_TOLERANCE),
            Target::Regular | Target::BoundedCurvature | Target::Lambda(_) => SD_TOLERANCE,
        };
        let solver = NelderMead::new(simplex(&self.x, self.step))
            .with_sd_tolerance(sd)
            .map_err(|e| TuneError::Optimiser(e.to_string()))?;
        let dimension = self.problem.free.len() as u64;
        Ok(Some(Run {
            solver,
            state: IterState::new().param(self.x.clone()),
            limit: budget_left.min(200 * (dimension + 1)),
            mode: None,
        }))
    }

    /// A run of the first phase over mode `k`'s directions from the weights
    /// so far (`None`, and the mode dropped, when it has none).
    fn begin_mode_run(&mut self, k: usize, budget_left: u64) -> Result<Option<Run>, TuneError> {
        let directions = self
            .problem
            .free
            .mode_directions(k, self.problem.tuning.symmetry)
            .unwrap_or_default();
        if directions.is_empty() {
            self.next_mode();
            return Ok(None);
        }
        let d = directions.len();
        let step = 0.05 * 0.1_f64.powi(self.mode_runs.cast_signed());
        let zero = vec![0.0; d];
        let solver = NelderMead::new(simplex(&zero, step))
            .with_sd_tolerance(SD_TOLERANCE)
            .map_err(|e| TuneError::Optimiser(e.to_string()))?;
        Ok(Some(Run {
            solver,
            state: IterState::new().param(zero),
            limit: budget_left.min(200 * (d as u64 + 1)),
            mode: Some(ModeSearch {
                k,
                base: self.x.clone(),
                directions,
                lambda_squared: self.lambda_squared,
            }),
        }))
    }

    fn next_mode(&mut self) {
        if !self.modes.is_empty() {
            self.modes.remove(0);
        }
        self.mode_runs = 0;
    }

    /// Takes a mode run's best point; the mode is done when its terms are
    /// met or after [`MODE_RUNS`] runs. After mode 1, `λ²` is read again
    /// (the bounded-curvature target holds the other modes to it).
    fn end_mode_run(&mut self, search: &ModeSearch, state: &SimplexState) {
        self.done += state.get_iter();
        if let Some(a) = state.get_best_param() {
            self.x = search.point(a);
        }
        self.mode_runs += 1;
        if state.get_best_cost() <= MODE_GOOD_ENOUGH || self.mode_runs >= MODE_RUNS {
            if search.k == 1
                && let Some(l2) = self.mode_one_lambda_squared()
            {
                self.lambda_squared = l2;
            }
            self.next_mode();
        }
        // The whole objective at the new weights, for the progress report.
        let _ = (&self.problem).cost(&self.x);
    }

    /// `|λ|²` of mode 1's largest eigenvalue at the weights so far.
    fn mode_one_lambda_squared(&self) -> Option<f64> {
        let p = &self.problem;
        let params = p.free.write(&p.tuning.start, &self.x);
        let m = local_matrix(p.tuning.valence, &params).ok()?;
        let values = mode_eigenvalues(&m, 1).ok()?;
        values.iter().map(C64::norm_sqr).reduce(f64::max)
    }

    /// Ends the first phase: its weights are kept when their whole
    /// objective beats the start's, else the start's are.
    fn close_phase(&mut self) {
        let Some((x, best)) = self.before_modes.take() else {
            return;
        };
        let p = &self.problem;
        let params = p.free.write(&p.tuning.start, &self.x);
        let found = if params.rules.validate().is_ok() {
            let with_variation = p.tuning.target == Target::CurvatureVariation;
            score(p.tuning.valence, &params, with_variation)
                .map_or(REFUSED, |s| objective(&s, p.tuning.target))
        } else {
            REFUSED
        };
        if found < best {
            self.best = found;
        } else {
            self.x = x;
            self.best = best;
        }
    }

    /// Takes a finished run's best point and sizes the next restart: a run
    /// that gained next to nothing shrinks the simplex tenfold (and below
    /// 1e-7 ends the tune), one that converged halves it.
    fn end_run(&mut self, state: &SimplexState) {
        self.done += state.get_iter();
        let found = state.get_best_cost();
        let gained = self.best - found;
        if found < self.best
            && let Some(p) = state.get_best_param()
        {
            self.x.clone_from(p);
            self.best = found;
        }
        let converged = state.get_termination_reason() == Some(&TerminationReason::SolverConverged);
        if gained <= self.best * 1e-6 {
            self.step *= 0.1;
        } else if converged {
            self.step = (self.step * 0.5).max(1e-7);
        }
    }

    /// The result at the best point found.
    fn result(&self) -> Tuned {
        let tuning = &self.problem.tuning;
        let params = self.problem.free.write(&tuning.start, &self.x);
        #[expect(
            clippy::expect_used,
            reason = "x is the start, which was scored in `new`, or weights whose objective \
                      beat it, which the search scored (refused weights score REFUSED, never \
                      better)"
        )]
        let scored = score(tuning.valence, &params, true)
            .expect("the best weights were analysed during the search");
        let objective = objective(&scored, tuning.target);
        let before = misses(&self.start, tuning.target);
        let mut missed: Vec<Miss> = misses(&scored, tuning.target)
            .into_iter()
            .zip(before)
            .filter(|((term, d), _)| *d > term.tolerance())
            .map(|((term, d), (_, was))| Miss {
                what: describe(term, &scored),
                by: d,
                unmoved: (d - was).abs() < 1e-12,
            })
            .collect();
        let variation = scored.variation();
        let analysis = scored.analysis;
        if !analysis.c1() {
            missed.push(Miss {
                what: format!("C1 by Reif's conditions ({})", analysis.verdict),
                by: 1.0,
                unmoved: !self.start.analysis.c1(),
            });
        }
        if tuning.target == Target::CurvatureVariation && !self.settled {
            missed.push(Miss {
                what: format!(
                    "a settled minimum of the curvature variation (the search used its \
                     {MAX_ITERATIONS} iterations or {MAX_RESTARTS} restarts while still gaining; \
                     V = {variation:.6e})"
                ),
                by: variation,
                unmoved: false,
            });
        }
        Tuned {
            params,
            reached: missed.is_empty(),
            analysis,
            start: self.start.analysis.clone(),
            objective,
            iterations: self.done,
            evaluations: self.problem.evaluations.get(),
            variation,
            start_variation: self.start.variation(),
            misses: missed,
        }
    }
}

/// Iterations of a slice of [`tune`] between progress reports.
pub const SLICE: u64 = 25;

/// Tunes the weights of `tuning` against its target, reporting progress
/// to `report` after every [`SLICE`] iterations (which may cancel).
pub fn tune(
    tuning: &Tuning,
    report: &mut dyn FnMut(&Progress) -> Control,
) -> Result<Tuned, TuneError> {
    let mut tuner = Tuner::new(tuning)?;
    loop {
        match tuner.step(SLICE)? {
            Step::Done(tuned) => return Ok(*tuned),
            Step::Running(progress) => {
                if report(&progress) == Control::Cancel {
                    return Err(TuneError::Cancelled);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests;
