//! Stencil analysis: the local subdivision matrix of an extraordinary vertex,
//! its spectrum, and Reif's (1995) conditions for a C1 limit surface there.
//!
//! # The neighbourhood
//!
//! A vertex `p` of valence `n` sits in an otherwise regular quad net: `n`
//! sectors, sector `s` a grid of points `(i, j)` spanned by the edges to
//! `q_s` and `q_{s+1}` (the layout and numbering of
//! [`shapes::extraordinary_patch`](crate::shapes::extraordinary_patch): vertex 0 is `p`, then per sector its
//! `R` points on the ray `(i, 0)` and its `R²` inner points row by row). The
//! *ring* of `(i, j)` is `max(i, j)`; the neighbourhood of `R` rings has
//! `1 + n·R(R + 1)` vertices.
//!
//! One step maps the net onto one twice as fine; the fine point `(i, j)` lies
//! at the coarse parameter `(i/2, j/2)` (an old vertex when both are even, an
//! edge point when one is odd, a face point when both are). The local
//! subdivision matrix `S` has one row per fine vertex of the neighbourhood
//! and one column per coarse one: `fine = S · coarse`, coordinate by
//! coordinate. It is the same size both ways, so it can be iterated.
//!
//! Which rings:
//!
//! * **Interpolating, `R = 3`** (`12n + 1` vertices). The smallest net that
//!   maps onto itself is two rings: a fine point of ring `≤ 2` lies at coarse
//!   parameter `≤ 1`; an edge point there needs the vertex beyond each end of
//!   its edge (coarse ring `≤ 2`) and a face point the 4×4 grid around its
//!   face (also ring `≤ 2`), and the points beyond `p` are made by the rule
//!   from `p`'s own ring. But the 4-point basis functions reach three coarse
//!   intervals (1-D support `(−3, 3)`), so the surface on any neighbourhood
//!   of `p` depends on ring 3 as well. With three rings the net still maps
//!   onto itself (fine ring 3 lies at coarse 1½ and needs coarse ring 3) and
//!   it determines the surface over the whole first ring of faces, which is
//!   what Reif's analysis needs; the two-ring spectrum is contained in it
//!   (the three-ring matrix is block triangular with the two-ring one as a
//!   block), the extra eigenvalues are those of the ring-3 band.
//! * **Catmull–Clark, `R = 2`** (`6n + 1` vertices). One ring (`2n + 1`,
//!   the matrix of most papers) already maps onto itself and holds the
//!   subdominant eigenvalue, but the bicubic B-spline basis reaches two
//!   intervals, so the surface around `p` depends on ring 2; its extra
//!   eigenvalues are the regular ones `1/8, 1/16, …`.
//!
//! [`local_matrix_with_rings`] takes another size (at least the smallest
//! invariant one) for comparisons.
//!
//! The weights are evaluated in `f64` by the same rules as [`step`](super::step)
//! (all rows come from interior vertices, the patch's own boundary is outside
//! the neighbourhood): old vertices kept, edge points `b(u + w) + a(s_u + s_w)`,
//! face points the tensor product with the points beyond each corner, those
//! beyond `p` made by the [`RuleSet`](crate::subdivision::RuleSet)'s straight and diagonal stencils
//! counted from the edge or face in question; Catmull–Clark's face, edge and
//! vertex rules. A test checks `S` against `step` itself by linearity.
//!
//! # Spectrum
//!
//! Every rule is applied the same way from each edge, so `S` commutes with
//! turning the neighbourhood by one sector. A discrete Fourier transform
//! over the sectors splits it into blocks, one per rotational mode `k`
//! (`R(R + 1)` square, with `p` added for `k = 0`); mode `n − k` is the
//! complex conjugate of mode `k`. The eigenvalues are those of the blocks
//! (complex Schur form), each labelled with its mode, sorted by modulus
//! (descending; ties by real part, then imaginary part, descending, then the
//! lower mode first, a mode-`k` value followed by its mode-`(n − k)`
//! conjugate) and grouped within [`TOLERANCE`]. An eigenvector of mode `k`
//! turns by `e^{2πik/n}` from one sector to the next.
//!
//! The interpolating matrices have defective eigenvalues: the 1-D 4-point
//! matrix has `¼` twice with a single eigenvector, so its tensor product has
//! Jordan blocks at `¼` and `1/16`. Any eigenvalue routine returns such a
//! value split into a small circle (about `ε^{1/m}` wide for a block of size
//! `m`, here up to a few `1e-6`), so values of one block closer than
//! [`CLUSTER`] are replaced by their mean, which is accurate to rounding.
//!
//! # Conditions
//!
//! With `λ0, λ1, λ2, λ3, …` the sorted eigenvalues:
//!
//! * **affine** — the rows of `S` sum to 1 (so the constant vector is an
//!   eigenvector for 1: the surface moves with the mesh) and 1 is a simple
//!   dominant eigenvalue (`λ0 = 1 > |λ1|`);
//! * **subdominant real double** — `λ1 = λ2` is real and positive with two
//!   independent eigenvectors;
//! * **dominant gap** — the subdominant pair strictly dominates the rest,
//!   `|λ2| > |λ3|` (`λ1 > |λ3|` when the pair is real and double);
//! * **characteristic map regular** — the neighbourhood laid out in the plane
//!   by the two subdominant eigenvectors (the control net of the
//!   characteristic map; for the interpolating scheme its points lie on the
//!   map itself): every quad is strictly convex with the same orientation,
//!   and the outermost ring is a simple closed polygon winding once around
//!   the centre. A piecewise-linear map whose cells all keep their
//!   orientation and whose border is a simple loop is one-to-one, so this
//!   checks regularity and injectivity numerically, cell by cell, over the
//!   segments of the map. The next level is the same picture scaled by `λ1`.
//!
//! All four together are Reif's sufficient condition for a C1 limit surface
//! at the vertex (the verdict "C1 conditions hold").
//!
//! # Files
//!
//! * `layout.rs` — [`Site`] and the index layout of the rings, ring counts;
//! * `assembly.rs` — [`LocalMatrix`]: the rows of `S` from the step's rules;
//! * `spectrum.rs` — the Fourier blocks, their eigenvalues, clustering,
//!   sorting and grouping ([`Spectrum`]);
//! * `eigen.rs` — null vectors, eigenvectors and the [`Subdominant`] pair;
//! * `characteristic_map.rs` — the [`CharacteristicMap`] and its [`MapCheck`];
//! * `conditions.rs` — Reif's conditions, each a typed verdict with its
//!   numbers ([`Verdict`]), the sentences their `Display`;
//! * `curvature.rs` — [`Curvature`]: `μ` against `λ²`, bounded curvature;
//! * `sweep.rs` — [`sweep`]: the spectrum against one parameter;
//! * `tune.rs` — [`tune::tune`]: weights found by optimisation against a
//!   spectral target (regular, bounded curvature, a chosen λ).

