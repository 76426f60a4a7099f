//! Subdivision benchmarks.
//!
//! * `refine_2_levels`: two steps from a ~10 k-quad mesh (a closed torus and
//!   an open valence-5 patch), interpolating (default parameters, exam
//!   rules) and Catmull–Clark. `prepare` runs once outside the loop;
//!   throughput is counted in output (level-2) vertices.
//!   - `interpolating`, `catmull-clark`: the use that matters, refining the
//!     same mesh again and again as the app does on every weight edit, with
//!     one [`Refiner`] whose buffers are kept between iterations.
//!   - `interpolating_fresh`, `catmull-clark_fresh`: two plain `step`s,
//!     every array freshly allocated each time (too large for the allocator
//!     to keep, so the kernel faults in and zeroes new pages each time).
//!
//!   Against them, floors: the write-only floor (allocate and fill the
//!   result's positions and four corner indices per face, nothing else),
//!   and the output-arrays floor (fill every array both levels hold,
//!   adjacency included, which is what a step must at least do), both into
//!   buffers kept between iterations (`output_arrays_floor`, the baseline of
//!   the reused rows) and into fresh ones (`output_arrays_floor_fresh`, the
//!   baseline of the fresh rows).
//! * `edit_to_surface`: what the app does after a weight edit — validate
//!   the mesh, four levels with a kept [`Refiner`], the plain mesh and its
//!   vertex normals.
//!
//! * `side_by_side/parallel_step_*`: one step making at least 100 k faces
//!   on every core against the serial path (the same code in a one-thread
//!   pool), both with kept buffers.
//!
//! The other rows run on the default pool: steps of at least
//! 8,192 faces use every core. The machine is shared and noisy: compare
//! numbers from the same run only.

mod common;

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gfxlab_core::Mesh;
use gfxlab_core::shapes;
use gfxlab_core::subdivision::{self, Params, Refiner, Scheme};
use glam::Vec3;

/// The ~10 k-quad inputs of the refinement benchmark.
fn refine_inputs() -> Vec<(&'static str, Mesh)> {
    vec![
        // 100 × 100 = 10 000 quads, every vertex regular, no boundary.
        (
            "torus_10000",
            shapes::torus(100, 100, 1.0, 0.35).expect("valid torus"),
        ),
        // 5 · 45² = 10 125 quads, one valence-5 vertex, a boundary.
        (
            "patch5_10125",
            shapes::extraordinary_patch(5, 45).expect("valid patch"),
        ),
    ]
}

fn params(scheme: Scheme) -> Params {
    Params {
        scheme,
        ..Params::default()
    }
}

/// The arrays one refined level holds: positions, and the corner, twin and
/// edge index of every half-edge and the start half-edge of every vertex.
#[derive(Default)]
struct LevelArrays {
    positions: Vec<Vec3>,
    corners: Vec<u32>,
    twins: Vec<u32>,
    edges: Vec<u32>,
    starts: Vec<u32>,
}

impl LevelArrays {
    /// Clears and refills every array (capacity kept), in order.
    fn write(&mut self, vertices: usize, half_edges: usize) {
        self.positions.clear();
        self.positions
            .extend((0..vertices).map(|i| Vec3::splat(i as f32)));
        for (k, index) in [&mut self.corners, &mut self.twins, &mut self.edges]
            .into_iter()
            .enumerate()
        {
            index.clear();
            index.extend((0..half_edges as u32).map(|i| i ^ k as u32));
        }
        self.starts.clear();
        self.starts.extend(0..vertices as u32);
    }

    /// The same arrays, freshly allocated.
    fn fresh(vertices: usize, half_edges: usize) -> LevelArrays {
        let mut level = LevelArrays::default();
        level.write(vertices, half_edges);
        level
    }
}

