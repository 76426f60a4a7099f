//! What a tune minimises: the terms of each target from the spectrum
//! (mode by mode), the whole objective with C1 as a penalty, and each
//! term in words.

use super::{BOUND_TOLERANCE, LAMBDA_TOLERANCE, Target};
use crate::subdivision::Params;
use crate::subdivision::analysis::spectrum::C64;
use crate::subdivision::analysis::{
    AnalysisError, CURVATURE_TOLERANCE, StencilAnalysis, VARIATION_LEVELS, analyse_matrix,
    local_matrix, variation,
};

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

/// The analysis of a choice of weights and, where asked for, its
/// curvature variation.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Scored {
    pub(super) analysis: StencilAnalysis,
    /// [`variation`] over [`VARIATION_LEVELS`] levels: measured for the
    /// curvature-variation target and for the start and the result (as
    /// reported), not for every weight the other targets try.
    pub(super) variation: Option<f64>,
}

/// Analyses `params` at `valence`, with its curvature variation when
/// `with_variation` (always for the curvature-variation target).
pub(super) fn score(
    valence: usize,
    params: &Params,
    with_variation: bool,
) -> Result<Scored, AnalysisError> {
    let m = local_matrix(valence, params)?;
    let variation = if with_variation {
        Some(variation(&m, VARIATION_LEVELS)?)
    } else {
        None
    };
    Ok(Scored {
        analysis: analyse_matrix(&m, params)?,
        variation,
    })
}

impl Scored {
    /// The curvature variation, measured because the target needs it.
    #[expect(
        clippy::expect_used,
        reason = "every score for the curvature-variation target, and of the start and the \
                  result, is made with its variation"
    )]
    pub(super) fn variation(&self) -> f64 {
        self.variation
            .expect("scored with its variation for this target")
    }
}

/// What is off in `scored` for `target`, term by term (each term a
/// distance, zero when met).
pub(super) fn misses(scored: &Scored, target: Target) -> Vec<(Term, f64)> {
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
        Target::CurvatureVariation => out.push((Term::Variation, scored.variation().sqrt())),
    }
    out
}

/// One term of the objective.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Term {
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
    pub(super) fn tolerance(self) -> f64 {
        match self {
            Term::Lambda(_) => LAMBDA_TOLERANCE,
            Term::AtMost(..) => BOUND_TOLERANCE,
            Term::Equal(..) => CURVATURE_TOLERANCE,
            Term::Variation => f64::INFINITY,
        }
    }
}

/// The objective: the sum of squared misses, and 1 more when C1 fails.
pub(super) fn objective(scored: &Scored, target: Target) -> f64 {
    let off: f64 = misses(scored, target).iter().map(|(_, d)| d * d).sum();
    if scored.analysis.c1() { off } else { off + 1.0 }
}

/// Mode `k`'s terms of the objective from its block's eigenvalues (block
/// `k` holds mode `n − k`'s too, conjugated): the affine 1 of mode 0 set
/// aside, mode 1's largest taken as `λ`, the largest of the rest held to
/// the target as [`misses`] holds each mode's.
pub(super) fn mode_objective(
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
pub(super) fn mode_order(n: usize, target: Target) -> Vec<usize> {
    match target {
        Target::CurvatureVariation => Vec::new(),
        Target::Lambda(_) => vec![1],
        Target::Regular | Target::BoundedCurvature => std::iter::once(1)
            .chain((0..=n / 2).filter(|&k| k != 1))
            .collect(),
    }
}

pub(super) fn describe(term: Term, scored: &Scored) -> String {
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
            scored.variation()
        ),
    }
}
