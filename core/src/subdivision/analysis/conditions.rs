//! Reif's conditions for a C1 limit surface at the vertex, each a typed
//! verdict with the numbers it was decided on. The sentences the app and
//! the command line show are their [`Display`](fmt::Display): what was
//! found, and on failure what it looks like on the surface.

use std::fmt;

use serde::{Serialize, Serializer};

use super::characteristic_map::{CharacteristicMap, MapCheck};
use super::eigen::Subdominant;
use super::spectrum::{C64, Eigenvalue, Spectrum, TOLERANCE};

/// Largest deviation of a row sum from 1 that still counts as affine.
pub const AFFINE_TOLERANCE: f64 = 1e-9;

/// One of Reif's four conditions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Condition {
    /// [`Affine`].
    Affine,
    /// [`SubdominantRealDouble`].
    SubdominantRealDouble,
    /// [`DominantGap`].
    DominantGap,
    /// [`CharacteristicMapRegular`].
    CharacteristicMapRegular,
}

impl Condition {
    /// All four, in the order they are checked and shown.
    pub const ALL: [Condition; 4] = [
        Condition::Affine,
        Condition::SubdominantRealDouble,
        Condition::DominantGap,
        Condition::CharacteristicMapRegular,
    ];

    /// The key of the condition in the JSON report (`affine`, …).
    pub fn id(self) -> &'static str {
        match self {
            Condition::Affine => "affine",
            Condition::SubdominantRealDouble => "subdominant_real_double",
            Condition::DominantGap => "dominant_gap",
            Condition::CharacteristicMapRegular => "characteristic_map_regular",
        }
    }

    /// What a surface that fails it lacks, as the verdict names it.
    pub fn lacking(self) -> &'static str {
        match self {
            Condition::Affine => "affine invariance",
            Condition::SubdominantRealDouble => "a real double subdominant eigenvalue",
            Condition::DominantGap => "a dominant gap",
            Condition::CharacteristicMapRegular => "a regular characteristic map",
        }
    }
}

/// `λ` as the sentences write it: `0.500000`, or `0.1 + 0.2i` to six places.
fn fmt_z(e: Eigenvalue) -> String {
    if e.is_real() {
        format!("{:.6}", e.re)
    } else {
        let sign = if e.im < 0.0 { '−' } else { '+' };
        format!("{:.6} {sign} {:.6}i", e.re, e.im.abs())
    }
}

/// **Affine**: the rows of `S` sum to 1 and 1 is its simple dominant
/// eigenvalue.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Affine {
    /// Largest deviation of a row sum of `S` from 1.
    pub row_sum_error: f64,
    /// `λ0`, the dominant eigenvalue.
    pub lambda0: Eigenvalue,
    /// How often `λ0` occurs (algebraic multiplicity).
    pub lambda0_multiplicity: usize,
    /// `|λ1|`.
    pub lambda1_modulus: f64,
}

/// Why [`Affine`] fails.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AffineFault {
    /// A row of `S` does not sum to 1 (within [`AFFINE_TOLERANCE`]).
    RowSums,
    /// The rows sum to 1, but 1 is not a simple eigenvalue larger than all
    /// others in modulus.
    NotSimpleDominant,
}

impl Affine {
    /// Every row sums to 1 within [`AFFINE_TOLERANCE`].
    pub fn rows_sum_to_one(&self) -> bool {
        self.row_sum_error < AFFINE_TOLERANCE
    }

    /// `λ0 = 1`, simple, and `|λ1| < 1` (within [`TOLERANCE`]).
    pub fn one_is_simple_dominant(&self) -> bool {
        (self.lambda0.z() - C64::new(1.0, 0.0)).norm() < TOLERANCE
            && self.lambda0_multiplicity == 1
            && self.lambda1_modulus < 1.0 - TOLERANCE
    }

    /// Why it fails, or `None` when it holds.
    pub fn fault(&self) -> Option<AffineFault> {
        if !self.rows_sum_to_one() {
            Some(AffineFault::RowSums)
        } else if !self.one_is_simple_dominant() {
            Some(AffineFault::NotSimpleDominant)
        } else {
            None
        }
    }

