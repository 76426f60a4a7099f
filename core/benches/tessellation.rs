//! Sphere benchmarks: icosphere levels 4–8 against hexasphere at equal
//! triangle counts (its `subdivisions = 2^k − 1`), against a write-only floor
//! (allocate and fill the output arrays), the UV sphere at equal counts, and
//! the metrics pass; and the split and the metrics on every core against
//! the serial path (the same code in a one-thread pool), side by side.

mod common;

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gfxlab_core::tessellation::{Base, SphereSpec, generate, metrics, split_step};
use glam::Vec3;

fn icosphere(c: &mut Criterion) {
    let mut group = c.benchmark_group("icosphere");
    group.sample_size(20);
    for k in 4u32..=8 {
        let spec = SphereSpec::Split {
            base: Base::Icosahedron,
            level: k,
        };
        let triangles = spec.triangle_count();
        let vertices = spec.vertex_count() as usize;
        group.throughput(Throughput::Elements(triangles));
        group.bench_with_input(BenchmarkId::new("gfxlab", k), &spec, |b, spec| {
            b.iter(|| black_box(generate(spec, 1.0).expect("fits the cap")));
        });
        group.bench_with_input(BenchmarkId::new("hexasphere", k), &k, |b, &k| {
            let subdivisions = (1usize << k) - 1;
            b.iter(|| {
                let sphere = hexasphere::shapes::IcoSphere::new(subdivisions, |_| ());
                black_box((sphere.raw_points().to_vec(), sphere.get_all_indices()))
            });
        });
        group.bench_with_input(BenchmarkId::new("write_only_floor", k), &k, |b, _| {
            b.iter(|| {
                let positions: Vec<Vec3> = (0..vertices).map(|i| Vec3::splat(i as f32)).collect();
                let indices: Vec<[u32; 3]> =
                    (0..triangles as u32).map(|i| [i, i + 1, i + 2]).collect();
                black_box((positions, indices))
            });
        });
        // The UV sphere at (about) the same count: m = 2(n − 2), 2m(n − 2) = triangles.
        let n = 2 + ((triangles as f64 / 4.0).sqrt().round() as u32);
        let uv = SphereSpec::Uv {
            rings: n,
            segments: 2 * (n - 2),
        };
        group.bench_with_input(BenchmarkId::new("uv_equal_count", k), &uv, |b, spec| {
            b.iter(|| black_box(generate(spec, 1.0).expect("fits the cap")));
        });
    }
    group.finish();
}

/// Level 8 against the write-only floor timed in alternating pairs (see
/// `common`): the ratio the "≤ 5× the floor" target is for.
fn level_8_side_by_side(c: &mut Criterion) {
    let spec = SphereSpec::Split {
        base: Base::Icosahedron,
        level: 8,
    };
    let (vertices, triangles) = (spec.vertex_count() as usize, spec.triangle_count());
    common::pair(
        c,
        "icosphere_8_vs_write_only_floor",
        || {
            let positions: Vec<Vec3> = (0..vertices).map(|i| Vec3::splat(i as f32)).collect();
            let indices: Vec<[u32; 3]> = (0..triangles as u32).map(|i| [i, i + 1, i + 2]).collect();
            black_box((positions, indices));
        },
        || {
            black_box(generate(&spec, 1.0).expect("fits the cap"));
        },
    );
}

fn metrics_pass(c: &mut Criterion) {
    let spec = SphereSpec::Split {
        base: Base::Icosahedron,
        level: 6,
    };
    let mesh = generate(&spec, 1.0).expect("fits");
    let mut group = c.benchmark_group("metrics");
    group.throughput(Throughput::Elements(spec.triangle_count()));
    group.bench_function("icosphere_level_6", |b| {
        b.iter(|| black_box(metrics(&mesh, 1.0)));
    });
    group.finish();
}

/// Every core against one, timed in alternating pairs: the ratios the
/// "≥ 1.6× on 2 cores" targets are for (the split at levels 7 and 8, and
/// one split step 7 → 8; the metrics at levels 6 and 7).
fn parallel_side_by_side(c: &mut Criterion) {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    let level = |level| SphereSpec::Split {
        base: Base::Icosahedron,
        level,
    };
    for k in [7, 8] {
        let spec = level(k);
        common::pair(
            c,
            &format!("parallel_icosphere_{k}"),
            || {
                one.install(|| black_box(generate(&spec, 1.0).expect("fits the cap")));
            },
            || {
                black_box(generate(&spec, 1.0).expect("fits the cap"));
            },
        );
    }
    let seven = generate(&level(7), 1.0).expect("fits the cap");
    common::pair(
        c,
        "parallel_split_step_7",
        || {
            one.install(|| black_box(split_step(&seven, 1.0).expect("fits the cap")));
        },
        || {
            black_box(split_step(&seven, 1.0).expect("fits the cap"));
        },
    );
    for k in [6, 7] {
        let mesh = generate(&level(k), 1.0).expect("fits the cap");
        common::pair(
            c,
            &format!("parallel_metrics_{k}"),
            || {
                one.install(|| black_box(metrics(&mesh, 1.0)));
            },
            || {
                black_box(metrics(&mesh, 1.0));
            },
        );
    }
}

criterion_group!(
    benches,
    icosphere,
    level_8_side_by_side,
    metrics_pass,
    parallel_side_by_side
);
criterion_main!(benches);