mod assembly;
mod characteristic_map;
mod conditions;
mod curvature;
mod effective;
mod eigen;
mod error;
mod gaussian;
mod layout;
mod spectrum;
mod sweep;
#[cfg(test)]
mod test_support;
pub mod tune;

pub use assembly::{LocalMatrix, MAX_RINGS, local_matrix, local_matrix_with_rings};
pub use characteristic_map::{CharacteristicMap, MapCheck};
pub use conditions::{
    AFFINE_TOLERANCE, Affine, AffineFault, CharacteristicMapRegular, Condition, Conditions,
    DominantGap, Explanations, FoldedQuad, MapFault, SubdominantFault, SubdominantRealDouble,
    Verdict,
};
pub use curvature::{CURVATURE_TOLERANCE, Curvature, CurvatureVerdict};
pub use effective::{RingWeights, effective_weights};
pub use eigen::Subdominant;
pub use error::{AnalysisError, InternalError};
pub use gaussian::{
    CurvatureByLevel, LEVELS, QUADRIC_CURVATURE, RingCurvature, SETTLED, Trend, VARIATION_LEVELS,
    by_level, curvature_by_level, height, variation,
};
pub use layout::{MAX_VALENCE, MIN_VALENCE, Site, minimal_rings, neighbourhood_rings};
pub use spectrum::{CLUSTER, EigenGroup, Eigenvalue, Spectrum, TOLERANCE, spectrum};
pub use sweep::{
    MAX_SAMPLES, StencilPart, SweepError, SweepParameter, SweepSample, WeightSlot, sweep,
};

use serde::Serialize;

use super::{Params, Scheme};
use eigen::subdominant_and_map;
use spectrum::{fourier_blocks, spectrum_of_blocks};