    /// The condition holds.
    pub fn holds(&self) -> bool {
        self.fault().is_none()
    }
}

impl fmt::Display for Affine {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.fault() {
            None => f.write_str(
                "every row of S sums to 1, so the constant vector is an eigenvector for 1, and 1 \
                 is the single largest eigenvalue: the surface moves with the mesh and the \
                 neighbourhood converges to one point",
            ),
            Some(AffineFault::RowSums) => write!(
                f,
                "the rows of S do not sum to 1 (off by up to {:.3e}): some stencil's weights do \
                 not add up to 1, so the surface does not move with the mesh; moving the mesh \
                 away from the origin pulls the vertex towards or away from the origin",
                self.row_sum_error
            ),
            Some(AffineFault::NotSimpleDominant) => write!(
                f,
                "the rows sum to 1, but 1 is not the single dominant eigenvalue (largest |λ| = \
                 {:.6}, next {:.6}): the neighbourhood does not shrink to one point, the surface \
                 near the vertex blows up or does not settle",
                self.lambda0.modulus, self.lambda1_modulus
            ),
        }
    }
}

/// **Subdominant real double**: `λ1 = λ2` is real and positive with two
/// independent eigenvectors.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SubdominantRealDouble {
    /// `λ1`.
    pub lambda1: Eigenvalue,
    /// `λ2`.
    pub lambda2: Eigenvalue,
    /// Independent eigenvectors found for the pair: 2, or 1 when `λ1 = λ2`
    /// inside one rotational mode has a single eigenvector (a Jordan block).
    pub eigenvectors: usize,
}

/// Why [`SubdominantRealDouble`] fails.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SubdominantFault {
    /// `λ1` or `λ2` is not real: the surface spirals into the vertex.
    Complex,
    /// `λ1 ≠ λ2`: a crease or ridge.
    Distinct,
    /// `λ1 = λ2 ≤ 0`: the ring flips from level to level.
    NotPositive,
    /// `λ1 = λ2` has one eigenvector only.
    Defective,
}

impl SubdominantRealDouble {
    /// Why it fails, or `None` when it holds.
    pub fn fault(&self) -> Option<SubdominantFault> {
        let (l1, l2) = (self.lambda1, self.lambda2);
        if !(l1.is_real() && l2.is_real()) {
            Some(SubdominantFault::Complex)
        } else if (l1.z() - l2.z()).norm() >= TOLERANCE {
            Some(SubdominantFault::Distinct)
        } else if l1.re <= TOLERANCE {
            Some(SubdominantFault::NotPositive)
        } else if self.eigenvectors < 2 {
            Some(SubdominantFault::Defective)
        } else {
            None
        }
    }

    /// The condition holds.
    pub fn holds(&self) -> bool {
        self.fault().is_none()
    }
}

impl fmt::Display for SubdominantRealDouble {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (l1, l2) = (self.lambda1, self.lambda2);
        match self.fault() {
            None => write!(
                f,
                "λ1 = λ2 = {:.6} is real and double: the tangent directions shrink at the same \
                 rate without turning",
                l1.re
            ),
            Some(SubdominantFault::Complex) => write!(
                f,
                "λ1 = {}, λ2 = {} are complex: the ring around the vertex turns a little at \
                 every level, so the surface spirals (twists) into the vertex",
                fmt_z(l1),
                fmt_z(l2)
            ),
            Some(SubdominantFault::Distinct) => write!(
                f,
                "λ1 = {} and λ2 = {} differ: one tangent direction shrinks faster than the \
                 other, the rings flatten into ever thinner ellipses and the surface forms a \
                 crease or ridge through the vertex",
                fmt_z(l1),
                fmt_z(l2)
            ),
            Some(SubdominantFault::NotPositive) => write!(
                f,
                "λ1 = λ2 = {} is not positive: the ring around the vertex flips (or vanishes) \
                 from level to level, the surface oscillates around the vertex",
                fmt_z(l1)
            ),
            Some(SubdominantFault::Defective) => write!(
                f,
                "λ1 = λ2 = {} has only one eigenvector (a Jordan block): the tangent plane is \
                 not spanned, the surface is not smooth at the vertex",
                fmt_z(l1)
            ),
        }
    }
}

