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
use super::{
    AnalysisError, MAX_VALENCE, MIN_VALENCE, StencilAnalysis, VARIATION_LEVELS, analyse_matrix,
    local_matrix, variation,
};
use crate::subdivision::rules::{Stencil, ValenceRule};
use crate::subdivision::{FaceRule, Params, RuleSet, Scheme, SubdivisionError};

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
    /// first [`VARIATION_LEVELS`] levels ([`variation`]), as Augsdörfer,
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

/// The weights a tune may change, as one vector of numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct FreeWeights {
    valence: usize,
    scheme: Scheme,
    /// Interpolating: which stencils are free.
    diagonal_free: bool,
    /// Each free number and the slots it fills.
    classes: Vec<Vec<Slot>>,
}

/// One weight of a stencil pair (or of Catmull–Clark's vertex rule).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Slot {
    /// Weight on `q_i` of the straight (false) or diagonal (true) stencil.
    Q(bool, usize),
    /// Weight on `r_i`.
    R(bool, usize),
    /// Catmull–Clark: the weight on each neighbour.
    Neighbour,
    /// Catmull–Clark: the weight on each diagonal.
    Diagonal,
}

impl FreeWeights {
    /// The free weights of `params` at valence `n`.
    pub fn new(n: usize, params: &Params, symmetry: Symmetry) -> FreeWeights {
        let mut classes = Vec::new();
        let diagonal_free =
            params.scheme == Scheme::Interpolating && params.rules.faces == FaceRule::TensorProduct;
        match params.scheme {
            Scheme::CatmullClark => {
                classes.push(vec![Slot::Neighbour]);
                classes.push(vec![Slot::Diagonal]);
            }
            Scheme::Interpolating => {
                let stencils: &[bool] = if diagonal_free {
                    &[false, true]
                } else {
                    &[false]
                };
                for &diagonal in stencils {
                    // The mirror: about q_0 (straight) or the face's bisector (diagonal).
                    let q_mirror = |i: usize| {
                        if diagonal {
                            (n + 1 - i) % n
                        } else {
                            (n - i) % n
                        }
                    };
                    let r_mirror = |i: usize| {
                        if diagonal {
                            (n - i) % n
                        } else {
                            (2 * n - 1 - i) % n
                        }
                    };
                    for (make, mirror) in [
                        (
                            Slot::Q as fn(bool, usize) -> Slot,
                            &q_mirror as &dyn Fn(usize) -> usize,
                        ),
                        (Slot::R, &r_mirror),
                    ] {
                        for i in 0..n {
                            let j = mirror(i);
                            match symmetry {
                                Symmetry::Free => classes.push(vec![make(diagonal, i)]),
                                Symmetry::Mirror if j == i => classes.push(vec![make(diagonal, i)]),
                                Symmetry::Mirror if j > i => {
                                    classes.push(vec![make(diagonal, i), make(diagonal, j)]);
                                }
                                Symmetry::Mirror => {}
                            }
                        }
                    }
                }
            }
        }
        FreeWeights {
            valence: n,
            scheme: params.scheme,
            diagonal_free,
            classes,
        }
    }

    /// How many numbers are free.
    pub fn len(&self) -> usize {
        self.classes.len()
    }

    /// True when nothing is free.
    pub fn is_empty(&self) -> bool {
        self.classes.is_empty()
    }

    /// The numbers of `params`' rule at this valence (each class's mean,
    /// so a rule that breaks the symmetry is read symmetrised).
    pub fn read(&self, params: &Params) -> Vec<f64> {
        let rule = params.rules.rule(self.valence);
        let vertex = params.rules.catmull_clark_vertex(self.valence);
        self.classes
            .iter()
            .map(|class| {
                let sum: f64 = class
                    .iter()
                    .map(|&slot| match slot {
                        Slot::Q(d, i) => stencil(&rule, d).q.get(i).copied().unwrap_or(0.0),
                        Slot::R(d, i) => stencil(&rule, d).r.get(i).copied().unwrap_or(0.0),
                        Slot::Neighbour => vertex.neighbour,
                        Slot::Diagonal => vertex.face,
                    })
                    .sum();
                sum / class.len() as f64
            })
            .collect()
    }

