//! The curvature of the limit surface near the vertex, read from the
//! spectrum beside Reif's C1 verdict.
//!
//! # The condition
//!
//! With `λ` the subdominant eigenvalue and `μ` the largest modulus after 1
//! and the subdominant pair (`|λ3|` of [`Subdominant`]), one step shrinks
//! the first-order part of the surface around the vertex by `λ` and its
//! next part by `μ`. Measured in the characteristic map's parameter, which
//! shrinks by `λ` too, second derivatives grow by `μ/λ²` a step, so
//! (Peters & Reif, *Subdivision Surfaces*, Springer 2008, ch. 7, the
//! curvature of a C1 scheme near an extraordinary point):
//!
//! * `μ > λ²` — the curvature is **unbounded**: it grows like `(μ/λ²)^m`
//!   on the `m`-th ring of patches for almost every input;
//! * `μ = λ²` — it is **bounded** (and in general non-zero). The theory
//!   asks more for it to be the curvature of a quadratic: the `μ`
//!   eigenvectors should be the quadratic monomials of the characteristic
//!   map (rotational modes 0, 2 and `n − 2`). The modes are reported
//!   ([`Curvature::mu_modes`]), not checked;
//! * `μ < λ²` — it tends to **zero** at the vertex: a flat spot, whatever
//!   the mesh.
//!
//! The theory also asks that the `μ` eigenvalue not be defective: a Jordan
//! block of size 2 at `μ = λ²` makes the second derivatives grow like the
//! level `m`, i.e. like the logarithm of the distance to the vertex. The
//! regular interpolating grid has exactly that (its `¼` in mode 0 is such a
//! block: the 4-point scheme is `C^{2−ε}`, not C2, and reproduces only the
//! quadrics, which miss the block's second vector), and so do Li–Ma–Bao's
//! rules in modes 0, 2 and `n − 2`: their curvature is bounded in the sense
//! of the regular scheme's, no better. The test
//! `li_ma_bao_s_quarter_is_defective_as_the_regular_grids` checks it; the
//! verdict does not, and the plot of the ring's Gaussian curvature against
//! the level ([`curvature_by_level`](super::curvature_by_level)) shows it.
//!
//! `μ = λ²` is decided within [`CURVATURE_TOLERANCE`]: the schemes built
//! for it meet it to rounding (Li–Ma–Bao's `¼` is a cluster of nearly
//! defective eigenvalues, which the spectrum reports as their mean, see
//! [`CLUSTER`](super::CLUSTER)).

use serde::Serialize;

use super::{Spectrum, Subdominant};

/// How close `μ` and `λ²` must be for the curvature to count as bounded.
pub const CURVATURE_TOLERANCE: f64 = 1e-6;

/// What the spectrum says of the curvature near the vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CurvatureVerdict {
    /// `μ > λ²`: the curvature grows without bound towards the vertex.
    Unbounded,
    /// `μ = λ²`: the curvature stays bounded.
    Bounded,
    /// `μ < λ²`: the curvature tends to zero at the vertex (a flat spot).
    Zero,
}

impl CurvatureVerdict {
    /// `μ` against `λ²`, equal within `tolerance`.
    pub fn of(mu: f64, lambda_squared: f64, tolerance: f64) -> CurvatureVerdict {
        if (mu - lambda_squared).abs() <= tolerance {
            CurvatureVerdict::Bounded
        } else if mu > lambda_squared {
            CurvatureVerdict::Unbounded
        } else {
            CurvatureVerdict::Zero
        }
    }

    /// The id used in JSON and on the command line.
    pub fn id(self) -> &'static str {
        match self {
            CurvatureVerdict::Unbounded => "unbounded",
            CurvatureVerdict::Bounded => "bounded",
            CurvatureVerdict::Zero => "zero",
        }
    }

    /// The verdict in a sentence.
    pub fn sentence(self) -> &'static str {
        match self {
            CurvatureVerdict::Unbounded => {
                "curvature unbounded: μ > λ², so it grows by μ/λ² with every level towards the vertex"
            }
            CurvatureVerdict::Bounded => {
                "curvature bounded: μ = λ², as at a regular vertex of a C2 scheme"
            }
            CurvatureVerdict::Zero => {
                "curvature zero at the vertex: μ < λ², so every surface is flat there"
            }
        }
    }
}