/// **Dominant gap**: the subdominant pair strictly dominates the rest,
/// `|λ2| > |λ3|` by more than [`TOLERANCE`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DominantGap {
    /// `|λ2|`.
    pub lambda2_modulus: f64,
    /// `|λ3|`, the largest of the rest.
    pub lambda3_modulus: f64,
}

impl DominantGap {
    /// The condition holds.
    pub fn holds(&self) -> bool {
        self.lambda2_modulus - self.lambda3_modulus > TOLERANCE
    }
}

impl fmt::Display for DominantGap {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.holds() {
            write!(
                f,
                "|λ2| = {:.6} > |λ3| = {:.6}: everything but the tangent plane vanishes faster, \
                 so the surface flattens into a plane at the vertex",
                self.lambda2_modulus, self.lambda3_modulus
            )
        } else {
            write!(
                f,
                "|λ3| = {:.6} is not smaller than |λ2| = {:.6}: a third direction shrinks as \
                 slowly as the tangent ones, so the neighbourhood does not flatten into a plane; \
                 the surface has a kink or a cone-like point at the vertex",
                self.lambda3_modulus, self.lambda2_modulus
            )
        }
    }
}

/// A quad of the characteristic map that folds over or is not convex.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct FoldedQuad {
    /// Its index in [`CharacteristicMap::quads`].
    pub quad: usize,
    /// Its sector.
    pub sector: usize,
    /// Its ring (1 for the quads at the vertex).
    pub ring: usize,
}

/// **Characteristic map regular**: the net laid out by the two subdominant
/// eigenvectors has every quad strictly convex with one orientation, and its
/// outer ring is a simple loop winding once around the centre.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CharacteristicMapRegular {
    /// The numerical check of the map.
    pub check: MapCheck,
    /// Quads of the map.
    pub quads: usize,
    /// The first quad in [`MapCheck::folded_quads`], with where it lies.
    pub first_fold: Option<FoldedQuad>,
}

/// Why [`CharacteristicMapRegular`] fails.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MapFault {
    /// The eigenvectors do not span a plane.
    Degenerate,
    /// The outer ring winds this often around the centre, not once.
    Winding(i64),
    /// Quads fold over or are not convex.
    Folded {
        /// How many.
        count: usize,
        /// The first of them.
        first: FoldedQuad,
    },
    /// The outer ring crosses itself.
    OuterRingCrosses,
}

impl CharacteristicMapRegular {
    /// The verdict on `map`.
    #[expect(
        clippy::expect_used,
        reason = "the map has one site per quad, and folded quads are quads of the map"
    )]
    pub(super) fn of(map: &CharacteristicMap) -> CharacteristicMapRegular {
        let first_fold = map.check.folded_quads.first().map(|&quad| {
            let &(sector, ring) = map
                .quad_sites
                .get(quad)
                .expect("one site per quad of the map");
            FoldedQuad { quad, sector, ring }
        });
        CharacteristicMapRegular {
            check: map.check.clone(),
            quads: map.quads.len(),
            first_fold,
        }
    }

    /// Why it fails, or `None` when it holds.
    pub fn fault(&self) -> Option<MapFault> {
        let check = &self.check;
        if check.holds() {
            None
        } else if check.degenerate {
            Some(MapFault::Degenerate)
        } else if check.winding != 1 {
            Some(MapFault::Winding(check.winding))
        } else if let Some(first) = self.first_fold {
            Some(MapFault::Folded {
                count: check.folded_quads.len(),
                first,
            })
        } else {
            Some(MapFault::OuterRingCrosses)
        }
    }

    /// The condition holds.
    pub fn holds(&self) -> bool {
        self.fault().is_none()
    }
}

