//! Reif's conditions for a C1 limit surface at the vertex.

use serde::Serialize;

/// Largest deviation of a row sum from 1 that still counts as affine.
pub const AFFINE_TOLERANCE: f64 = 1e-9;

/// Reif's conditions, each on its own.
// Four independent yes/no answers are what this struct is for.
#[allow(clippy::struct_excessive_bools)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Conditions {
    /// Rows sum to 1 and 1 is the simple dominant eigenvalue.
    pub affine: bool,
    /// `λ1 = λ2` real, positive, with two eigenvectors.
    pub subdominant_real_double: bool,
    /// `|λ2| > |λ3|`.
    pub dominant_gap: bool,
    /// The characteristic map's net is regular and one-to-one.
    pub characteristic_map_regular: bool,
}

impl Conditions {
    /// All four hold.
    pub fn all(self) -> bool {
        self.affine
            && self.subdominant_real_double
            && self.dominant_gap
            && self.characteristic_map_regular
    }
}

/// A sentence per condition: what was found, and on failure what it looks
/// like on the surface.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Explanations {
    /// For [`Conditions::affine`].
    pub affine: String,
    /// For [`Conditions::subdominant_real_double`].
    pub subdominant_real_double: String,
    /// For [`Conditions::dominant_gap`].
    pub dominant_gap: String,
    /// For [`Conditions::characteristic_map_regular`].
    pub characteristic_map_regular: String,
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_cmp)]

    use std::f64::consts::TAU;

    use crate::subdivision::Scheme;
    use crate::subdivision::analysis::test_support::{every_params, params};
    use crate::subdivision::analysis::{
        MAX_VALENCE, MIN_VALENCE, analyse, analyse_matrix, local_matrix,
    };
    use crate::subdivision::rules::Preset;

    #[test]
    fn every_preset_has_eigenvalue_one_with_the_constant_eigenvector() {
        for p in every_params().into_iter().chain([params(
            Scheme::Interpolating,
            Preset::Kobbelt { omega: 0.3 },
        )]) {
            for n in MIN_VALENCE..=MAX_VALENCE {
                let m = local_matrix(n, &p).unwrap();
                assert!(m.row_sum_error() < 1e-12, "{p:?} n={n}");
                let ones = vec![1.0; m.size()];
                assert!(
                    m.apply(&ones)
                        .unwrap()
                        .iter()
                        .all(|x| (x - 1.0).abs() < 1e-12)
                );
                let a = analyse_matrix(&m, &p).unwrap();
                let l0 = a.spectrum.lambda(0).unwrap();
                assert!(
                    (l0.re - 1.0).abs() < 1e-9 && l0.im.abs() < 1e-9,
                    "{p:?} n={n}"
                );
                assert_eq!(l0.frequency, 0);
                assert!(
                    a.conditions.affine,
                    "{p:?} n={n}: {}",
                    a.explanations.affine
                );
            }
        }
    }

    #[test]
    fn weights_that_do_not_sum_to_one_are_not_affine() {
        let mut p = params(Scheme::Interpolating, Preset::Exam);
        p.rules.entries.get_mut(&5).unwrap().straight.q[2] += 0.1;
        assert_eq!(p.rules.id(), "custom");
        let a = analyse(5, &p).unwrap();
        assert!(!a.conditions.affine);
        assert!(a.row_sum_error > 1e-3);
        assert!(a.explanations.affine.contains("do not sum to 1"));
        assert!(!a.c1);
        assert!(a.verdict.starts_with("Not C1"), "{}", a.verdict);
        assert!(a.verdict.contains("affine invariance"), "{}", a.verdict);
        // Valences without the broken entry are untouched.
        assert!(analyse(6, &p).unwrap().conditions.affine);
    }

    #[test]
    fn a_map_that_wraps_twice_is_reported() {
        // A straight stencil that amplifies the second rotational mode
        // (weights 1/6 − ½cos(4πi/6), summing to 1): λ1 comes from mode 2,
        // real and double with a gap, but the map winds twice.
        let mut p = params(Scheme::Interpolating, Preset::Exam);
        let rule = p.rules.entries.get_mut(&6).unwrap();
        for (i, w) in rule.straight.q.iter_mut().enumerate() {
            *w = 1.0 / 6.0 - 0.5 * (2.0 * TAU * i as f64 / 6.0).cos();
        }
        let a = analyse(6, &p).unwrap();
        assert_eq!(a.subdominant.lambda1.frequency, 2);
        let c = a.conditions;
        assert!(
            c.affine && c.subdominant_real_double && c.dominant_gap,
            "{c:?}"
        );
        assert!(!c.characteristic_map_regular);
        assert_eq!(a.characteristic_map.check.winding, 2);
        assert!(
            a.explanations
                .characteristic_map_regular
                .contains("winds 2 times")
        );
        assert!(!a.c1);
        assert!(
            a.verdict
                .starts_with("Not C1 by Reif's criterion: it lacks a regular")
        );
    }
}