/// `μ`, `λ²` and the verdict (`curvature` in the JSON report).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Curvature {
    /// The largest modulus after 1 and the subdominant pair.
    pub mu: f64,
    /// The square of the subdominant eigenvalue's modulus.
    pub lambda_squared: f64,
    /// `μ` against `λ²`.
    pub verdict: CurvatureVerdict,
    /// `μ/λ²`: the factor by which the curvature grows a level.
    pub ratio: f64,
    /// The rotational modes in which `μ` occurs (ascending, with repeats).
    pub mu_modes: Vec<usize>,
}

impl Curvature {
    /// The verdict on `spectrum` with its subdominant pair.
    pub fn of(spectrum: &Spectrum, subdominant: &Subdominant) -> Curvature {
        let lambda = subdominant.lambda1.modulus;
        let mu = subdominant.lambda3.modulus;
        let lambda_squared = lambda * lambda;
        let verdict = CurvatureVerdict::of(mu, lambda_squared, CURVATURE_TOLERANCE);
        let mut mu_modes: Vec<usize> = spectrum
            .eigenvalues
            .iter()
            .filter(|e| (e.modulus - mu).abs() <= CURVATURE_TOLERANCE)
            .map(|e| e.frequency)
            .collect();
        mu_modes.sort_unstable();
        Curvature {
            mu,
            lambda_squared,
            verdict,
            ratio: if lambda_squared > 0.0 {
                mu / lambda_squared
            } else {
                f64::INFINITY
            },
            mu_modes,
        }
    }
}

#[cfg(test)]
mod tests {
    // Published numbers are written as the papers print them.
    #![allow(clippy::unreadable_literal)]

    use super::*;
    use crate::subdivision::analysis::test_support::{catmull_clark_lambda, params};
    use crate::subdivision::analysis::{analyse, local_matrix, spectrum};
    use crate::subdivision::rules::{Preset, li_ma_bao};
    use crate::subdivision::{Params, RuleSet, Scheme};

    /// How many independent vectors `(B − ¼)^power` sends to zero, for
    /// mode `k`'s block of `S`: the smallest singular values below 1e-10
    /// (the others are above 1e-3 in every case tested).
    fn nullity(n: usize, preset: Preset, k: usize, power: u32) -> usize {
        use nalgebra::{Complex, DMatrix};
        let m = local_matrix(n, &params(Scheme::Interpolating, preset)).unwrap();
        let block = &super::super::spectrum::fourier_blocks(&m)[k];
        let size = block.nrows();
        let shifted =
            block - DMatrix::<Complex<f64>>::identity(size, size) * Complex::new(0.25, 0.0);
        let mut power_of = shifted.clone();
        for _ in 1..power {
            power_of = &power_of * &shifted;
        }
        let values = power_of.svd(false, false).singular_values;
        assert!(
            values.iter().all(|&v| !(1e-10..=1e-3).contains(&v)),
            "{values}"
        );
        values.iter().filter(|&&v| v < 1e-10).count()
    }

    /// The `¼` of mode 0 is a Jordan block of size 2 at the regular grid
    /// and for Li–Ma–Bao (and in mode 2 for Li–Ma–Bao at 5 and 8): one
    /// eigenvector, two generalised ones.
    #[test]
    fn li_ma_bao_s_quarter_is_defective_as_the_regular_grids() {
        for (n, preset, k) in [
            (4, Preset::Exam, 0),
            (3, Preset::LiMaBao, 0),
            (5, Preset::LiMaBao, 0),
            (5, Preset::LiMaBao, 2),
            (8, Preset::LiMaBao, 0),
            (8, Preset::LiMaBao, 2),
        ] {
            assert_eq!(nullity(n, preset, k, 1), 1, "valence {n} mode {k}");
            assert_eq!(nullity(n, preset, k, 2), 2, "valence {n} mode {k}");
        }
    }