impl fmt::Display for CharacteristicMapRegular {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.fault() {
            None => write!(
                f,
                "the characteristic map (the neighbourhood laid out by the two subdominant \
                 eigenvectors) is regular and one-to-one: its {} quads keep their orientation \
                 and the outer ring winds once around the centre without crossing itself",
                self.quads
            ),
            Some(MapFault::Degenerate) => f.write_str(
                "the two subdominant eigenvectors do not span a plane (the characteristic map \
                 collapses onto a line or a point): there is no tangent plane, the surface has a \
                 crease or a point at the vertex",
            ),
            Some(MapFault::Winding(winding)) => write!(
                f,
                "the characteristic map's outer ring winds {winding} times around the centre \
                 instead of once: the surface wraps around the vertex more than once (or not at \
                 all), it overlaps itself there"
            ),
            Some(MapFault::Folded { count, first }) => write!(
                f,
                "{count} of the characteristic map's {} quads fold over or are not convex \
                 (first: ring {}, sector {}): the map is not regular, the surface creases or \
                 folds near the vertex",
                self.quads, first.ring, first.sector
            ),
            Some(MapFault::OuterRingCrosses) => f.write_str(
                "the characteristic map's outer ring crosses itself: the map is not one-to-one, \
                 the surface overlaps itself near the vertex",
            ),
        }
    }
}

/// Reif's four conditions at one vertex, each with its numbers. Its
/// [`Display`](fmt::Display) is the verdict in words ("C1 conditions hold: …"
/// or "Not C1 by Reif's criterion: it lacks …").
///
/// In the JSON report it is written as the fields `conditions` (a boolean
/// per condition, [`Conditions`]), `explanations` (a sentence per condition,
/// [`Explanations`]), `c1` and `verdict` (the words), and `condition_numbers`
/// (the four conditions with their numbers).
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// Valence of the vertex.
    pub valence: usize,
    /// Rows sum to 1 and 1 is the simple dominant eigenvalue.
    pub affine: Affine,
    /// `λ1 = λ2` real, positive, with two eigenvectors.
    pub subdominant_real_double: SubdominantRealDouble,
    /// `|λ2| > |λ3|`.
    pub dominant_gap: DominantGap,
    /// The characteristic map's net is regular and one-to-one.
    pub characteristic_map_regular: CharacteristicMapRegular,
}

impl Verdict {
    /// The verdict on the analysis of a vertex of `valence`: `S`'s largest
    /// row sum error, its spectrum, subdominant pair and characteristic map.
    pub(super) fn of(
        valence: usize,
        row_sum_error: f64,
        spectrum: &Spectrum,
        subdominant: &Subdominant,
        map: &CharacteristicMap,
    ) -> Verdict {
        let [lambda0, lambda1, ..] = spectrum.leading();
        Verdict {
            valence,
            affine: Affine {
                row_sum_error,
                lambda0,
                lambda0_multiplicity: spectrum.lambda0_multiplicity(),
                lambda1_modulus: lambda1.modulus,
            },
            subdominant_real_double: SubdominantRealDouble {
                lambda1,
                lambda2: subdominant.lambda2,
                eigenvectors: if subdominant.independent { 2 } else { 1 },
            },
            dominant_gap: DominantGap {
                lambda2_modulus: subdominant.lambda2.modulus,
                lambda3_modulus: subdominant.lambda3.modulus,
            },
            characteristic_map_regular: CharacteristicMapRegular::of(map),
        }
    }

    /// Whether `condition` holds.
    pub fn holds_for(&self, condition: Condition) -> bool {
        match condition {
            Condition::Affine => self.affine.holds(),
            Condition::SubdominantRealDouble => self.subdominant_real_double.holds(),
            Condition::DominantGap => self.dominant_gap.holds(),
            Condition::CharacteristicMapRegular => self.characteristic_map_regular.holds(),
        }
    }

