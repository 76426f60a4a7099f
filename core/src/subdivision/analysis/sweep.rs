//! Parameter sweeps: the subdominant eigenvalues against one parameter of
//! the rules (Kobbelt's ω, the exam's far share, the tension, one weight).

// Indexing review (the crate denies `clippy::indexing_slicing`): the exam
// share writes `q_1 … q_{v−1}` and `r_1 … r_{v−1}` of stencils made for
// valence `v` (5 or more).
#![allow(clippy::indexing_slicing)]

use std::ops::RangeInclusive;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::layout::check_valence;
use super::{AnalysisError, local_matrix, spectrum};
use crate::parallel;
use crate::subdivision::Params;
use crate::subdivision::rules::{MAX_RULE_VALENCE, Preset, RuleSet, exam_rule};

/// Most samples one [`sweep`] takes.
pub const MAX_SAMPLES: usize = 10_000;

/// Which stencil of a valence's rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StencilPart {
    /// The point straight on beyond the vertex.
    Straight,
    /// The point diagonally beyond it.
    Diagonal,
}

/// One weight of a stencil.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WeightSlot {
    /// The weight on the vertex itself.
    Centre,
    /// The weight on edge neighbour `q_i`.
    Q(usize),
    /// The weight on face-diagonal vertex `r_i`.
    R(usize),
}

/// The parameter a [`sweep`] varies.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "parameter", rename_all = "kebab-case")]
pub enum SweepParameter {
    /// Kobbelt's tension ω: the rules become the Kobbelt preset with that ω.
    KobbeltOmega,
    /// The exam preset's far-neighbour share `t` at the analysed valence
    /// (5 or more): the straight stencil gives `t/(v − 3)` to each of
    /// `q_2 … q_{v−2}` and `(1 − t)/2` to each of `q_1`, `q_{v−1}`; the
    /// diagonal likewise `r_2 … r_{v−2}` and `r_1`, `r_{v−1}`. `t = 1` is the
    /// exam preset; every stencil still sums to 1.
    ExamFarWeight,
    /// The 4-point tension `w`.
    Tension,
    /// One weight of one stencil of the rule for `valence` (only the
    /// analysed valence's entry changes its spectrum).
    Weight {
        /// The rule's valence.
        valence: usize,
        /// Which stencil.
        part: StencilPart,
        /// Which weight.
        slot: WeightSlot,
    },
}

impl SweepParameter {
    /// A name for people.
    pub fn title(self) -> String {
        match self {
            SweepParameter::KobbeltOmega => "Kobbelt's ω".to_owned(),
            SweepParameter::ExamFarWeight => "exam far-neighbour share t".to_owned(),
            SweepParameter::Tension => "tension w".to_owned(),
            SweepParameter::Weight {
                valence,
                part,
                slot,
            } => {
                let part = match part {
                    StencilPart::Straight => "straight",
                    StencilPart::Diagonal => "diagonal",
                };
                let slot = match slot {
                    WeightSlot::Centre => "p".to_owned(),
                    WeightSlot::Q(i) => format!("q_{i}"),
                    WeightSlot::R(i) => format!("r_{i}"),
                };
                format!("valence {valence} {part} weight on {slot}")
            }
        }
    }

    /// The parameter's value in `params` at `valence`, where it has one.
    pub fn current(self, params: &Params, valence: usize) -> Option<f64> {
        match self {
            SweepParameter::KobbeltOmega => match params.rules.base {
                Preset::Kobbelt { omega } => Some(omega),
                _ => None,
            },
            SweepParameter::ExamFarWeight => (valence >= 5).then(|| {
                let rule = params.rules.rule(valence);
                rule.straight.q.iter().take(valence - 1).skip(2).sum()
            }),
            SweepParameter::Tension => Some(params.tension),
            SweepParameter::Weight {
                valence,
                part,
                slot,
            } => {
                let rule = params.rules.rule(valence);
                let st = match part {
                    StencilPart::Straight => &rule.straight,
                    StencilPart::Diagonal => &rule.diagonal,
                };
                match slot {
                    WeightSlot::Centre => Some(st.centre),
                    WeightSlot::Q(i) => st.q.get(i).copied(),
                    WeightSlot::R(i) => st.r.get(i).copied(),
                }
            }
        }
    }