    fn close(what: &str, got: f64, want: f64, tol: f64) {
        assert!(
            (got - want).abs() <= tol,
            "{what}: {got} vs {want} (off by {:e}, allowed {tol:e})",
            (got - want).abs()
        );
    }

    /// Kobbelt's scheme at ω = 1 (his virtual point and face points from the
    /// edge points): λ1 as an independent implementation of his rules gives
    /// it, and at valence 5 a μ above λ², so curvature is unbounded there.
    #[test]
    fn kobbelt_has_unbounded_curvature_at_valence_five() {
        let p = params(Scheme::Interpolating, Preset::Kobbelt { omega: 1.0 });
        for (n, lambda) in [(3, 0.437821), (5, 0.527861), (6, 0.542583), (8, 0.556882)] {
            let a = analyse(n, &p).unwrap();
            close(
                &format!("λ1 at n={n}"),
                a.subdominant.lambda1.re,
                lambda,
                5e-7,
            );
        }
        let a = analyse(5, &p).unwrap();
        close("μ", a.curvature.mu, 0.375063, 5e-7);
        close("λ²", a.curvature.lambda_squared, 0.278638, 5e-7);
        assert_eq!(a.curvature.verdict, CurvatureVerdict::Unbounded);
        assert!(a.curvature.ratio > 1.3, "{}", a.curvature.ratio);
    }

    /// Catmull–Clark at valence 5: the saddle mode's μ = 0.340107 exceeds
    /// λ² = 0.302487 (λ from the closed form), the well-known unbounded
    /// curvature of Catmull–Clark (Peters & Reif 2008, ch. 7); at valence 4
    /// (the bicubic B-spline) μ = ¼ = λ².
    #[test]
    fn catmull_clark_curvature() {
        let p = params(Scheme::CatmullClark, Preset::Exam);
        let a = analyse(5, &p).unwrap();
        close("μ", a.curvature.mu, 0.340107, 5e-7);
        close(
            "λ²",
            a.curvature.lambda_squared,
            catmull_clark_lambda(5).powi(2),
            1e-12,
        );
        close("λ² (published)", a.curvature.lambda_squared, 0.302487, 5e-7);
        assert_eq!(a.curvature.verdict, CurvatureVerdict::Unbounded);
        // The saddle: modes 2 and 3 = n − 2.
        assert_eq!(a.curvature.mu_modes, vec![2, 3]);
        let regular = analyse(4, &p).unwrap();
        close("μ at n=4", regular.curvature.mu, 0.25, 1e-9);
        assert_eq!(regular.curvature.verdict, CurvatureVerdict::Bounded);
    }