    /// `params` with its rule at this valence made from `x`, each stencil's
    /// weight on `p` set so it sums to 1.
    pub fn write(&self, params: &Params, x: &[f64]) -> Params {
        let n = self.valence;
        let mut out = params.clone();
        match self.scheme {
            Scheme::CatmullClark => {
                let mut vertex = crate::subdivision::rules::VertexRule::standard(n);
                for (class, &value) in self.classes.iter().zip(x) {
                    for &slot in class {
                        match slot {
                            Slot::Neighbour => vertex.neighbour = value,
                            Slot::Diagonal => vertex.face = value,
                            Slot::Q(..) | Slot::R(..) => {}
                        }
                    }
                }
                vertex.centre = 1.0 - n as f64 * (vertex.neighbour + vertex.face);
                out.rules.vertex_rules.insert(n, vertex);
            }
            Scheme::Interpolating => {
                let mut rule = params.rules.rule(n);
                let mut straight = Stencil::zero(n);
                let mut diagonal = if self.diagonal_free {
                    Stencil::zero(n)
                } else {
                    rule.diagonal.clone()
                };
                for (class, &value) in self.classes.iter().zip(x) {
                    for &slot in class {
                        let (st, list, i) = match slot {
                            Slot::Q(d, i) => (d, true, i),
                            Slot::R(d, i) => (d, false, i),
                            Slot::Neighbour | Slot::Diagonal => continue,
                        };
                        let target = if st { &mut diagonal } else { &mut straight };
                        let weights = if list { &mut target.q } else { &mut target.r };
                        if let Some(w) = weights.get_mut(i) {
                            *w = value;
                        }
                    }
                }
                straight.centre = 1.0 - (straight.sum() - straight.centre);
                if self.diagonal_free {
                    diagonal.centre = 1.0 - (diagonal.sum() - diagonal.centre);
                }
                rule.straight = straight;
                rule.diagonal = diagonal;
                out.rules.entries.insert(n, rule);
            }
        }
        out
    }
}

impl FreeWeights {
    /// The directions in these numbers that change the stencils' mode-`k`
    /// part alone (`0 ≤ k ≤ n/2`), one a stencil list: a cosine of
    /// frequency `k` about the list's mirror (`q` straight on: `q_0`; `r`
    /// straight on: between `r_{n−1}` and `r_0`; `q` diagonal: between `q_0`
    /// and `q_1`; `r` diagonal: `r_0`). A weight pattern `cos(2πk(i − c)/n)`
    /// has Fourier parts `±k` only, so it moves the eigenvalues of blocks
    /// `k` and `n − k` and no other (for `k > 0` it sums to zero, so the
    /// weight on `p` stays). `None` unless the weights are the interpolating
    /// scheme's, mirror-symmetric.
    fn mode_directions(&self, k: usize, symmetry: Symmetry) -> Option<Vec<Vec<f64>>> {
        if self.scheme != Scheme::Interpolating || symmetry != Symmetry::Mirror {
            return None;
        }
        let n = self.valence as f64;
        let mut out = Vec::new();
        for diagonal in [false, true] {
            for list_q in [true, false] {
                let centre = match (diagonal, list_q) {
                    (false, true) | (true, false) => 0.0,
                    (false, false) => -0.5,
                    (true, true) => 0.5,
                };
                let direction: Vec<f64> = self
                    .classes
                    .iter()
                    .map(|class| match class.first() {
                        Some(&Slot::Q(d, i)) if d == diagonal && list_q => i as f64,
                        Some(&Slot::R(d, i)) if d == diagonal && !list_q => i as f64,
                        _ => f64::NAN,
                    })
                    .map(|i| {
                        if i.is_nan() {
                            0.0
                        } else {
                            (std::f64::consts::TAU * k as f64 * (i - centre) / n).cos()
                        }
                    })
                    .collect();
                if direction.iter().any(|v| v.abs() > 1e-9) {
                    out.push(direction);
                }
            }
        }
        Some(out)
    }
}