    /// `params` with the parameter set to `value` (at `valence` for the
    /// exam share), checked.
    pub fn apply(
        self,
        params: &Params,
        valence: usize,
        value: f64,
    ) -> Result<Params, AnalysisError> {
        let mut out = params.clone();
        match self {
            SweepParameter::KobbeltOmega => {
                out.rules = RuleSet::preset(Preset::Kobbelt { omega: value });
            }
            SweepParameter::Tension => out.tension = value,
            SweepParameter::ExamFarWeight => {
                if valence < 5 {
                    return Err(SweepError::NoFarNeighbours { valence }.into());
                }
                out.rules.entries.insert(valence, exam_rule(valence, value));
            }
            SweepParameter::Weight {
                valence: v,
                part,
                slot,
            } => {
                if !(3..=MAX_RULE_VALENCE).contains(&v) || v == 4 {
                    return Err(SweepError::NoEditableRule { valence: v }.into());
                }
                let mut rule = out.rules.rule(v);
                let st = match part {
                    StencilPart::Straight => &mut rule.straight,
                    StencilPart::Diagonal => &mut rule.diagonal,
                };
                let target = match slot {
                    WeightSlot::Centre => Some(&mut st.centre),
                    WeightSlot::Q(i) => st.q.get_mut(i),
                    WeightSlot::R(i) => st.r.get_mut(i),
                };
                let Some(target) = target else {
                    return Err(SweepError::NoSuchWeight { valence: v, slot }.into());
                };
                *target = value;
                out.rules.entries.insert(v, rule);
            }
        }
        out.validate()?;
        Ok(out)
    }
}

/// A sweep that cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// The exam share swept at a valence below 5.
    #[error(
        "valence {valence} has no far neighbours (q_2 … q_{{v−2}} is empty); the exam share is \
         swept at valence 5 or more"
    )]
    NoFarNeighbours {
        /// The valence asked for.
        valence: usize,
    },
    /// A weight of a valence that has no rule table entry (4, or out of range).
    #[error("valence {valence} has no editable rule (3 and 5 to {MAX_RULE_VALENCE} do)")]
    NoEditableRule {
        /// The rule's valence.
        valence: usize,
    },
    /// A weight index past the stencil's `q_0 … q_{v−1}`, `r_0 … r_{v−1}`.
    #[error("a valence-{valence} stencil has weights 0 to {last} on q and r", last = .valence - 1)]
    NoSuchWeight {
        /// The rule's valence.
        valence: usize,
        /// The weight asked for.
        slot: WeightSlot,
    },
    /// An end of the range is infinite or NaN.
    #[error("the range {lo} … {hi} is not finite")]
    Range {
        /// Start.
        lo: f64,
        /// End.
        hi: f64,
    },
    /// No samples, or more than [`MAX_SAMPLES`].
    #[error("a sweep takes 1 to {MAX_SAMPLES} samples, not {0}")]
    Samples(usize),
}

/// One sample of a [`sweep`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SweepSample {
    /// The parameter's value.
    pub value: f64,
    /// `λ1`, `[re, im]`.
    pub lambda1: [f64; 2],
    /// `λ2`, `[re, im]`.
    pub lambda2: [f64; 2],
    /// `|λ3|`.
    pub lambda3_modulus: f64,
}