    /// `OpenSubdiv` 3's limit-tangent table (`efTable` in
    /// `opensubdiv/far/catmarkPatchBuilder.cpp`) stores `1/(nλ)` for
    /// Catmull–Clark; our λ(n) from `S` meets it and the closed form.
    #[test]
    fn catmull_clark_lambda_meets_opensubdiv_table() {
        #[allow(
            clippy::excessive_precision,
            reason = "the table's digits as OpenSubdiv prints them"
        )]
        const EF_TABLE: [f64; 17] = [
            0.0,
            0.0,
            0.0,
            8.128_157_290_637_231_2e-1,
            0.5,
            3.636_440_632_914_280_1e-1,
            2.875_137_970_607_708_5e-1,
            2.386_878_668_585_167_8e-1,
            2.045_436_419_075_609_7e-1,
            1.792_290_395_806_115_9e-1,
            1.596_573_707_998_625_3e-1,
            1.440_423_344_301_130_2e-1,
            1.312_756_841_588_301_7e-1,
            1.206_317_221_267_584_1e-1,
            1.116_143_750_667_693e-1,
            1.038_724_551_611_427_4e-1,
            9.715_001_909_072_483_5e-2,
        ];
        let p = params(Scheme::CatmullClark, Preset::Exam);
        for (n, ef) in EF_TABLE.iter().enumerate().skip(3) {
            let s = spectrum(&local_matrix(n, &p).unwrap()).unwrap();
            let lambda = s.lambda(1).unwrap().re;
            close(
                &format!("n={n}: OpenSubdiv"),
                lambda,
                1.0 / (n as f64 * ef),
                1e-12,
            );
            close(
                &format!("n={n}: closed form"),
                lambda,
                catmull_clark_lambda(n),
                1e-12,
            );
        }
    }

    /// Li, Ma & Bao (2005) claim C1 and bounded curvature at every valence,
    /// with the regular spectrum: λ = ½ double and μ = ¼ = λ². Their ¼ is a
    /// cluster of nearly defective eigenvalues, which the spectrum reports
    /// by its mean; μ is compared to 1e-5.
    #[test]
    fn li_ma_bao_has_the_regular_spectrum() {
        let p = params(Scheme::Interpolating, Preset::LiMaBao);
        for n in [3, 5, 6, 8, 12] {
            let a = analyse(n, &p).unwrap();
            let s = &a.subdominant;
            close(&format!("λ1 at n={n}"), s.lambda1.re, 0.5, 1e-9);
            close(&format!("λ2 at n={n}"), s.lambda2.re, 0.5, 1e-9);
            assert!(s.lambda1.is_real() && s.lambda2.is_real());
            close(&format!("μ at n={n}"), a.curvature.mu, 0.25, 1e-5);
            assert!(a.c1(), "n={n}: {}", a.verdict);
            assert_eq!(a.curvature.verdict, CurvatureVerdict::Bounded, "n={n}");
        }
    }

    /// At valence 4 the two virtual points are the real opposite vertices,
    /// so on a mesh of valence-4 vertices Li–Ma–Bao is the regular 4-point
    /// surface.
    #[test]
    fn li_ma_bao_at_valence_four_is_the_regular_rule() {
        let rule = li_ma_bao(4);
        let unit = |i: usize| {
            (0..4)
                .map(|j| f64::from(u8::from(i == j)))
                .collect::<Vec<_>>()
        };
        for (got, want) in [
            (&rule.straight.q, unit(2)),
            (&rule.straight.r, vec![0.0; 4]),
            (&rule.diagonal.q, vec![0.0; 4]),
            (&rule.diagonal.r, unit(2)),
        ] {
            for (g, w) in got.iter().zip(&want) {
                close("weight", *g, *w, 1e-14);
            }
        }
        close("centre", rule.straight.centre, 0.0, 1e-14);
        close("centre", rule.diagonal.centre, 0.0, 1e-14);
        for n in 3..=16 {
            let r = li_ma_bao(n);
            close("straight sum", r.straight.sum(), 1.0, 1e-12);
            close("diagonal sum", r.diagonal.sum(), 1.0, 1e-12);
        }
    }

    /// The verdict follows μ against λ² on each side of the tolerance.
    #[test]
    fn the_verdict_reads_mu_against_lambda_squared() {
        let mut p = Params {
            rules: RuleSet::preset(Preset::LiMaBao),
            ..Params::default()
        };
        let bounded = analyse(5, &p).unwrap();
        assert_eq!(bounded.curvature.verdict, CurvatureVerdict::Bounded);
        p.rules = RuleSet::preset(Preset::Exam);
        let exam = analyse(5, &p).unwrap();
        let c = &exam.curvature;
        // The exam's proposal at valence 5: μ = 0.377720 > λ² = 0.234165.
        close("μ", c.mu, 0.377720, 5e-7);
        close("λ²", c.lambda_squared, 0.234165, 5e-7);
        assert_eq!(c.verdict, CurvatureVerdict::Unbounded);
        // The regular grid: μ = ¼ = λ².
        let grid = analyse(4, &p).unwrap();
        assert_eq!(grid.curvature.verdict, CurvatureVerdict::Bounded);
        let json = serde_json::to_value(&exam).unwrap();
        assert_eq!(json["curvature"]["mu"], c.mu);
        assert_eq!(json["curvature"]["lambda_squared"], c.lambda_squared);
        assert_eq!(json["curvature"]["verdict"], c.verdict.id());
    }
}