/// Everything the analysis finds for one vertex.
///
/// Serialised (the JSON of `gfxlab stencil --json` is built from it) with
/// the [`Verdict`] written as `conditions`, `explanations`, `c1`, `verdict`
/// and `condition_numbers` (see there).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StencilAnalysis {
    /// Valence of the vertex.
    pub valence: usize,
    /// The scheme.
    pub scheme: Scheme,
    /// The rule set's id (`exam`, `kobbelt`, `opposite` or `custom`).
    pub rules: String,
    /// The 4-point tension.
    pub tension: f64,
    /// Rings of the neighbourhood.
    pub rings: usize,
    /// Size of `S`.
    pub size: usize,
    /// Largest deviation of a row sum of `S` from 1.
    pub row_sum_error: f64,
    /// Eigenvalues, grouped.
    pub spectrum: Spectrum,
    /// The subdominant pair.
    pub subdominant: Subdominant,
    /// The characteristic map's net.
    pub characteristic_map: CharacteristicMap,
    /// Reif's conditions, each with its numbers; its `Display` is the
    /// verdict in words.
    #[serde(flatten)]
    pub verdict: Verdict,
    /// `μ` against `λ²`: the curvature near the vertex.
    pub curvature: Curvature,
}

impl StencilAnalysis {
    /// All of Reif's conditions hold: the limit surface is C1 at the vertex.
    pub fn c1(&self) -> bool {
        self.verdict.holds()
    }
}

/// Builds `S` for `valence` under `params` and analyses it.
pub fn analyse(valence: usize, params: &Params) -> Result<StencilAnalysis, AnalysisError> {
    let m = local_matrix(valence, params)?;
    analyse_matrix(&m, params)
}