    /// All four hold: by Reif's criterion the surface is C1 at the vertex.
    pub fn holds(&self) -> bool {
        Condition::ALL.into_iter().all(|c| self.holds_for(c))
    }

    /// The conditions that fail, in order.
    pub fn failed(&self) -> Vec<Condition> {
        Condition::ALL
            .into_iter()
            .filter(|&c| !self.holds_for(c))
            .collect()
    }

    /// The sentence for `condition`.
    pub fn explanation(&self, condition: Condition) -> String {
        match condition {
            Condition::Affine => self.affine.to_string(),
            Condition::SubdominantRealDouble => self.subdominant_real_double.to_string(),
            Condition::DominantGap => self.dominant_gap.to_string(),
            Condition::CharacteristicMapRegular => self.characteristic_map_regular.to_string(),
        }
    }

    /// A yes or no per condition.
    pub fn conditions(&self) -> Conditions {
        Conditions {
            affine: self.affine.holds(),
            subdominant_real_double: self.subdominant_real_double.holds(),
            dominant_gap: self.dominant_gap.holds(),
            characteristic_map_regular: self.characteristic_map_regular.holds(),
        }
    }

    /// A sentence per condition.
    pub fn explanations(&self) -> Explanations {
        Explanations {
            affine: self.affine.to_string(),
            subdominant_real_double: self.subdominant_real_double.to_string(),
            dominant_gap: self.dominant_gap.to_string(),
            characteristic_map_regular: self.characteristic_map_regular.to_string(),
        }
    }
}

fn capitalised(text: &str) -> String {
    let mut chars = text.chars();
    chars
        .next()
        .map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let failed = self.failed();
        let Some(&first) = failed.first() else {
            return write!(
                f,
                "C1 conditions hold: by Reif's criterion the limit surface is smooth (C1) at a \
                 vertex of valence {} (λ1 = {:.6}).",
                self.valence, self.subdominant_real_double.lambda1.re
            );
        };
        let names: Vec<&str> = failed.iter().map(|c| c.lacking()).collect();
        write!(
            f,
            "Not C1 by Reif's criterion: it lacks {}. {}.",
            names.join(", "),
            capitalised(&self.explanation(first))
        )
    }
}

/// Reif's conditions as yes or no, as the JSON report's `conditions` has them.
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

/// A sentence per condition, as the JSON report's `explanations` has them:
/// what was found, and on failure what it looks like on the surface.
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

/// The four conditions with their numbers, as the JSON report's
/// `condition_numbers` has them.
#[derive(Serialize)]
struct ConditionNumbers<'a> {
    affine: &'a Affine,
    subdominant_real_double: &'a SubdominantRealDouble,
    dominant_gap: &'a DominantGap,
    characteristic_map_regular: &'a CharacteristicMapRegular,
}

/// What a [`Verdict`] writes into the report.
#[derive(Serialize)]
struct VerdictFields<'a> {
    conditions: Conditions,
    explanations: Explanations,
    c1: bool,
    verdict: String,
    condition_numbers: ConditionNumbers<'a>,
}