fn refine_two_levels(c: &mut Criterion) {
    let mut group = c.benchmark_group("refine_2_levels");
    group.sample_size(20);
    for (name, mesh) in refine_inputs() {
        for scheme in Scheme::ALL {
            let p = params(scheme);
            let base = subdivision::prepare(&mesh, scheme)
                .expect("a valid surface")
                .mesh;
            let coarse = subdivision::step(&base, &p);
            let fine = subdivision::step(&coarse, &p);
            let (vertices, faces) = (fine.vertex_count(), fine.face_count());
            group.throughput(Throughput::Elements(vertices as u64));
            let mut refiner = Refiner::new();
            group.bench_with_input(BenchmarkId::new(scheme.id(), name), &base, |b, base| {
                b.iter(|| {
                    black_box(refiner.subdivide(base, &p, 2).expect("fits the cap"));
                });
            });
            group.bench_with_input(
                BenchmarkId::new(format!("{}_fresh", scheme.id()), name),
                &base,
                |b, base| {
                    b.iter(|| black_box(subdivision::step(&subdivision::step(base, &p), &p)));
                },
            );
            if scheme != Scheme::Interpolating {
                // Both schemes give the same counts: one set of floors per mesh.
                continue;
            }
            // The floor the task names: write the result's positions and its
            // four corners per face, nothing else.
            group.bench_with_input(
                BenchmarkId::new("write_only_floor", name),
                &(vertices, faces),
                |b, &(vertices, faces)| {
                    b.iter(|| {
                        let positions: Vec<Vec3> =
                            (0..vertices).map(|i| Vec3::splat(i as f32)).collect();
                        let corners: Vec<[u32; 4]> = (0..faces as u32)
                            .map(|i| [i, i + 1, i + 2, i + 3])
                            .collect();
                        black_box((positions, corners))
                    });
                },
            );
            // Every array the two levels hold (adjacency included), in the
            // sizes of the real loop, into buffers kept between iterations
            // as a Refiner keeps its levels.
            let (v1, h1) = (coarse.vertex_count(), coarse.half_edge_count());
            let h2 = fine.half_edge_count();
            let mut kept = [LevelArrays::default(), LevelArrays::default()];
            group.bench_with_input(
                BenchmarkId::new("output_arrays_floor", name),
                &(v1, h1, vertices, h2),
                |b, &(v1, h1, v2, h2)| {
                    b.iter(|| {
                        let [first, second] = &mut kept;
                        first.write(v1, h1);
                        second.write(v2, h2);
                        black_box(&kept);
                    });
                },
            );
            // The same, freshly allocated, with the lifetimes of two plain
            // steps: level 1 lives while level 2 is written. These are too
            // large for the allocator to keep between iterations, so fresh
            // pages are faulted in each time, as in the fresh rows.
            group.bench_with_input(
                BenchmarkId::new("output_arrays_floor_fresh", name),
                &(v1, h1, vertices, h2),
                |b, &(v1, h1, v2, h2)| {
                    b.iter(|| {
                        let first = LevelArrays::fresh(v1, h1);
                        black_box(&first);
                        black_box(LevelArrays::fresh(v2, h2))
                    });
                },
            );
        }
    }
    group.finish();
}

/// Interpolating against Catmull–Clark on each input, both with kept
/// buffers, timed in alternating pairs (see `common`): the ratio the
/// "≤ 1.5× its time" target is for.
fn schemes_side_by_side(c: &mut Criterion) {
    for (name, mesh) in refine_inputs() {
        let base = |scheme| {
            subdivision::prepare(&mesh, scheme)
                .expect("a valid surface")
                .mesh
        };
        let (cc_base, interpolating_base) =
            (base(Scheme::CatmullClark), base(Scheme::Interpolating));
        let (cc, interpolating) = (params(Scheme::CatmullClark), params(Scheme::Interpolating));
        let (mut cc_refiner, mut interpolating_refiner) = (Refiner::new(), Refiner::new());
        common::pair(
            c,
            &format!("interpolating_vs_catmull-clark_{name}"),
            || {
                black_box(
                    cc_refiner
                        .subdivide(&cc_base, &cc, 2)
                        .expect("fits the cap"),
                );
            },
            || {
                black_box(
                    interpolating_refiner
                        .subdivide(&interpolating_base, &interpolating, 2)
                        .expect("fits the cap"),
                );
            },
        );
    }
}

