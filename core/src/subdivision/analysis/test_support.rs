//! Settings the analysis tests share.

use std::f64::consts::TAU;

use crate::subdivision::{DEFAULT_TENSION, Params, Preset, RuleSet, Scheme};

pub(super) const PRESETS: [Preset; 4] = Preset::ALL;

pub(super) fn params(scheme: Scheme, base: Preset) -> Params {
    Params {
        scheme,
        tension: DEFAULT_TENSION,
        rules: RuleSet::preset(base),
    }
}

/// The presets of the interpolating scheme, and Catmull–Clark.
pub(super) fn every_params() -> Vec<Params> {
    let mut out: Vec<Params> = PRESETS
        .into_iter()
        .map(|b| params(Scheme::Interpolating, b))
        .collect();
    out.push(params(Scheme::CatmullClark, Preset::Exam));
    out
}

/// Catmull–Clark's subdominant eigenvalue at valence `n` (Doo–Sabin / Ball–Storry).
pub(super) fn catmull_clark_lambda(n: usize) -> f64 {
    let c = (TAU / n as f64).cos();
    let h = (std::f64::consts::PI / n as f64).cos();
    (5.0 + c + h * (2.0 * (9.0 + c)).sqrt()) / 16.0
}
