//! The tuner's tests: the results, the presets as points of the
//! space, determinism, slices, bad requests, progress and cancel.

// Published numbers are written as the papers print them.
#![allow(clippy::unreadable_literal)]

use super::*;
use crate::subdivision::Scheme;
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