impl Serialize for Verdict {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        VerdictFields {
            conditions: self.conditions(),
            explanations: self.explanations(),
            c1: self.holds(),
            verdict: self.to_string(),
            condition_numbers: ConditionNumbers {
                affine: &self.affine,
                subdominant_real_double: &self.subdominant_real_double,
                dominant_gap: &self.dominant_gap,
                characteristic_map_regular: &self.characteristic_map_regular,
            },
        }
        .serialize(serializer)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_cmp)]

    use std::f64::consts::TAU;

    use super::*;
    use crate::subdivision::Scheme;
    use crate::subdivision::analysis::test_support::{every_params, params};
    use crate::subdivision::analysis::{
        MAX_VALENCE, MIN_VALENCE, analyse, analyse_matrix, local_matrix,
    };
    use crate::subdivision::rules::Preset;

    fn real(re: f64, frequency: usize) -> Eigenvalue {
        Eigenvalue {
            re,
            im: 0.0,
            modulus: re.abs(),
            frequency,
        }
    }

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
                let affine = a.verdict.affine;
                assert_eq!(affine.fault(), None, "{p:?} n={n}: {affine}");
                assert_eq!(affine.lambda0, l0);
                assert_eq!(affine.lambda0_multiplicity, 1);
                assert_eq!(affine.row_sum_error, a.row_sum_error);
            }
        }
    }

    #[test]
    fn weights_that_do_not_sum_to_one_are_not_affine() {
        let mut p = params(Scheme::Interpolating, Preset::Exam);
        p.rules.entries.get_mut(&5).unwrap().straight.q[2] += 0.1;
        assert_eq!(p.rules.id(), "custom");
        let a = analyse(5, &p).unwrap();
        let affine = a.verdict.affine;
        assert_eq!(affine.fault(), Some(AffineFault::RowSums));
        assert!(a.row_sum_error > 1e-3);
        // The face points at the vertex take the straight stencil twice with
        // the weight ab = −(1/16)(9/16): 2 · 0.1 · 9/256 off.
        assert!((affine.row_sum_error - 0.2 * 9.0 / 256.0).abs() < 1e-12);
        assert!(!a.c1());
        // Affine invariance is what the verdict names first.
        assert_eq!(a.verdict.failed().first(), Some(&Condition::Affine));
        let text = a.verdict.to_string();
        assert!(text.starts_with("Not C1"), "{text}");
        assert!(text.contains("affine invariance"), "{text}");
        assert!(affine.to_string().contains("do not sum to 1"));
        // Valences without the broken entry are untouched.
        assert!(analyse(6, &p).unwrap().verdict.affine.holds());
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
        let v = &a.verdict;
        assert_eq!(v.failed(), [Condition::CharacteristicMapRegular]);
        assert_eq!(
            v.characteristic_map_regular.fault(),
            Some(MapFault::Winding(2))
        );
        assert_eq!(a.characteristic_map.check.winding, 2);
        assert!(
            v.characteristic_map_regular
                .to_string()
                .contains("winds 2 times")
        );
        assert!(!a.c1());
        assert!(
            v.to_string()
                .starts_with("Not C1 by Reif's criterion: it lacks a regular")
        );
    }

    #[test]
    fn opposite_only_at_an_even_valence_has_no_gap() {
        // ½ three times (modes 1, 3 and 5), so |λ3| = |λ2|.
        let a = analyse(6, &params(Scheme::Interpolating, Preset::Opposite)).unwrap();
        let v = &a.verdict;
        assert_eq!(v.failed(), [Condition::DominantGap]);
        let gap = v.dominant_gap;
        assert!((gap.lambda2_modulus - 0.5).abs() < 1e-12, "{gap:?}");
        assert!((gap.lambda3_modulus - 0.5).abs() < 1e-12, "{gap:?}");
        assert_eq!(a.subdominant.lambda3.frequency, 3);
        let double = v.subdominant_real_double;
        assert_eq!(double.fault(), None);
        assert_eq!(double.eigenvectors, 2);
        assert!((double.lambda1.re - 0.5).abs() < 1e-12);
        // Odd valences keep their gap.
        assert!(
            analyse(7, &params(Scheme::Interpolating, Preset::Opposite))
                .unwrap()
                .c1()
        );
    }

    #[test]
    fn a_skewed_stencil_gives_a_complex_pair() {
        // An odd, turning part on the straight stencil (still summing to 1).
        let mut p = params(Scheme::Interpolating, Preset::Exam);
        let rule = p.rules.entries.get_mut(&5).unwrap();
        for (i, w) in rule.straight.q.iter_mut().enumerate() {
            *w += 0.3 * (TAU * i as f64 / 5.0).sin();
        }
        rule.diagonal.r[1] += 0.2;
        rule.diagonal.r[2] -= 0.2;
        let a = analyse(5, &p).unwrap();
        let v = &a.verdict;
        assert_eq!(v.failed(), [Condition::SubdominantRealDouble]);
        let double = v.subdominant_real_double;
        assert_eq!(double.fault(), Some(SubdominantFault::Complex));
        let (l1, l2) = (double.lambda1, double.lambda2);
        assert!((l1.re - 0.486_811).abs() < 1e-6 && (l1.im - 0.063_289).abs() < 1e-6);
        assert_eq!((l2.re, l2.im), (l1.re, -l1.im));
        assert_eq!(l1.frequency + l2.frequency, 5);
        assert_eq!(
            double.to_string(),
            "λ1 = 0.486811 + 0.063289i, λ2 = 0.486811 − 0.063289i are complex: the ring \
             around the vertex turns a little at every level, so the surface spirals \
             (twists) into the vertex"
        );
    }

    #[test]
    fn a_stiff_tension_folds_the_map() {
        let mut p = params(Scheme::Interpolating, Preset::Exam);
        p.tension = 0.25;
        let a = analyse(7, &p).unwrap();
        let v = &a.verdict;
        assert_eq!(
            v.failed(),
            [
                Condition::SubdominantRealDouble,
                Condition::DominantGap,
                Condition::CharacteristicMapRegular
            ]
        );
        let map = &v.characteristic_map_regular;
        assert_eq!(map.quads, 63);
        assert_eq!(
            map.fault(),
            Some(MapFault::Folded {
                count: 21,
                first: FoldedQuad {
                    quad: 1,
                    sector: 0,
                    ring: 2
                }
            })
        );
        assert_eq!(map.check, a.characteristic_map.check);
        assert_eq!(
            map.to_string(),
            "21 of the characteristic map's 63 quads fold over or are not convex (first: ring \
             2, sector 0): the map is not regular, the surface creases or folds near the vertex"
        );
    }

    #[test]
    fn the_faults_no_preset_reaches_are_told_apart() {
        let affine = Affine {
            row_sum_error: 0.0,
            lambda0: real(1.0, 0),
            lambda0_multiplicity: 2,
            lambda1_modulus: 1.0,
        };
        assert_eq!(affine.fault(), Some(AffineFault::NotSimpleDominant));
        assert!(affine.rows_sum_to_one() && !affine.one_is_simple_dominant());
        assert_eq!(
            affine.to_string(),
            "the rows sum to 1, but 1 is not the single dominant eigenvalue (largest |λ| = \
             1.000000, next 1.000000): the neighbourhood does not shrink to one point, the \
             surface near the vertex blows up or does not settle"
        );
        let pair = |l1: f64, l2: f64, eigenvectors: usize| SubdominantRealDouble {
            lambda1: real(l1, 1),
            lambda2: real(l2, 1),
            eigenvectors,
        };
        assert_eq!(pair(0.5, 0.5, 2).fault(), None);
        assert_eq!(pair(0.5, 0.4, 2).fault(), Some(SubdominantFault::Distinct));
        assert_eq!(
            pair(-0.5, -0.5, 2).fault(),
            Some(SubdominantFault::NotPositive)
        );
        assert_eq!(pair(0.5, 0.5, 1).fault(), Some(SubdominantFault::Defective));
        assert!(
            pair(0.5, 0.4, 2)
                .to_string()
                .starts_with("λ1 = 0.500000 and λ2 = 0.400000 differ")
        );
        assert!(
            pair(-0.5, -0.5, 2)
                .to_string()
                .starts_with("λ1 = λ2 = -0.500000 is not positive")
        );
        assert!(
            pair(0.5, 0.5, 1)
                .to_string()
                .starts_with("λ1 = λ2 = 0.500000 has only one eigenvector (a Jordan block)")
        );
        let gap = DominantGap {
            lambda2_modulus: 0.5,
            lambda3_modulus: 0.5 - TOLERANCE / 2.0,
        };
        assert!(!gap.holds());
        let map = |degenerate, winding, outer_ring_simple| CharacteristicMapRegular {
            check: MapCheck {
                degenerate,
                folded_quads: Vec::new(),
                winding,
                outer_ring_simple,
            },
            quads: 20,
            first_fold: None,
        };
        assert_eq!(map(false, 1, true).fault(), None);
        assert_eq!(map(true, 1, true).fault(), Some(MapFault::Degenerate));
        assert_eq!(map(true, 0, false).fault(), Some(MapFault::Degenerate));
        assert_eq!(map(false, 0, false).fault(), Some(MapFault::Winding(0)));
        assert_eq!(
            map(false, 1, false).fault(),
            Some(MapFault::OuterRingCrosses)
        );
        assert!(
            map(true, 1, true)
                .to_string()
                .starts_with("the two subdominant eigenvectors do not span a plane")
        );
        assert!(
            map(false, 1, false)
                .to_string()
                .starts_with("the characteristic map's outer ring crosses itself")
        );
    }

    /// The sentences of a vertex that passes, word for word as before the
    /// verdicts were typed (the app and `gfxlab stencil` show them).
    #[test]
    fn the_sentences_of_a_smooth_vertex() {
        let a = analyse(5, &params(Scheme::CatmullClark, Preset::Exam)).unwrap();
        let v = &a.verdict;
        assert!(v.holds() && v.failed().is_empty());
        assert_eq!(
            v.to_string(),
            "C1 conditions hold: by Reif's criterion the limit surface is smooth (C1) at a \
             vertex of valence 5 (λ1 = 0.549988)."
        );
        let e = v.explanations();
        assert_eq!(
            e.affine,
            "every row of S sums to 1, so the constant vector is an eigenvector for 1, and 1 is \
             the single largest eigenvalue: the surface moves with the mesh and the \
             neighbourhood converges to one point"
        );
        assert_eq!(
            e.subdominant_real_double,
            "λ1 = λ2 = 0.549988 is real and double: the tangent directions shrink at the same \
             rate without turning"
        );
        assert_eq!(
            e.dominant_gap,
            "|λ2| = 0.549988 > |λ3| = 0.340107: everything but the tangent plane vanishes \
             faster, so the surface flattens into a plane at the vertex"
        );
        assert_eq!(
            e.characteristic_map_regular,
            "the characteristic map (the neighbourhood laid out by the two subdominant \
             eigenvectors) is regular and one-to-one: its 20 quads keep their orientation and \
             the outer ring winds once around the centre without crossing itself"
        );
        for c in Condition::ALL {
            assert_eq!(v.explanation(c), serde_json::to_value(&e).unwrap()[c.id()]);
        }
    }

    /// The verdict of a vertex that fails: the conditions it lacks, then the
    /// first one's sentence, capitalised.
    #[test]
    fn the_sentences_of_a_vertex_that_fails() {
        let a = analyse(6, &params(Scheme::Interpolating, Preset::Opposite)).unwrap();
        assert_eq!(
            a.verdict.to_string(),
            "Not C1 by Reif's criterion: it lacks a dominant gap. |λ3| = 0.500000 is not smaller \
             than |λ2| = 0.500000: a third direction shrinks as slowly as the tangent ones, so \
             the neighbourhood does not flatten into a plane; the surface has a kink or a \
             cone-like point at the vertex."
        );
        let mut p = params(Scheme::Interpolating, Preset::Exam);
        p.rules.entries.get_mut(&5).unwrap().straight.q[2] += 0.1;
        let a = analyse(5, &p).unwrap();
        assert_eq!(
            a.verdict.failed(),
            [Condition::Affine, Condition::SubdominantRealDouble]
        );
        assert_eq!(
            a.verdict.to_string(),
            "Not C1 by Reif's criterion: it lacks affine invariance, a real double subdominant \
             eigenvalue. The rows of S do not sum to 1 (off by up to 7.031e-3): some stencil's \
             weights do not add up to 1, so the surface does not move with the mesh; moving the \
             mesh away from the origin pulls the vertex towards or away from the origin."
        );
        let c = a.verdict.conditions();
        assert!(!c.affine && !c.subdominant_real_double && c.dominant_gap);
        assert!(c.characteristic_map_regular && !c.all());
    }
}