/// `λ1`, `λ2` and `|λ3|` at `samples` evenly spaced values of `parameter`
/// across `range` (both ends included), every other setting from `params`.
pub fn sweep(
    valence: usize,
    params: &Params,
    parameter: SweepParameter,
    range: RangeInclusive<f64>,
    samples: usize,
) -> Result<Vec<SweepSample>, AnalysisError> {
    check_valence(valence)?;
    let (lo, hi) = range.into_inner();
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(SweepError::Range { lo, hi }.into());
    }
    if !(1..=MAX_SAMPLES).contains(&samples) {
        return Err(SweepError::Samples(samples).into());
    }
    let sample = |i: usize| {
        let t = if samples == 1 {
            0.0
        } else {
            i as f64 / (samples - 1) as f64
        };
        let value = lo + (hi - lo) * t;
        let p = parameter.apply(params, valence, value)?;
        let [_, l1, l2, l3] = spectrum(&local_matrix(valence, &p)?)?.leading();
        Ok(SweepSample {
            value,
            lambda1: l1.pair(),
            lambda2: l2.pair(),
            lambda3_modulus: l3.modulus,
        })
    };
    // Each sample is a whole analysis (about a millisecond): on every
    // thread from two samples on. The first error in sample order is the
    // one reported, as serially.
    let results: Vec<Result<SweepSample, AnalysisError>> = if parallel::worth_it(samples, 2) {
        (0..samples).into_par_iter().map(sample).collect()
    } else {
        (0..samples).map(sample).collect()
    };
    results.into_iter().collect()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_cmp)]

    use super::*;
    use crate::subdivision::Scheme;
    use crate::subdivision::analysis::test_support::params;

    #[test]
    fn a_parallel_sweep_gives_the_serial_bits() {
        let exam = params(Scheme::Interpolating, Preset::Exam);
        let two = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        for (valence, parameter) in [
            (5, SweepParameter::Tension),
            (7, SweepParameter::ExamFarWeight),
        ] {
            let run = || sweep(valence, &exam, parameter, -0.5..=1.5, 33);
            let serial = crate::parallel::serially(run);
            let par = two.install(run);
            assert_eq!(format!("{serial:?}"), format!("{par:?}"));
        }
    }

    #[test]
    fn sweeps_vary_the_chosen_parameter() {
        let exam = params(Scheme::Interpolating, Preset::Exam);
        // The regular scheme has λ1 = ½ whatever the tension.
        let s = sweep(4, &exam, SweepParameter::Tension, 0.0..=0.12, 7).unwrap();
        assert_eq!(s.len(), 7);
        assert!((s[6].value - 0.12).abs() < 1e-15);
        for x in &s {
            assert!((x.lambda1[0] - 0.5).abs() < 1e-9 && (x.lambda2[0] - 0.5).abs() < 1e-9);
        }
        // t = 1 is the exam preset itself.
        let s = sweep(6, &exam, SweepParameter::ExamFarWeight, 0.0..=1.0, 3).unwrap();
        let own = spectrum(&local_matrix(6, &exam).unwrap()).unwrap();
        assert!((s[2].lambda1[0] - own.lambda(1).unwrap().re).abs() < 1e-12);
        assert!((s[2].lambda3_modulus - own.lambda(3).unwrap().modulus).abs() < 1e-12);
        assert_eq!(SweepParameter::ExamFarWeight.current(&exam, 6), Some(1.0));
        // ω = 1 is the Kobbelt preset.
        let kobbelt = params(Scheme::Interpolating, Preset::Kobbelt { omega: 1.0 });
        let s = sweep(5, &exam, SweepParameter::KobbeltOmega, 0.5..=1.0, 2).unwrap();
        let own = spectrum(&local_matrix(5, &kobbelt).unwrap()).unwrap();
        assert!((s[1].lambda1[0] - own.lambda(1).unwrap().re).abs() < 1e-12);
        assert!((s[0].lambda1[0] - s[1].lambda1[0]).abs() > 1e-6);
        // One custom weight: its current value reproduces the preset.
        let slot = SweepParameter::Weight {
            valence: 5,
            part: StencilPart::Straight,
            slot: WeightSlot::Q(2),
        };
        let now = slot.current(&exam, 5).unwrap();
        let s = sweep(5, &exam, slot, now..=now + 0.1, 2).unwrap();
        let own = spectrum(&local_matrix(5, &exam).unwrap()).unwrap();
        assert!((s[0].lambda1[0] - own.lambda(1).unwrap().re).abs() < 1e-12);
        assert!((s[1].lambda1[0] - own.lambda(1).unwrap().re).abs() > 1e-6);
        // Refused: no far neighbours at valence 3, out-of-range values, no samples.
        assert_eq!(
            sweep(3, &exam, SweepParameter::ExamFarWeight, 0.0..=1.0, 3),
            Err(SweepError::NoFarNeighbours { valence: 3 }.into())
        );
        assert!(matches!(
            sweep(5, &exam, SweepParameter::Tension, 0.0..=0.5, 3),
            Err(AnalysisError::Params(_))
        ));
        assert_eq!(
            sweep(5, &exam, SweepParameter::Tension, 0.0..=0.1, 0),
            Err(SweepError::Samples(0).into())
        );
        assert_eq!(
            sweep(
                5,
                &exam,
                SweepParameter::Tension,
                0.0..=0.1,
                MAX_SAMPLES + 1
            ),
            Err(SweepError::Samples(MAX_SAMPLES + 1).into())
        );
        assert!(matches!(
            sweep(5, &exam, SweepParameter::Tension, 0.0..=f64::NAN, 2),
            Err(AnalysisError::Sweep(SweepError::Range { lo, hi })) if lo == 0.0 && hi.is_nan()
        ));
    }

    #[test]
    fn weights_without_a_rule_entry_are_refused() {
        let exam = params(Scheme::Interpolating, Preset::Exam);
        let weight = |valence, slot| SweepParameter::Weight {
            valence,
            part: StencilPart::Diagonal,
            slot,
        };
        for v in [2, 4, MAX_RULE_VALENCE + 1] {
            assert_eq!(
                weight(v, WeightSlot::Centre).apply(&exam, 5, 0.5),
                Err(SweepError::NoEditableRule { valence: v }.into())
            );
        }
        let err = weight(5, WeightSlot::R(5))
            .apply(&exam, 5, 0.5)
            .unwrap_err();
        assert_eq!(
            err,
            SweepError::NoSuchWeight {
                valence: 5,
                slot: WeightSlot::R(5)
            }
            .into()
        );
        assert_eq!(
            err.to_string(),
            "a valence-5 stencil has weights 0 to 4 on q and r"
        );
        assert!(weight(5, WeightSlot::R(4)).apply(&exam, 5, 0.5).is_ok());
    }
}
