//! The precision study: where textbook `f32` goes wrong for a far, small
//! sphere, and where the stable formulas keep the answer.

use super::{Case, DVec3, Intersection, Precision, RaySphereQuery, Serialize, Solver, intersect};

/// One row of [`precision_sweep`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PrecisionSample {
    /// Distance from the eye to the centre, in radii.
    pub distance_radii: f64,
    /// `|t1 − reference t1| / |reference t1|` for textbook `f32`; `None`
    /// when that solver saw no hit (no roots, a tangent where the reference
    /// has two roots, or an error).
    pub textbook_f32: Option<f64>,
    /// The same for stable `f32`.
    pub stable_f32: Option<f64>,
    /// The same for textbook `f64`.
    pub textbook_f64: Option<f64>,
    /// The case textbook `f32` reported ([`Case::Miss`] when it failed).
    pub textbook_f32_case: Case,
    /// Whether textbook `f32` reported a tangent (a wrong one: the true
    /// discriminant is 4).
    pub textbook_f32_tangent: bool,
}

/// The sweep's scene: a unit sphere `d` radii straight ahead of an eye at
/// the origin looking along +Z.
pub(super) fn sweep_query(d: f64) -> RaySphereQuery {
    RaySphereQuery {
        eye: DVec3::ZERO,
        direction: DVec3::Z,
        centre: DVec3::new(0.0, 0.0, d),
        radius: 1.0,
    }
}

/// For each distance `d`, a unit sphere `d` radii straight ahead of an eye
/// at the origin (`D = +Z`), solved by textbook `f32`, stable `f32` and
/// textbook `f64` and compared with stable `f64` (the reference).
///
/// The error is relative to `|reference t1|` (absolute when that is 0, at
/// `d = 1`). Distances that make no valid query (NaN, infinity) give `None`
/// errors.
///
/// # Equation
///
/// Exactly, `t1 = d − 1` and `t2 = d + 1`.
pub fn precision_sweep(distances_radii: &[f64]) -> Vec<PrecisionSample> {
    distances_radii.iter().map(|&d| sweep_sample(d)).collect()
}

fn sweep_sample(d: f64) -> PrecisionSample {
    let query = sweep_query(d);
    let reference = intersect(&query, Solver::Stable, Precision::F64).ok();
    let textbook_f32 = intersect(&query, Solver::Textbook, Precision::F32).ok();
    let error = |got: Option<Intersection>| -> Option<f64> {
        let reference = reference?;
        let (expected, _) = reference.roots?;
        let got = got?;
        if got.tangent && !reference.tangent {
            return None;
        }
        let (t1, _) = got.roots?;
        let diff = (t1 - expected).abs();
        Some(if expected == 0.0 {
            diff
        } else {
            diff / expected.abs()
        })
    };
    PrecisionSample {
        distance_radii: d,
        textbook_f32: error(textbook_f32),
        stable_f32: error(intersect(&query, Solver::Stable, Precision::F32).ok()),
        textbook_f64: error(intersect(&query, Solver::Textbook, Precision::F64).ok()),
        textbook_f32_case: textbook_f32.map_or(Case::Miss, |i| i.case),
        textbook_f32_tangent: textbook_f32.is_some_and(|i| i.tangent),
    }
}

/// The smallest distance, in radii, at which textbook `f32` stops reporting
/// two distinct roots for the [`precision_sweep`] scene.
///
/// Distances are searched over `1 ..= 1e6` on a geometric grid (steps of
/// 0.1 %) and then, between the last good grid point and the first bad one,
/// over every `f32` value, so the answer is exact. It is
/// `4096 + 2⁻¹¹ = 4096.00048828125`, the first `f32` above 4096: beyond
/// 4096 the square `d²` exceeds 2²⁴, where `f32` can only hold even
/// integers, and `d² − 1` rounds back to `d²`, so the discriminant
/// `b² − 4ac` comes out 0 (a false tangent) instead of 4. Returns infinity
/// if no such distance is found (it always is).
pub fn textbook_f32_breakdown_distance() -> f64 {
    let two_roots = |d: f32| {
        intersect(&sweep_query(f64::from(d)), Solver::Textbook, Precision::F32)
            .is_ok_and(|i| !i.tangent && i.roots.is_some_and(|(t1, t2)| t1 < t2))
    };
    let mut good = 1.0_f32;
    let mut d = 1.0_f32;
    while d <= 1e6 {
        if !two_roots(d) {
            let mut x = good;
            while x < d {
                x = x.next_up();
                if !two_roots(x) {
                    return f64::from(x);
                }
            }
            return f64::from(d);
        }
        good = d;
        d = (d * 1.001).max(d.next_up());
    }
    f64::INFINITY
}
