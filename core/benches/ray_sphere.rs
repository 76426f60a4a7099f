//! Ray–sphere benchmarks: 1 M random rays through each solver × precision
//! (textbook is the baseline for stable), and the eye view at 320×240.
//!
//! Both batch loops are branch-free and auto-vectorised (4 `f32` or 2 `f64`
//! rays per SSE2 instruction), so the stable/textbook ratio compares the
//! formulas, not branchy against vectorised code. Per ray, textbook costs one
//! square root and one division (`1/a`); stable one square root and two
//! divisions (`c/q`, `q/a`) plus the cross product for `a·l²`. The machine
//! is shared and noisy: compare numbers from the same run only; the ratio
//! the target is for comes from `side_by_side/ray_sphere_1M_stable_*`, the
//! two solvers timed in alternating pairs.

mod common;

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gfxlab_core::ray_sphere::{
    Precision, RaySphereQuery, Solver, intersect_batch_f32, intersect_batch_f64, render_eye_view,
};
use glam::{DVec3, Vec3};

const RAYS: usize = 1_000_000;

/// A small deterministic generator (xorshift), so every run sees the same rays.
struct Rng(u64);

impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    fn unit(&mut self) -> f64 {
        self.next_f64() * 2.0 - 1.0
    }
}

/// The benchmark's rays in both precisions.
struct Rays {
    origins: Vec<DVec3>,
    directions: Vec<DVec3>,
    origins32: Vec<Vec3>,
    directions32: Vec<Vec3>,
}

/// Eyes in a box around a unit sphere, aimed roughly at it (about half hit).
fn rays() -> Rays {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut origins = Vec::with_capacity(RAYS);
    let mut directions = Vec::with_capacity(RAYS);
    for _ in 0..RAYS {
        let o = DVec3::new(rng.unit(), rng.unit(), rng.unit()) * 5.0;
        let aim = DVec3::new(rng.unit(), rng.unit(), rng.unit()) * 1.5;
        origins.push(o);
        directions.push(aim - o);
    }
    Rays {
        origins32: origins.iter().map(|v| v.as_vec3()).collect(),
        directions32: directions.iter().map(|v| v.as_vec3()).collect(),
        origins,
        directions,
    }
}

fn batch(c: &mut Criterion) {
    let Rays {
        origins,
        directions,
        origins32,
        directions32,
    } = rays();
    let mut out32 = vec![0.0f32; RAYS];
    let mut out64 = vec![0.0f64; RAYS];
    let mut group = c.benchmark_group("ray_sphere_1M");
    group.throughput(Throughput::Elements(RAYS as u64));
    group.sample_size(20);
    for solver in Solver::ALL {
        group.bench_function(format!("{}_f32", solver.id()), |b| {
            b.iter(|| {
                intersect_batch_f32(
                    &origins32,
                    &directions32,
                    Vec3::ZERO,
                    1.0,
                    solver,
                    &mut out32,
                );
                black_box(&out32);
            });
        });
        group.bench_function(format!("{}_f64", solver.id()), |b| {
            b.iter(|| {
                intersect_batch_f64(&origins, &directions, DVec3::ZERO, 1.0, solver, &mut out64);
                black_box(&out64);
            });
        });
    }
    group.finish();
}

/// Stable against textbook timed in alternating pairs (see `common`): the
/// ratio the target is for.
fn batch_side_by_side(c: &mut Criterion) {
    let rays = rays();
    let run32 = |solver: Solver, out: &mut Vec<f32>| {
        intersect_batch_f32(
            &rays.origins32,
            &rays.directions32,
            Vec3::ZERO,
            1.0,
            solver,
            out,
        );
        black_box(&*out);
    };
    let run64 = |solver: Solver, out: &mut Vec<f64>| {
        intersect_batch_f64(
            &rays.origins,
            &rays.directions,
            DVec3::ZERO,
            1.0,
            solver,
            out,
        );
        black_box(&*out);
    };
    let (mut textbook32, mut stable32) = (vec![0.0f32; RAYS], vec![0.0f32; RAYS]);
    common::pair(
        c,
        "ray_sphere_1M_stable_f32",
        || run32(Solver::Textbook, &mut textbook32),
        || run32(Solver::Stable, &mut stable32),
    );
    let (mut textbook64, mut stable64) = (vec![0.0f64; RAYS], vec![0.0f64; RAYS]);
    common::pair(
        c,
        "ray_sphere_1M_stable_f64",
        || run64(Solver::Textbook, &mut textbook64),
        || run64(Solver::Stable, &mut stable64),
    );
}

fn eye_view(c: &mut Criterion) {
    let query = RaySphereQuery {
        eye: DVec3::new(0.0, 0.5, -4.0),
        direction: DVec3::new(0.0, -0.1, 1.0),
        centre: DVec3::ZERO,
        radius: 1.0,
    };
    let mut group = c.benchmark_group("eye_view_320x240");
    group.throughput(Throughput::Elements(320 * 240));
    for precision in Precision::ALL {
        group.bench_function(format!("stable_{}", precision.id()), |b| {
            b.iter(|| {
                black_box(
                    render_eye_view(&query, 1.0, 320, 240, DVec3::Y, Solver::Stable, precision)
                        .expect("valid view"),
                )
            });
        });
    }
    group.finish();
}

criterion_group!(benches, batch, batch_side_by_side, eye_view);
criterion_main!(benches);
