//! Stencil analysis benchmarks: what the app recomputes after a weight edit.
//!
//! * `update`: one full analysis (`analyse`: build the local subdivision
//!   matrix, its spectrum from the rotational blocks, the subdominant
//!   eigenvectors, the characteristic map and its check, the conditions) for
//!   valences 3 … 12, interpolating (exam rules; 3 rings, `12n + 1` vertices)
//!   and Catmull–Clark (2 rings, `6n + 1`). Target: at most 5 ms each.
//! * `parts`: the matrix alone, and its spectrum alone, at valence 12.
//!
//! There is no dense baseline: nalgebra's Schur iteration on the whole `S`
//! (145 × 145 at valence 12) does not converge within 100 000 iterations
//! (the matrix has many exactly repeated and zero eigenvalues); the
//! rotational blocks are what makes the spectrum both fast and computable.
//!
//! * `side_by_side/parallel_sweep_*`: a sweep of the spectrum panel's 33
//!   samples on every core against the serial path (the same code in a
//!   one-thread pool), timed in alternating pairs.
//!
//! * `tune`: one tune to the regular spectrum (`analysis::tune`) from five
//!   starts (the exam's, Kobbelt's at ω = 1, ½ and 2, opposite only) at
//!   valences 3, 5, 6, 8, 12 and 16. Targets: the median of the five at
//!   most 1 s at valence ≤ 8 and 5 s at valence ≤ 16, on one core.
//!
//! The machine is shared and noisy: compare numbers from the same run only.

mod common;

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use gfxlab_core::subdivision::analysis::{SweepParameter, analyse, local_matrix, spectrum, sweep};
use gfxlab_core::subdivision::{Params, Preset, Scheme};

fn schemes() -> [(&'static str, Params); 2] {
    [
        ("interpolating_exam", Params::default()),
        (
            "catmull_clark",
            Params {
                scheme: Scheme::CatmullClark,
                ..Params::default()
            },
        ),
    ]
}

fn update(c: &mut Criterion) {
    let mut group = c.benchmark_group("update");
    group.sample_size(30);
    for (name, params) in schemes() {
        for n in 3usize..=12 {
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, &n| {
                b.iter(|| black_box(analyse(n, &params).expect("valid valence")));
            });
        }
    }
    group.finish();
}

fn parts(c: &mut Criterion) {
    let mut group = c.benchmark_group("parts");
    group.sample_size(30);
    let params = Params::default();
    let m = local_matrix(12, &params).expect("valid valence");
    group.bench_function("matrix_12", |b| {
        b.iter(|| black_box(local_matrix(12, &params).expect("valid valence")));
    });
    group.bench_function("spectrum_12", |b| {
        b.iter(|| black_box(spectrum(&m).expect("converges")));
    });
    group.finish();
}

/// Sweeps of the tension at valences 5 and 9 (33 samples, as the app's
/// spectrum panel takes), every core against one.
fn parallel_sweep(c: &mut Criterion) {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    let params = Params::default();
    for n in [5, 9] {
        let run = || sweep(n, &params, SweepParameter::Tension, 0.0..=0.125, 33).expect("valid");
        common::pair(
            c,
            &format!("parallel_sweep_{n}"),
            || {
                black_box(one.install(run));
            },
            || {
                black_box(run());
            },
        );
    }
}

fn tune(c: &mut Criterion) {
    use gfxlab_core::subdivision::RuleSet;
    use gfxlab_core::subdivision::analysis::tune::{Control, Symmetry, Target, Tuning, tune};
    let mut group = c.benchmark_group("tune");
    group.sample_size(10);
    for (name, preset) in TUNE_STARTS {
        for n in [3usize, 5, 6, 8, 12, 16] {
            let tuning = Tuning {
                valence: n,
                start: Params {
                    rules: RuleSet::preset(preset),
                    ..Params::default()
                },
                target: Target::Regular,
                symmetry: Symmetry::Mirror,
            };
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| black_box(tune(&tuning, &mut |_| Control::Continue).expect("tunes")));
            });
        }
    }
    group.finish();
}

/// The five starts of the tune benchmark: every preset whose weights are
/// not already at the regular spectrum (Li–Ma–Bao's are), Kobbelt's at
/// three tensions of his virtual point.
const TUNE_STARTS: [(&str, Preset); 5] = [
    ("exam", Preset::Exam),
    ("kobbelt", Preset::Kobbelt { omega: 1.0 }),
    ("kobbelt_w0.5", Preset::Kobbelt { omega: 0.5 }),
    ("kobbelt_w2", Preset::Kobbelt { omega: 2.0 }),
    ("opposite", Preset::Opposite),
];

criterion_group!(benches, update, parts, parallel_sweep, tune);
criterion_main!(benches);