/// Analyses a matrix built by [`local_matrix`] (`params` names the rules
/// and tension in the report).
pub fn analyse_matrix(m: &LocalMatrix, params: &Params) -> Result<StencilAnalysis, AnalysisError> {
    let blocks = fourier_blocks(m);
    let spectrum = spectrum_of_blocks(m.valence, &blocks)?;
    let (subdominant, map) = subdominant_and_map(m, &blocks, &spectrum)?;
    let row_sum_error = m.row_sum_error();
    let verdict = Verdict::of(m.valence, row_sum_error, &spectrum, &subdominant, &map);
    let curvature = Curvature::of(&spectrum, &subdominant);
    Ok(StencilAnalysis {
        valence: m.valence,
        scheme: m.scheme,
        rules: params.rules.id().to_owned(),
        tension: params.tension,
        rings: m.layout.rings,
        size: m.size(),
        row_sum_error,
        spectrum,
        subdominant,
        characteristic_map: map,
        verdict,
        curvature,
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_cmp)]

    use super::*;
    use crate::subdivision::analysis::test_support::{catmull_clark_lambda, every_params, params};
    use crate::subdivision::rules::Preset;

    #[test]
    fn catmull_clark_subdominant_eigenvalue_is_the_closed_form() {
        let p = params(Scheme::CatmullClark, Preset::Exam);
        for n in 3..=12 {
            let a = analyse(n, &p).unwrap();
            let expected = catmull_clark_lambda(n);
            let (l1, l2) = (a.subdominant.lambda1, a.subdominant.lambda2);
            assert!(
                (l1.re - expected).abs() < 1e-9,
                "n={n}: {l1:?} vs {expected}"
            );
            assert!(
                (l2.re - expected).abs() < 1e-9,
                "n={n}: {l2:?} vs {expected}"
            );
            assert!(l1.im.abs() < 1e-9 && l2.im.abs() < 1e-9);
            assert_eq!(a.size, 6 * n + 1);
            // Catmull–Clark is C1 at every valence.
            assert!(a.c1(), "n={n}: {}", a.verdict);
            assert_eq!(a.verdict.failed(), [], "n={n}");
            assert_eq!(a.verdict.subdominant_real_double.lambda1, l1);
            // The one-ring matrix of the literature has the same λ1.
            let small = local_matrix_with_rings(n, &p, 1).unwrap();
            let s = spectrum(&small).unwrap();
            assert!((s.lambda(1).unwrap().re - expected).abs() < 1e-9);
            assert_eq!(small.size(), 2 * n + 1);
        }
    }

    #[test]
    fn valence_four_gives_one_half_double_under_every_preset() {
        for p in every_params() {
            let a = analyse(4, &p).unwrap();
            let (l1, l2, l3) = (
                a.subdominant.lambda1,
                a.subdominant.lambda2,
                a.subdominant.lambda3,
            );
            assert!((l1.re - 0.5).abs() < 1e-9, "{p:?}: {l1:?}");
            assert!((l2.re - 0.5).abs() < 1e-9, "{p:?}: {l2:?}");
            assert!(l1.im.abs() < 1e-9 && l2.im.abs() < 1e-9);
            assert!((l3.modulus - 0.25).abs() < 1e-9, "{p:?}: {l3:?}");
            assert!(a.c1(), "{p:?}: {}", a.verdict);
            // The regular 4-point tensor product (see the test below).
            if p.scheme == Scheme::Interpolating {
                let g = &a.spectrum.groups;
                assert_eq!(g[0].multiplicity, 1);
                assert_eq!(g[1].multiplicity, 2);
                assert_eq!(g[1].frequencies, vec![1, 3]);
                // ¼ = 1·¼ = ½·½ = ¼·1, and the 1-D scheme's ¼ is double.
                assert_eq!(g[2].multiplicity, 5);
            }
        }
    }

    #[test]
    fn the_report_serialises() {
        let a = analyse(3, &Params::default()).unwrap();
        let json = serde_json::to_value(&a).unwrap();
        assert_eq!(json["valence"], 3);
        assert_eq!(json["scheme"], "interpolating");
        assert_eq!(json["rules"], "exam");
        assert_eq!(json["size"], 37);
        assert!(json["conditions"]["affine"].is_boolean());
        assert!(json["explanations"]["dominant_gap"].is_string());
    }

    /// Scripts read the report's fields by name: every one of them is there,
    /// with the meaning it had when the verdict was plain booleans and text.
    #[test]
    fn the_report_keeps_its_fields() {
        for (n, p) in [
            (5, params(Scheme::CatmullClark, Preset::Exam)),
            (6, params(Scheme::Interpolating, Preset::Opposite)),
        ] {
            let a = analyse(n, &p).unwrap();
            let json = serde_json::to_value(&a).unwrap();
            let keys: Vec<&str> = json
                .as_object()
                .unwrap()
                .keys()
                .map(String::as_str)
                .collect();
            for key in [
                "valence",
                "scheme",
                "rules",
                "tension",
                "rings",
                "size",
                "row_sum_error",
                "spectrum",
                "subdominant",
                "characteristic_map",
                "conditions",
                "explanations",
                "c1",
                "verdict",
            ] {
                assert!(keys.contains(&key), "{key} missing: {keys:?}");
            }
            for key in ["eigenvalues", "groups"] {
                assert!(json["spectrum"][key].is_array(), "{key}");
            }
            for key in ["lambda1", "lambda2", "lambda3", "eigenvectors"] {
                assert!(!json["subdominant"][key].is_null(), "{key}");
            }
            assert!(json["subdominant"]["independent"].is_boolean());
            let map = &json["characteristic_map"];
            for key in [
                "points",
                "quads",
                "quad_sites",
                "outer_loop",
                "folded_quads",
            ] {
                let v = if key == "folded_quads" {
                    &map["check"][key]
                } else {
                    &map[key]
                };
                assert!(v.is_array(), "{key}");
            }
            assert!(map["scale"].is_number() && map["check"]["winding"].is_number());
            assert!(map["check"]["degenerate"].is_boolean());
            assert!(map["check"]["outer_ring_simple"].is_boolean());
            let v = &a.verdict;
            assert_eq!(json["conditions"].as_object().unwrap().len(), 4);
            assert_eq!(json["explanations"].as_object().unwrap().len(), 4);
            for c in Condition::ALL {
                assert_eq!(json["conditions"][c.id()], v.holds_for(c), "{}", c.id());
                assert_eq!(json["explanations"][c.id()], v.explanation(c), "{}", c.id());
            }
            assert_eq!(json["c1"], a.c1());
            assert_eq!(json["verdict"], v.to_string());
            // Added: each condition with its numbers.
            let numbers = &json["condition_numbers"];
            assert_eq!(numbers["affine"]["lambda0_multiplicity"], 1);
            assert_eq!(
                numbers["dominant_gap"]["lambda3_modulus"],
                a.subdominant.lambda3.modulus
            );
            assert_eq!(numbers["subdominant_real_double"]["eigenvectors"], 2);
            assert_eq!(numbers["characteristic_map_regular"]["check"], map["check"]);
        }
    }
}