/// The steps of the parallel targets: (name, mesh, levels before the
/// step), making 160 k, 162 k and 2.56 M faces.
fn parallel_inputs() -> Vec<(&'static str, Mesh, u32)> {
    let mut inputs: Vec<_> = refine_inputs()
        .into_iter()
        .map(|(name, mesh)| (name, mesh, 1))
        .collect();
    inputs.push((
        "torus_10000",
        shapes::torus(100, 100, 1.0, 0.35).expect("valid torus"),
        3,
    ));
    inputs
}

/// One step on every core against the serial path (the same code in a
/// one-thread pool), each with its own kept [`Refiner`], timed in
/// alternating pairs: the ratio the "≥ 1.6× on 2 cores" target is for.
fn parallel_side_by_side(c: &mut Criterion) {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    for (name, mesh, levels) in parallel_inputs() {
        for scheme in Scheme::ALL {
            let p = params(scheme);
            let base = subdivision::prepare(&mesh, scheme)
                .expect("a valid surface")
                .mesh;
            let coarse = Refiner::new()
                .subdivide(&base, &p, levels)
                .expect("fits the cap")
                .clone();
            let faces = coarse.half_edge_count();
            let (mut serial, mut parallel) = (Refiner::new(), Refiner::new());
            common::pair(
                c,
                &format!("parallel_step_{}_{name}_to_{faces}", scheme.id()),
                || {
                    one.install(|| {
                        black_box(serial.subdivide(&coarse, &p, 1).expect("fits the cap"));
                    });
                },
                || {
                    black_box(parallel.subdivide(&coarse, &p, 1).expect("fits the cap"));
                },
            );
        }
    }
}

fn edit_to_surface(c: &mut Criterion) {
    let inputs = [
        ("cube", shapes::cube()),
        ("icosahedron_quads", shapes::icosahedron_quads()),
        (
            "patch5_4",
            shapes::extraordinary_patch(5, 4).expect("valid patch"),
        ),
    ];
    let mut group = c.benchmark_group("edit_to_surface_4_levels");
    group.sample_size(20);
    for (name, mesh) in inputs {
        for scheme in Scheme::ALL {
            let p = params(scheme);
            let vertices = subdivision::subdivide(&mesh, &p, 4)
                .expect("fits the cap")
                .mesh
                .vertex_count();
            group.throughput(Throughput::Elements(vertices as u64));
            let mut refiner = Refiner::new();
            group.bench_with_input(BenchmarkId::new(scheme.id(), name), &mesh, |b, mesh| {
                b.iter(|| {
                    let base = subdivision::prepare(mesh, scheme)
                        .expect("a valid surface")
                        .mesh;
                    let finest = refiner.subdivide(&base, &p, 4).expect("fits the cap");
                    let surface = finest.to_mesh().expect("finite");
                    black_box(surface.vertex_normals())
                });
            });
        }
    }
    group.finish();
}

/// What the subdivision topic does on the UI thread for an edit (prepare,
/// refine with a kept [`Refiner`], the plain mesh and its normals) at sizes
/// around the synchronous limit: the figures the limit is set from (the
/// largest size done in 16 ms on every core).
fn edit_to_surface_large(c: &mut Criterion) {
    let mut group = c.benchmark_group("edit_to_surface_large");
    group.sample_size(10);
    let cube = shapes::cube();
    let torus = shapes::torus(100, 100, 1.0, 0.35).expect("valid torus");
    for (mesh, levels) in [(&cube, 6), (&cube, 7), (&torus, 1), (&torus, 2)] {
        let p = params(Scheme::Interpolating);
        let base = subdivision::prepare(mesh, Scheme::Interpolating)
            .expect("a valid surface")
            .mesh;
        let faces = subdivision::faces_after(&base, levels);
        let mut refiner = Refiner::new();
        group.bench_with_input(BenchmarkId::new("interpolating", faces), mesh, |b, mesh| {
            b.iter(|| {
                let base = subdivision::prepare(mesh, Scheme::Interpolating)
                    .expect("a valid surface")
                    .mesh;
                let finest = refiner.subdivide(&base, &p, levels).expect("fits the cap");
                let surface = finest.to_mesh().expect("finite");
                black_box(surface.vertex_normals())
            });
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    edit_to_surface_large,
    refine_two_levels,
    schemes_side_by_side,
    parallel_side_by_side,
    edit_to_surface
);
criterion_main!(benches);