fn stencil(rule: &ValenceRule, diagonal: bool) -> &Stencil {
    if diagonal {
        &rule.diagonal
    } else {
        &rule.straight
    }
}

/// Each rotational mode's largest eigenvalue modulus after 1 and the
/// subdominant pair (`0` for a mode with none left).
pub fn mode_maxima(a: &StencilAnalysis) -> Vec<f64> {
    let mut out = vec![0.0_f64; a.valence];
    for e in a.spectrum.eigenvalues.iter().skip(3) {
        if let Some(m) = out.get_mut(e.frequency) {
            *m = m.max(e.modulus);
        }
    }
    out
}

/// The modes a quadratic's eigenvectors live in: `0, 2, n − 2`.
fn quadratic_mode(n: usize, k: usize) -> bool {
    k == 0 || k == 2 % n || k == (n - 2) % n
}

/// The analysis of a choice of weights and its curvature variation.
#[derive(Clone, Debug, PartialEq)]
struct Scored {
    analysis: StencilAnalysis,
    /// [`variation`] over [`VARIATION_LEVELS`] levels.
    variation: f64,
}

/// Analyses `params` at `valence`, with its curvature variation.
fn score(valence: usize, params: &Params) -> Result<Scored, AnalysisError> {
    let m = local_matrix(valence, params)?;
    Ok(Scored {
        analysis: analyse_matrix(&m, params)?,
        variation: variation(&m, VARIATION_LEVELS)?,
    })
}

/// What is off in `scored` for `target`, term by term (each term a
/// distance, zero when met).
fn misses(scored: &Scored, target: Target) -> Vec<(Term, f64)> {
    let a = &scored.analysis;
    let s = &a.subdominant;
    let mut out = Vec::new();
    let lambda_to = |x: f64, out: &mut Vec<(Term, f64)>| {
        let d1 = (s.lambda1.re - x).hypot(s.lambda1.im);
        let d2 = (s.lambda2.re - x).hypot(s.lambda2.im);
        out.push((Term::Lambda(x), d1.max(d2)));
    };
    let maxima = mode_maxima(a);
    match target {
        Target::Regular => {
            lambda_to(0.5, &mut out);
            for (k, &m) in maxima.iter().enumerate() {
                out.push((Term::AtMost(k, 0.25), (m - 0.25).max(0.0)));
            }
        }
        Target::Lambda(x) => lambda_to(x, &mut out),
        Target::BoundedCurvature => {
            let l2 = s.lambda1.modulus * s.lambda1.modulus;
            for (k, &m) in maxima.iter().enumerate() {
                if quadratic_mode(a.valence, k) {
                    out.push((Term::Equal(k, l2), (m - l2).abs()));
                } else {
                    out.push((Term::AtMost(k, l2), (m - l2).max(0.0)));
                }
            }
        }
        Target::CurvatureVariation => out.push((Term::Variation, scored.variation.sqrt())),
    }
    out
}

/// One term of the objective.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Term {
    /// `λ1 = λ2 = x`.
    Lambda(f64),
    /// Mode `k`'s `μ_k ≤ bound`.
    AtMost(usize, f64),
    /// Mode `k`'s `μ_k = value`.
    Equal(usize, f64),
    /// The curvature variation, as small as the search can make it: no
    /// tolerance, met by a settled search.
    Variation,
}

impl Term {
    fn tolerance(self) -> f64 {
        match self {
            Term::Lambda(_) => LAMBDA_TOLERANCE,
            Term::AtMost(..) => BOUND_TOLERANCE,
            Term::Equal(..) => super::CURVATURE_TOLERANCE,
            Term::Variation => f64::INFINITY,
        }
    }
}

/// The objective: the sum of squared misses, and 1 more when C1 fails.
fn objective(scored: &Scored, target: Target) -> f64 {
    let off: f64 = misses(scored, target).iter().map(|(_, d)| d * d).sum();
    if scored.analysis.c1() { off } else { off + 1.0 }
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
    /// The curvature variation ([`variation`]) of the result.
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
        let scored = score(self.tuning.valence, &params).ok()?;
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

/// Mode `k`'s terms of the objective from its block's eigenvalues (block
/// `k` holds mode `n − k`'s too, conjugated): the affine 1 of mode 0 set
/// aside, mode 1's largest taken as `λ`, the largest of the rest held to
/// the target as [`misses`] holds each mode's.
fn mode_objective(
    target: Target,
    n: usize,
    k: usize,
    mut values: Vec<C64>,
    lambda_squared: f64,
) -> f64 {
    values.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    if k == 0
        && let Some(one) = values
            .iter()
            .position(|z| (z - C64::new(1.0, 0.0)).norm() < 1e-9)
    {
        values.remove(one);
    }
    let (lambda, rest) = match values.split_first() {
        Some((first, rest)) if k == 1 => (Some(*first), rest),
        _ => (None, values.as_slice()),
    };
    let top = rest.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let to = |x: f64| lambda.map_or(0.0, |l| (l.re - x).hypot(l.im).powi(2));
    match target {
        Target::Regular => to(0.5) + (top - 0.25).max(0.0).powi(2),
        Target::Lambda(x) => to(x),
        Target::BoundedCurvature => {
            let l2 = lambda.map_or(lambda_squared, |l| l.norm_sqr());
            if quadratic_mode(n, k) {
                (top - l2).powi(2)
            } else {
                (top - l2).max(0.0).powi(2)
            }
        }
        Target::CurvatureVariation => 0.0,
    }
}

/// Modes the first phase searches, in order: mode 1 (the subdominant
/// pair) first, then the rest. The curvature variation is not a sum over
/// modes, and `lambda=X` asks nothing of the other modes.
fn mode_order(n: usize, target: Target) -> Vec<usize> {
    match target {
        Target::CurvatureVariation => Vec::new(),
        Target::Lambda(_) => vec![1],
        Target::Regular | Target::BoundedCurvature => std::iter::once(1)
            .chain((0..=n / 2).filter(|&k| k != 1))
            .collect(),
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
        let start = score(n, &written).map_err(TuneError::Start)?;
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
            score(p.tuning.valence, &params).map_or(REFUSED, |s| objective(&s, p.tuning.target))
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
        let scored = score(tuning.valence, &params)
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
                     V = {:.6e})",
                    scored.variation
                ),
                by: scored.variation,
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
            variation: scored.variation,
            start_variation: self.start.variation,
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

fn describe(term: Term, scored: &Scored) -> String {
    let a = &scored.analysis;
    let maxima = mode_maxima(a);
    let mu = |k: usize| maxima.get(k).copied().unwrap_or(0.0);
    match term {
        Term::Lambda(x) => format!(
            "λ1 = λ2 = {x} (they are {:.9} and {:.9})",
            a.subdominant.lambda1.re, a.subdominant.lambda2.re
        ),
        Term::AtMost(k, bound) => {
            format!("the mode-{k} eigenvalue {:.6} at most {bound:.6}", mu(k))
        }
        Term::Equal(k, value) => format!(
            "the mode-{k} eigenvalue {:.6} equal to λ² = {value:.6}",
            mu(k)
        ),
        Term::Variation => format!(
            "the curvature variation over {VARIATION_LEVELS} levels as small as it goes (V = {:.6e})",
            scored.variation
        ),
    }
}

#[cfg(test)]
mod tests {
    // Published numbers are written as the papers print them.
    #![allow(clippy::unreadable_literal)]

    use super::*;
    use crate::subdivision::analysis::test_support::params;
    use crate::subdivision::rules::Preset;

    fn run(n: usize, scheme: Scheme, start: Preset, target: Target) -> Tuned {
        let tuning = Tuning {
            valence: n,
            start: params(scheme, start),
            target,
            symmetry: Symmetry::Mirror,
        };
        tune(&tuning, &mut |_| Control::Continue).unwrap()
    }

    /// Every non-unit eigenvalue but the subdominant pair, by modulus.
    fn rest(a: &StencilAnalysis) -> f64 {
        a.spectrum
            .eigenvalues
            .iter()
            .skip(3)
            .map(|e| e.modulus)
            .fold(0.0, f64::max)
    }

    /// From the exam's proposal, the regular spectrum at valences 3, 5, 6
    /// and 8: λ = ½ within 1e-6, every other non-unit eigenvalue at most
    /// ¼ + 1e-5, C1. (Li–Ma–Bao show that such weights exist.)
    #[test]
    fn the_exams_weights_tune_to_the_regular_spectrum() {
        for n in [3, 5, 6, 8] {
            let t = run(n, Scheme::Interpolating, Preset::Exam, Target::Regular);
            let s = &t.analysis.subdominant;
            assert!(t.reached, "n={n}: {:?}", t.misses);
            for l in [s.lambda1, s.lambda2] {
                assert!((l.re - 0.5).abs() <= 1e-6 && l.im == 0.0, "n={n}: {l:?}");
            }
            assert!(
                rest(&t.analysis) <= 0.25 + 1e-5,
                "n={n}: {}",
                rest(&t.analysis)
            );
            assert!(t.analysis.c1(), "n={n}: {}", t.analysis.verdict);
            assert!(t.iterations > 0 && t.evaluations > t.iterations);
            // Only the valence tuned changed.
            for v in [3, 5, 6, 7, 8, 9] {
                if v != n {
                    assert_eq!(t.params.rules.rule(v), Preset::Exam.rule(v), "n={n}, v={v}");
                }
            }
        }
    }

    /// From Kobbelt's weights, λ = ½ at valence 5 (his is 0.527861), C1.
    #[test]
    fn kobbelts_weights_tune_to_lambda_one_half() {
        let t = run(
            5,
            Scheme::Interpolating,
            Preset::Kobbelt { omega: 1.0 },
            Target::Lambda(0.5),
        );
        assert!(t.reached, "{:?}", t.misses);
        assert!((t.start.subdominant.lambda1.re - 0.527861).abs() < 1e-6);
        assert!((t.analysis.subdominant.lambda1.re - 0.5).abs() <= 1e-6);
        assert!((t.analysis.subdominant.lambda2.re - 0.5).abs() <= 1e-6);
        assert!(t.analysis.c1());
        // Kobbelt's face rule reads no diagonal stencil, so it is not free.
        let free = FreeWeights::new(
            5,
            &params(Scheme::Interpolating, Preset::Kobbelt { omega: 1.0 }),
            Symmetry::Mirror,
        );
        assert!(!free.diagonal_free);
    }

    /// Catmull–Clark with only its vertex rule free: the rule moves mode 0
    /// alone, which meets λ² to 1e-9, and the saddle eigenvalue of mode 2
    /// (0.340107 at valence 5) stays above λ², so the target is missed and
    /// the result says the free weights cannot move it.
    #[test]
    fn catmull_clarks_vertex_rule_cannot_bound_the_curvature_at_valence_five() {
        let t = run(
            5,
            Scheme::CatmullClark,
            Preset::Exam,
            Target::BoundedCurvature,
        );
        assert!(!t.reached);
        let a = &t.analysis;
        let l2 = a.subdominant.lambda1.modulus.powi(2);
        let maxima = mode_maxima(a);
        assert!((maxima[0] - l2).abs() <= 1e-9, "{} vs {l2}", maxima[0]);
        // λ itself is mode 1's, which the vertex rule does not touch.
        assert!((a.subdominant.lambda1.re - t.start.subdominant.lambda1.re).abs() < 1e-12);
        let saddle: Vec<&Miss> = t
            .misses
            .iter()
            .filter(|m| m.what.contains("mode-2"))
            .collect();
        assert_eq!(saddle.len(), 1, "{:?}", t.misses);
        assert!(saddle[0].unmoved, "{:?}", saddle[0]);
        assert!(saddle[0].what.contains("0.340107"), "{}", saddle[0].what);
        assert!(
            (saddle[0].by - (0.340107 - 0.302487)).abs() < 1e-5,
            "{}",
            saddle[0].by
        );
        let v = t.params.rules.catmull_clark_vertex(5);
        assert!((v.sum(5) - 1.0).abs() < 1e-12);
        assert_ne!(v, crate::subdivision::VertexRule::standard(5));
    }

    /// The free space holds the exam's, Kobbelt's and Li–Ma–Bao's rules
    /// as points: reading a preset's weights and writing them back gives
    /// the preset.
    #[test]
    fn the_space_holds_the_presets() {
        for preset in Preset::ALL {
            for n in [3, 5, 6, 7, 8, 12] {
                let p = params(Scheme::Interpolating, preset);
                let free = FreeWeights::new(n, &p, Symmetry::Mirror);
                let back = free.write(&p, &free.read(&p));
                let (a, b) = (p.rules.rule(n), back.rules.rule(n));
                let pairs = [(&a.straight, &b.straight), (&a.diagonal, &b.diagonal)];
                for (x, y) in pairs {
                    assert!((x.centre - y.centre).abs() < 1e-12, "{preset:?} n={n}");
                    for (u, w) in x.q.iter().chain(&x.r).zip(y.q.iter().chain(&y.r)) {
                        assert!((u - w).abs() < 1e-12, "{preset:?} n={n}: {u} vs {w}");
                    }
                }
            }
        }
    }

    /// The same start and target give the same bits.
    #[test]
    fn a_tune_is_deterministic() {
        let a = run(
            5,
            Scheme::Interpolating,
            Preset::Opposite,
            Target::Lambda(0.55),
        );
        let b = run(
            5,
            Scheme::Interpolating,
            Preset::Opposite,
            Target::Lambda(0.55),
        );
        assert_eq!(a.params, b.params);
        assert_eq!(a.iterations, b.iterations);
        assert_eq!(a.objective.to_bits(), b.objective.to_bits());
    }

    /// A tune cut into slices of one iteration ends where one cut into the
    /// default slices ends, bit for bit.
    #[test]
    fn slices_change_nothing() {
        let tuning = Tuning {
            valence: 5,
            start: params(Scheme::Interpolating, Preset::Exam),
            target: Target::Regular,
            symmetry: Symmetry::Mirror,
        };
        let whole = tune(&tuning, &mut |_| Control::Continue).unwrap();
        let mut tuner = Tuner::new(&tuning).unwrap();
        let mut slices = 0;
        let sliced = loop {
            match tuner.step(1).unwrap() {
                Step::Done(t) => break *t,
                Step::Running(p) => {
                    slices += 1;
                    assert_eq!(p.iteration, tuner.iterations());
                }
            }
        };
        assert!(slices as u64 >= whole.iterations / 2, "{slices} slices");
        assert_eq!(sliced.params, whole.params);
        assert_eq!(sliced.iterations, whole.iterations);
        assert_eq!(sliced.evaluations, whole.evaluations);
        assert_eq!(sliced.objective.to_bits(), whole.objective.to_bits());
    }

    /// The curvature variation from Kobbelt's rules at valence 5 and 3:
    /// the search settles with C1 on weights whose variation is under a
    /// tenth of the start's (2.83 to 0.173 at 5, 8.28 to 0.144 at 3, each a
    /// local minimum: Nelder–Mead from the exam's weights settles elsewhere).
    #[test]
    fn the_curvature_variation_falls_with_c1() {
        for (n, start, end) in [(5, 2.8289, 0.17321), (3, 8.2751, 0.14397)] {
            let t = run(
                n,
                Scheme::Interpolating,
                Preset::Kobbelt { omega: 1.0 },
                Target::CurvatureVariation,
            );
            assert!(t.reached, "n={n}: {:?}", t.misses);
            assert!(t.analysis.c1(), "n={n}");
            assert!(
                (t.start_variation - start).abs() < 1e-4,
                "n={n}: {}",
                t.start_variation
            );
            assert!((t.variation - end).abs() < 1e-4, "n={n}: {}", t.variation);
            assert!(t.variation < t.start_variation / 10.0);
        }
        assert_eq!(
            Target::parse("curvature-variation"),
            Ok(Target::CurvatureVariation)
        );
        assert_eq!(Target::CurvatureVariation.id(), "curvature-variation");
    }

    /// Every preset starts a tune at every valence the tuner takes, and
    /// Li–Ma–Bao's rules are already at the regular spectrum up to 16
    /// (their diagonal weight reaches −8.37 there: inside the rule files'
    /// bound, so an editable entry).
    #[test]
    fn every_preset_starts_a_tune() {
        for n in (MIN_VALENCE..=MAX_VALENCE).filter(|&n| n != 4) {
            for preset in Preset::ALL {
                for scheme in [Scheme::Interpolating, Scheme::CatmullClark] {
                    let tuning = Tuning {
                        valence: n,
                        start: params(scheme, preset),
                        target: Target::Regular,
                        symmetry: Symmetry::Mirror,
                    };
                    assert!(Tuner::new(&tuning).is_ok(), "{preset:?} {scheme:?} at {n}");
                }
            }
        }
        for n in [12, 16] {
            let t = run(n, Scheme::Interpolating, Preset::LiMaBao, Target::Regular);
            assert!(t.reached && t.iterations == 0, "n={n}: {:?}", t.misses);
        }
    }

    #[test]
    fn bad_requests_are_refused() {
        for n in [0, 2, 4, 17] {
            let tuning = Tuning {
                valence: n,
                start: params(Scheme::Interpolating, Preset::Exam),
                target: Target::Regular,
                symmetry: Symmetry::Mirror,
            };
            assert_eq!(
                tune(&tuning, &mut |_| Control::Continue).err(),
                Some(TuneError::Valence(n))
            );
        }
        assert_eq!(Target::parse("regular"), Ok(Target::Regular));
        assert_eq!(Target::parse("lambda=0.5"), Ok(Target::Lambda(0.5)));
        assert_eq!(
            Target::parse("bounded-curvature"),
            Ok(Target::BoundedCurvature)
        );
        assert!(matches!(
            Target::parse("smooth"),
            Err(TuneError::UnknownTarget(_))
        ));
        assert!(matches!(
            Target::parse("lambda=x"),
            Err(TuneError::UnknownTarget(_))
        ));
        for bad in [
            "lambda=0",
            "lambda=1",
            "lambda=-0.2",
            "lambda=NaN",
            "lambda=inf",
        ] {
            assert!(
                matches!(Target::parse(bad), Err(TuneError::LambdaOutOfRange(_))),
                "{bad}"
            );
        }
    }

    /// Progress is reported on the way, and a cancel stops the tune.
    #[test]
    fn progress_and_cancel() {
        let tuning = Tuning {
            valence: 5,
            start: params(Scheme::Interpolating, Preset::Exam),
            target: Target::Regular,
            symmetry: Symmetry::Mirror,
        };
        let mut seen = Vec::new();
        let result = tune(&tuning, &mut |p| {
            seen.push(p.clone());
            if seen.len() == 3 {
                Control::Cancel
            } else {
                Control::Continue
            }
        });
        assert_eq!(result.err(), Some(TuneError::Cancelled));
        assert_eq!(seen.len(), 3);
        assert!(seen[2].objective <= seen[0].objective);
    }
}
