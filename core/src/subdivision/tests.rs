#![allow(clippy::indexing_slicing, clippy::float_cmp)]

use std::collections::BTreeMap;

use glam::{Mat4, Quat, Vec3};

use super::*;
use crate::shapes;

fn params(scheme: Scheme, base: Preset) -> Params {
    Params {
        scheme,
        tension: DEFAULT_TENSION,
        rules: RuleSet::preset(base),
    }
}

const PRESETS: [Preset; 3] = [
    Preset::Exam,
    Preset::Kobbelt { omega: 1.0 },
    Preset::Opposite,
];

fn levels(mesh: &Mesh, p: &Params, k: u32) -> Vec<PolyMesh> {
    let base = prepare(mesh, p.scheme).unwrap().mesh;
    subdivide_levels(&base, p, k, &mut |_| true).unwrap()
}

fn vef(m: &PolyMesh) -> (usize, usize, usize) {
    (m.vertex_count(), m.edge_count(), m.face_count())
}

#[test]
fn cube_counts_per_level_both_schemes() {
    let expected = [
        (8, 12, 6),
        (26, 48, 24),
        (98, 192, 96),
        (386, 768, 384),
        (1538, 3072, 1536),
    ];
    for scheme in Scheme::ALL {
        let all = levels(&shapes::cube(), &params(scheme, Preset::Exam), 4);
        let got: Vec<_> = all.iter().map(vef).collect();
        assert_eq!(got, expected, "{scheme:?}");
        for m in &all {
            // Closed genus 0: the eight valence-3 corners stay, nothing else
            // is extraordinary, no boundary.
            assert_eq!(m.boundary_edge_count(), 0);
            assert_eq!(m.extraordinary_histogram(), BTreeMap::from([(3, 8)]));
        }
    }
}

#[test]
fn counts_follow_the_refinement_formula_on_every_asset() {
    for (name, mesh) in crate::assets::generate_all() {
        for scheme in Scheme::ALL {
            let all = levels(&mesh, &params(scheme, Preset::Kobbelt { omega: 1.0 }), 2);
            for pair in all.windows(2) {
                let (a, b) = (&pair[0], &pair[1]);
                assert_eq!(
                    b.vertex_count(),
                    a.vertex_count() + a.edge_count() + a.face_count()
                );
                assert_eq!(b.edge_count(), 2 * a.edge_count() + a.half_edge_count());
                assert_eq!(b.face_count(), a.half_edge_count());
                assert_eq!(b.boundary_edge_count(), 2 * a.boundary_edge_count());
                assert_eq!(
                    b.extraordinary_histogram(),
                    a.extraordinary_histogram(),
                    "{name}"
                );
                // The derived adjacency equals one rebuilt from scratch.
                let rebuilt = PolyMesh::from_mesh(&b.to_mesh().unwrap()).unwrap();
                assert_eq!(vef(&rebuilt), vef(b), "{name}");
                assert_eq!(rebuilt.boundary_edge_count(), b.boundary_edge_count());
                for v in 0..b.vertex_count() {
                    assert_eq!(rebuilt.valence(v), b.valence(v), "{name} vertex {v}");
                }
            }
        }
    }
}

#[test]
fn old_vertices_are_kept_bit_for_bit() {
    for base in PRESETS {
        for mesh in [shapes::cube(), shapes::icosahedron_quads()] {
            let all = levels(&mesh, &params(Scheme::Interpolating, base), 3);
            for pair in all.windows(2) {
                let n = pair[0].vertex_count();
                assert_eq!(&pair[1].positions()[..n], pair[0].positions());
            }
        }
    }
}

/// A grid with integer coordinates and heights, so every value of two
/// levels is a dyadic fraction exact in `f32` and the comparison can be exact.
fn integer_grid(n: u32, m: u32) -> Mesh {
    let height = |i: u32, j: u32| ((i * i + 3 * j + i * j) % 7) as f32 - 3.0;
    let mut positions = Vec::new();
    for i in 0..=n {
        for j in 0..=m {
            positions.push(Vec3::new(i as f32, height(i, j), j as f32));
        }
    }
    let id = |i: u32, j: u32| i * (m + 1) + j;
    let mut faces = Vec::new();
    for i in 0..n {
        for j in 0..m {
            faces.push(vec![id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i + 1, j)]);
        }
    }
    Mesh::new(positions, faces).unwrap()
}

/// The 1-D 4-point scheme on an open polyline, ends extrapolated linearly.
fn four_point_1d(p: &[f64], w: f64) -> Vec<f64> {
    let n = p.len();
    let at = |i: isize| -> f64 {
        if i < 0 {
            2.0 * p[0] - p[1]
        } else if i as usize >= n {
            2.0 * p[n - 1] - p[n - 2]
        } else {
            p[i as usize]
        }
    };
    let mut out = Vec::with_capacity(2 * n - 1);
    for i in 0..n as isize {
        out.push(at(i));
        if (i as usize) < n - 1 {
            out.push((0.5 + w) * (at(i) + at(i + 1)) - w * (at(i - 1) + at(i + 2)));
        }
    }
    out
}

fn tensor_levels(grid: &[Vec<f64>], w: f64) -> Vec<Vec<f64>> {
    let rows: Vec<Vec<f64>> = grid.iter().map(|r| four_point_1d(r, w)).collect();
    let cols = rows[0].len();
    let mut out = vec![Vec::new(); 2 * rows.len() - 1];
    for j in 0..cols {
        let column: Vec<f64> = rows.iter().map(|r| r[j]).collect();
        for (i, v) in four_point_1d(&column, w).into_iter().enumerate() {
            out[i].push(v);
        }
    }
    out
}

#[test]
fn regular_grid_equals_the_tensor_product_four_point_scheme_exactly() {
    let (n, m) = (5u32, 4u32);
    let mesh = integer_grid(n, m);
    for base in PRESETS {
        let all = levels(&mesh, &params(Scheme::Interpolating, base), 2);
        let mut heights: Vec<Vec<f64>> = (0..=n)
            .map(|i| {
                (0..=m)
                    .map(|j| f64::from(mesh.positions()[(i * (m + 1) + j) as usize].y))
                    .collect()
            })
            .collect();
        for (level, refined) in all.iter().enumerate().skip(1) {
            heights = tensor_levels(&heights, DEFAULT_TENSION);
            let scale = (1u32 << level) as f32;
            assert_eq!(refined.vertex_count(), heights.len() * heights[0].len());
            for p in refined.positions() {
                // x and z reproduce the grid exactly (linear precision).
                let (i, j) = (p.x * scale, p.z * scale);
                assert_eq!(i.fract(), 0.0, "{p}");
                assert_eq!(j.fract(), 0.0, "{p}");
                let expected = heights[i as usize][j as usize];
                assert_eq!(f64::from(p.y), expected, "level {level} at ({i}, {j})");
            }
        }
    }
}

#[test]
fn subdividing_then_moving_equals_moving_then_subdividing() {
    let m = Mat4::from_scale_rotation_translation(
        Vec3::new(2.0, 0.5, 1.5),
        Quat::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 0.7),
        Vec3::new(3.0, -2.0, 0.5),
    );
    for mesh in [
        shapes::icosahedron_quads(),
        shapes::extraordinary_patch(5, 2).unwrap(),
        shapes::extraordinary_patch(3, 2).unwrap(),
        shapes::cube(),
    ] {
        for p in PRESETS
            .map(|b| params(Scheme::Interpolating, b))
            .into_iter()
            .chain([params(Scheme::CatmullClark, Preset::Exam)])
        {
            let a = subdivide(&mesh, &p, 2).unwrap().mesh.transformed(m);
            let b = subdivide(&mesh.transformed(m), &p, 2).unwrap().mesh;
            for (x, y) in a.positions().iter().zip(b.positions()) {
                assert!(x.distance(*y) < 2e-5, "{x} vs {y}");
            }
        }
    }
}

#[test]
fn a_flat_mesh_stays_flat_under_every_preset() {
    for v in [3, 5, 6, 7] {
        let flat = shapes::extraordinary_patch(v, 3)
            .unwrap()
            .transformed(Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0)));
        for base in PRESETS {
            let s = subdivide(&flat, &params(Scheme::Interpolating, base), 3).unwrap();
            assert!(s.mesh.positions().iter().all(|p| p.y == 0.0));
        }
    }
}

#[test]
fn every_preset_stencil_sums_to_one_and_is_mirror_symmetric() {
    for base in PRESETS.into_iter().chain([Preset::Kobbelt { omega: 0.4 }]) {
        for v in 3..=16 {
            let rule = base.rule(v);
            for s in [&rule.straight, &rule.diagonal] {
                assert_eq!(s.valence(), v);
                assert!((s.sum() - 1.0).abs() < 1e-12, "{base:?} v={v}: {}", s.sum());
            }
            let (s, d) = (&rule.straight, &rule.diagonal);
            for i in 0..v {
                // Straight: mirror through the line p q_0.
                assert!((s.q[i] - s.q[(v - i) % v]).abs() < 1e-12, "{base:?} {v}");
                assert!(
                    (s.r[i] - s.r[(2 * v - 1 - i) % v]).abs() < 1e-12,
                    "{base:?} {v}"
                );
                // Diagonal: mirror through the face's bisector.
                assert!(
                    (d.q[i] - d.q[(v + 1 - i) % v]).abs() < 1e-12,
                    "{base:?} {v}"
                );
                assert!((d.r[i] - d.r[(v - i) % v]).abs() < 1e-12, "{base:?} {v}");
            }
        }
    }
}

#[test]
fn valence_four_rules_are_the_real_opposite_vertices() {
    for base in PRESETS {
        let rule = base.rule(4);
        let mut q = [0.0; 4];
        q[2] = 1.0;
        let mut r = [0.0; 4];
        r[2] = 1.0;
        assert_eq!(rule.straight.q, q, "{base:?}");
        assert_eq!(rule.straight.r, [0.0; 4], "{base:?}");
        if base != (Preset::Kobbelt { omega: 1.0 }) {
            assert_eq!(rule.diagonal.r, r, "{base:?}");
        }
    }
}

#[test]
fn exam_preset_gives_minus_one_over_sixteen_v_minus_three() {
    for v in 5..=12 {
        let w = effective_weights(v, &params(Scheme::Interpolating, Preset::Exam))
            .unwrap()
            .0;
        assert_eq!(w.centre, 9.0 / 16.0);
        assert_eq!(w.q[0], 9.0 / 16.0);
        assert_eq!(w.q[1], 0.0);
        assert_eq!(w.q[v - 1], 0.0);
        let expected = -1.0 / (16.0 * (v as f64 - 3.0));
        for i in 2..=v - 2 {
            assert!((w.q[i] - expected).abs() < 1e-15, "v={v} i={i}: {}", w.q[i]);
        }
        assert!(w.r.iter().all(|&x| x == 0.0));
        assert!((w.sum() - 1.0).abs() < 1e-12);
    }
    // Valence 3: the −1/16 shared by the two other neighbours.
    let w = effective_weights(3, &params(Scheme::Interpolating, Preset::Exam))
        .unwrap()
        .0;
    assert_eq!(w.q, vec![9.0 / 16.0, -1.0 / 32.0, -1.0 / 32.0]);
}

#[test]
fn face_point_weights_reduce_to_the_tensor_weights_at_valence_four() {
    for base in [Preset::Exam, Preset::Opposite] {
        let w = effective_weights(4, &params(Scheme::Interpolating, base))
            .unwrap()
            .1;
        assert_eq!(w.centre, 81.0 / 256.0);
        assert_eq!(
            w.q,
            vec![81.0 / 256.0, 81.0 / 256.0, -9.0 / 256.0, -9.0 / 256.0]
        );
        assert_eq!(
            w.r,
            vec![81.0 / 256.0, -9.0 / 256.0, 1.0 / 256.0, -9.0 / 256.0]
        );
        assert!((w.sum() - 1.0).abs() < 1e-15);
    }
    for v in 3..=9 {
        for base in PRESETS {
            let w = effective_weights(v, &params(Scheme::Interpolating, base))
                .unwrap()
                .1;
            assert!((w.sum() - 1.0).abs() < 1e-12, "{base:?} {v}");
        }
    }
}

#[test]
fn effective_weights_match_the_surface() {
    // Build the edge point of an EV edge by hand from the weights and compare.
    let mesh = shapes::extraordinary_patch(5, 3).unwrap();
    for base in PRESETS {
        let p = params(Scheme::Interpolating, base);
        let poly = PolyMesh::from_mesh(&mesh).unwrap();
        let fine = step(&poly, &p);
        let ring = poly.ring(0);
        let pos = poly.positions();
        let w = effective_weights(5, &p).unwrap().0;
        // Edge 0 - q_0: q_0' is the vertex beyond q_0 on the same sector ray.
        let q0 = ring.q[0];
        let q0_ring = poly.ring(q0 as usize);
        let k = q0_ring.q.iter().position(|&x| x == 0).unwrap();
        let beyond = q0_ring.q[(k + 2) % 4];
        let mut expected = pos[0].as_dvec3() * w.centre;
        for i in 0..5 {
            expected += pos[ring.q[i] as usize].as_dvec3() * w.q[i];
            expected += pos[ring.r[i] as usize].as_dvec3() * w.r[i];
        }
        expected += pos[beyond as usize].as_dvec3() * w.outer[0].1;
        let h = ring.out[0];
        let e = poly.edge[h as usize] as usize;
        let got = fine.positions()[poly.vertex_count() + e];
        assert!(
            got.as_dvec3().distance(expected) < 1e-6,
            "{base:?}: {got} vs {expected}"
        );
    }
}

#[test]
fn catmull_clark_moves_a_cube_corner_to_five_ninths() {
    let fine = subdivide(
        &shapes::cube(),
        &params(Scheme::CatmullClark, Preset::Exam),
        1,
    )
    .unwrap();
    let corner = fine.mesh.positions()[0];
    let c = shapes::cube().positions()[0];
    let expected = c * (5.0 / 9.0);
    assert!(corner.distance(expected) < 1e-6, "{corner} vs {expected}");
}

#[test]
fn boundary_curves_depend_only_on_boundary_vertices() {
    let mesh = shapes::extraordinary_patch(5, 2).unwrap();
    let poly = PolyMesh::from_mesh(&mesh).unwrap();
    let mut moved = mesh.positions().to_vec();
    // Move every interior vertex.
    for (v, p) in moved.iter_mut().enumerate() {
        if !poly.is_boundary_vertex(v) {
            *p += Vec3::new(0.3, 1.0, -0.2);
        }
    }
    let faces: Vec<Vec<u32>> = mesh.faces().map(<[u32]>::to_vec).collect();
    let moved = Mesh::new(moved, faces).unwrap();
    for base in PRESETS {
        let p = params(Scheme::Interpolating, base);
        let a = subdivide(&mesh, &p, 2).unwrap().poly;
        let b = subdivide(&moved, &p, 2).unwrap().poly;
        let mut checked = 0;
        for v in 0..a.vertex_count() {
            if a.is_boundary_vertex(v) {
                assert_eq!(a.positions()[v], b.positions()[v], "{base:?} vertex {v}");
                checked += 1;
            }
        }
        assert_eq!(checked, a.boundary_edge_count());
    }
}

#[test]
fn non_quads_are_split_linearly_first() {
    let tri = Mesh::new(
        vec![
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
        ],
        vec![vec![0, 1, 3], vec![0, 3, 2]],
    )
    .unwrap();
    let prepared = prepare(&tri, Scheme::Interpolating).unwrap();
    assert!(prepared.split);
    assert!(prepared.mesh.is_all_quads());
    // 4 + 5 edges + 2 centres; 6 quads.
    assert_eq!(vef(&prepared.mesh), (11, 16, 6));
    let cc = prepare(&tri, Scheme::CatmullClark).unwrap();
    assert!(!cc.split);
    assert_eq!(vef(&cc.mesh), (4, 5, 2));
}

fn quad(a: u32, b: u32, c: u32, d: u32) -> Vec<u32> {
    vec![a, b, c, d]
}

fn square_points(n: usize) -> Vec<Vec3> {
    (0..n)
        .map(|i| Vec3::new((i % 3) as f32, (i / 9) as f32, ((i / 3) % 3) as f32))
        .collect()
}

#[test]
fn each_validation_error_is_named() {
    let pts = square_points(9);
    let check = |faces: Vec<Vec<u32>>, positions: Vec<Vec3>| {
        PolyMesh::from_mesh(&Mesh::new(positions, faces).unwrap()).unwrap_err()
    };
    // Vertex used twice.
    let e = check(vec![quad(0, 1, 4, 1)], pts[..5].to_vec());
    assert!(
        matches!(e, TopologyError::DegenerateFace { face: 0, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("twice"));
    // No area: all corners on a line.
    let line = vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0, Vec3::X * 3.0];
    let e = check(vec![quad(0, 1, 2, 3)], line);
    assert!(matches!(e, TopologyError::DegenerateFace { .. }), "{e}");
    // Three quads on the edge 0-1.
    let mut p = pts.clone();
    p.push(Vec3::new(0.5, 1.0, 0.5));
    p.push(Vec3::new(0.5, -1.0, 0.5));
    let e = check(
        vec![quad(0, 1, 4, 3), quad(1, 0, 9, 2), quad(0, 1, 10, 5)],
        p,
    );
    assert!(
        matches!(e, TopologyError::NonManifoldEdge { count: 3, .. }),
        "{e}"
    );
    // Second quad flipped: both walk the shared edge from 4 to 1.
    let e = check(vec![quad(0, 3, 4, 1), quad(2, 5, 4, 1)], pts[..6].to_vec());
    assert!(
        matches!(e, TopologyError::InconsistentOrientation { a: 4, b: 1, .. }),
        "{e}"
    );
    // Two quads touching at one vertex only (a bow tie at vertex 3).
    let p: Vec<Vec3> = [0, 1, 3, 4, 5, 7, 8].iter().map(|&i| pts[i]).collect();
    let e = check(vec![quad(0, 2, 3, 1), quad(3, 5, 6, 4)], p);
    assert!(
        matches!(
            e,
            TopologyError::NonManifoldVertex {
                vertex: 3,
                fans: 2,
                ..
            }
        ),
        "{e}"
    );
    // An unused vertex.
    let e = check(vec![quad(0, 3, 4, 1)], pts[..6].to_vec());
    assert!(
        matches!(e, TopologyError::IsolatedVertex { vertex: 2 }),
        "{e}"
    );
}

#[test]
fn gfxlab_gltf_round_trip_keeps_the_quads_for_subdivision() {
    let fine = subdivide(&shapes::cube(), &Params::default(), 2).unwrap();
    let bytes = crate::io::encode_mesh(&fine.mesh, crate::MeshFormat::Glb);
    let back = crate::load_mesh_bytes("cube.glb", &bytes, None).unwrap();
    let poly = PolyMesh::from_mesh(&back).unwrap();
    assert!(poly.is_all_quads());
    assert_eq!(vef(&poly), (98, 192, 96));
    assert_eq!(back.positions(), fine.mesh.positions());
}

#[test]
fn rule_files_round_trip_and_bad_ones_are_refused() {
    let mut set = RuleSet::preset(Preset::Kobbelt { omega: 0.5 });
    set.entries.get_mut(&5).unwrap().straight.q[2] += 0.25;
    assert_eq!(set.id(), "custom");
    let text = set.to_json();
    assert!(text.contains("\"format\": \"gfxlab-rules\""));
    assert_eq!(RuleSet::from_json(&text).unwrap(), set);

    let bad = [
        ("", "not a gfxlab rule-set"),
        ("{\"format\":\"gfxlab-rules\",\"version\":2}", "version 2"),
        ("{\"format\":\"other\",\"version\":1}", "\"other\""),
        (&text.replace("\"5\"", "\"4\""), "valence 4"),
        (&text.replace("\"5\"", "\"five\""), "not a valence"),
        (&text.replace("0.5,", "1e9,"), "outside"),
        (
            &text.replacen("\"q\": [", "\"q\": [0.0, ", 1),
            "it needs 10 of each",
        ),
        (&text.replace("\"omega\": 0.5", "\"omega\": -3.0"), "ω = -3"),
    ];
    for (file, needle) in bad {
        let e = RuleSet::from_json(file).unwrap_err().to_string();
        assert!(e.contains(needle), "{needle:?} not in {e:?}");
    }
}

#[test]
fn sizes_are_refused_before_allocating() {
    let poly = prepare(&shapes::cube(), Scheme::Interpolating)
        .unwrap()
        .mesh;
    assert_eq!(faces_after(&poly, 3), 384);
    let e = subdivide_levels(&poly, &Params::default(), 12, &mut |_| true).unwrap_err();
    assert_eq!(
        e,
        SubdivisionError::TooLarge {
            levels: 12,
            faces: 24 * 4u64.pow(11),
            limit: MAX_FACES
        }
    );
    let e = subdivide_levels(&poly, &Params::default(), 3, &mut |l| l < 2).unwrap_err();
    assert_eq!(e, SubdivisionError::Cancelled);
    let bad = Params {
        tension: f64::NAN,
        ..Params::default()
    };
    assert!(matches!(bad.validate(), Err(SubdivisionError::Tension(_))));
}

/// Panics unless `a` and `b` are the same mesh: positions bit for bit and
/// every adjacency array.
#[track_caller]
fn assert_same_mesh(a: &PolyMesh, b: &PolyMesh, what: &str) {
    let bits = |m: &PolyMesh| -> Vec<[u32; 3]> {
        m.positions
            .iter()
            .map(|p| p.to_array().map(f32::to_bits))
            .collect()
    };
    assert!(bits(a) == bits(b), "{what}: positions differ");
    assert_eq!(a.corner_vertex, b.corner_vertex, "{what}: corners");
    assert_eq!(a.twin, b.twin, "{what}: twins");
    assert_eq!(a.edge, b.edge, "{what}: edge ids");
    assert_eq!(a.edge_count, b.edge_count, "{what}: edge count");
    assert_eq!(a.vertex_start, b.vertex_start, "{what}: vertex starts");
    assert_eq!(a.face_start, b.face_start, "{what}: face starts");
    assert_eq!(a.corner_face, b.corner_face, "{what}: corner faces");
    assert_eq!(a.quads, b.quads, "{what}: all quads");
}

/// `levels` fresh steps.
fn fresh(base: &PolyMesh, p: &Params, levels: u32) -> PolyMesh {
    let mut mesh = base.clone();
    for _ in 0..levels {
        mesh = step(&mesh, p);
    }
    mesh
}

/// Two triangles and a quad: not all quads, with a boundary.
fn mixed_mesh() -> Mesh {
    Mesh::new(
        vec![
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(1.0, 0.2, -1.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(2.0, -0.3, -1.0),
        ],
        vec![vec![0, 1, 3], vec![0, 3, 2], vec![1, 4, 5, 3]],
    )
    .unwrap()
}

#[test]
fn a_refiner_gives_the_bits_of_fresh_steps_whatever_it_refined_before() {
    let kobbelt = Params {
        tension: 0.1,
        ..params(Scheme::Interpolating, Preset::Kobbelt { omega: 1.0 })
    };
    let exam = params(Scheme::Interpolating, Preset::Exam);
    let cc = params(Scheme::CatmullClark, Preset::Exam);
    let torus = shapes::torus(12, 9, 1.0, 0.35).unwrap();
    let patch5 = shapes::extraordinary_patch(5, 3).unwrap();
    let patch3 = shapes::extraordinary_patch(3, 2).unwrap();
    // Larger to smaller meshes, deeper to shallower, scheme and rules
    // changing, the same request twice, and 0 levels.
    let runs: [(&str, &Mesh, &Params, u32); 11] = [
        ("torus", &torus, &exam, 3),
        ("patch5", &patch5, &exam, 3),
        ("patch5", &patch5, &exam, 3),
        ("cube", &shapes::cube(), &cc, 4),
        ("patch3", &patch3, &kobbelt, 2),
        ("torus", &torus, &cc, 1),
        ("mixed", &mixed_mesh(), &exam, 3),
        ("mixed", &mixed_mesh(), &cc, 2),
        ("icosahedron", &shapes::icosahedron_quads(), &kobbelt, 3),
        ("cube", &shapes::cube(), &exam, 0),
        ("patch5", &patch5, &cc, 2),
    ];
    let mut refiner = Refiner::new();
    for (i, &(name, mesh, p, levels)) in runs.iter().enumerate() {
        let what = format!("run {i}: {name}, {}, {levels} levels", p.scheme.id());
        let base = prepare(mesh, p.scheme).unwrap().mesh;
        let reused = refiner.subdivide(&base, p, levels).unwrap();
        assert_same_mesh(reused, &fresh(&base, p, levels), &what);
        assert_same_mesh(reused, &subdivide(mesh, p, levels).unwrap().poly, &what);
    }
}

#[test]
fn a_refiner_splits_other_faces_linearly_like_step() {
    // Given an unprepared mesh that is not all quads, the interpolating
    // step splits it first; the split is kept in the refiner's work space.
    let p = Params::default();
    let mut refiner = Refiner::new();
    for mesh in [mixed_mesh(), shapes::cube(), mixed_mesh()] {
        let base = PolyMesh::from_mesh(&mesh).unwrap();
        let reused = refiner.subdivide(&base, &p, 2).unwrap();
        assert_same_mesh(reused, &fresh(&base, &p, 2), "unprepared");
    }
}

#[test]
fn step_into_a_used_buffer_equals_a_fresh_step() {
    let exam = Params::default();
    let cc = params(Scheme::CatmullClark, Preset::Exam);
    let big = prepare(
        &shapes::torus(16, 12, 1.0, 0.3).unwrap(),
        Scheme::Interpolating,
    )
    .unwrap()
    .mesh;
    let mut out = PolyMesh::empty();
    step_into(&fresh(&big, &cc, 1), &cc, &mut out);
    for (mesh, p) in [
        (shapes::extraordinary_patch(5, 2).unwrap(), &exam),
        (mixed_mesh(), &exam),
        (mixed_mesh(), &cc),
        (shapes::cube(), &cc),
    ] {
        let base = PolyMesh::from_mesh(&mesh).unwrap();
        step_into(&base, p, &mut out);
        assert_same_mesh(&out, &step(&base, p), p.scheme.id());
    }
}

#[test]
fn a_refiner_refuses_and_cancels_like_subdivide_levels_and_recovers() {
    let base = prepare(&shapes::cube(), Scheme::Interpolating)
        .unwrap()
        .mesh;
    let p = Params::default();
    let mut refiner = Refiner::new();
    assert!(matches!(
        refiner.subdivide(&base, &p, 12),
        Err(SubdivisionError::TooLarge { levels: 12, .. })
    ));
    let bad = Params {
        tension: 1.0,
        ..Params::default()
    };
    assert_eq!(
        refiner.subdivide(&base, &bad, 2).unwrap_err(),
        SubdivisionError::Tension(1.0)
    );
    let mut seen = Vec::new();
    let e = refiner
        .subdivide_with(&base, &p, 4, &mut |level| {
            seen.push(level);
            level < 2
        })
        .unwrap_err();
    assert_eq!(e, SubdivisionError::Cancelled);
    assert_eq!(seen, [1, 2]);
    // A cancelled refinement leaves nothing behind that changes the next.
    let mut levels_done = 0;
    let reused = refiner
        .subdivide_with(&base, &p, 3, &mut |level| {
            levels_done = level;
            true
        })
        .unwrap();
    assert_eq!(levels_done, 3);
    assert_same_mesh(reused, &fresh(&base, &p, 3), "after a cancel");
    // No levels: the base itself.
    let same = refiner.subdivide(&base, &p, 0).unwrap();
    assert!(std::ptr::eq(same, &raw const base));
}

/// The face point of face `k` of vertex 0 in the fine mesh, and the edge
/// points around it, of an isolated extraordinary vertex of valence `n`.
fn kobbelt_face_by_hand(n: u32, omega: f64, tension: f64) -> (Vec3, Vec3, Vec3) {
    // Four rings: every edge point the face point of p's face 0 reads is
    // made from interior vertices.
    let mesh = shapes::extraordinary_patch(n, 4).unwrap();
    let poly = PolyMesh::from_mesh(&mesh).unwrap();
    let p = Params {
        scheme: Scheme::Interpolating,
        tension,
        rules: RuleSet::preset(Preset::Kobbelt { omega }),
    };
    let fine = step(&poly, &p);
    let v = poly.vertex_count();
    let e = poly.edge_count();
    let edge_point = |a: u32, b: u32| {
        let ring = poly.ring(a as usize);
        let k = ring.q.iter().position(|&x| x == b).unwrap();
        fine.positions()[v + poly.edge[ring.out[k] as usize] as usize]
    };
    // The quad across edge (a, b) from the face holding a's other
    // neighbour `other`: its edge opposite (a, b).
    let across = |a: u32, b: u32, other: u32| {
        let ring = poly.ring(a as usize);
        let m = ring.q.len();
        let k = ring.q.iter().position(|&x| x == b).unwrap();
        if ring.q[(k + 1) % m] == other {
            (ring.q[(k + m - 1) % m], ring.r[(k + m - 1) % m])
        } else {
            (ring.q[(k + 1) % m], ring.r[k])
        }
    };
    let ring = poly.ring(0);
    let (c0, c1, c2, c3) = (0, ring.q[0], ring.r[0], ring.q[1]);
    let rule = FourPoint::new(tension);
    let [wo, wi, _, _] = rule.weights().map(|w| w as f32);
    let line = |first: (u32, u32), second: (u32, u32), other0: u32, other1: u32| {
        let beyond0 = across(first.0, first.1, other0);
        let beyond1 = across(second.0, second.1, other1);
        wi * (edge_point(first.0, first.1) + edge_point(second.0, second.1))
            + wo * (edge_point(beyond0.0, beyond0.1) + edge_point(beyond1.0, beyond1.1))
    };
    let rows = line((c0, c1), (c3, c2), c3, c0);
    let columns = line((c1, c2), (c0, c3), c0, c1);
    // Face 0 of vertex 0 is the face of half-edge ring.out[0].
    let face = (ring.out[0] / 4) as usize;
    let got = fine.positions()[v + e + face];
    (got, rows, columns)
}

#[test]
fn kobbelt_face_points_are_the_four_point_rule_on_the_edge_points() {
    for n in [3, 5, 6] {
        for (omega, tension) in [(1.0, DEFAULT_TENSION), (0.5, 0.03)] {
            let (got, rows, columns) = kobbelt_face_by_hand(n, omega, tension);
            let mean = 0.5 * (rows + columns);
            assert!(
                got.distance(mean) < 1e-5,
                "valence {n}, ω {omega}: {got} vs {mean}"
            );
        }
    }
}

#[test]
fn kobbelt_rows_and_columns_differ_next_to_an_extraordinary_vertex() {
    // Rows minus columns is w(w − (½ + w)c)(r_{−2} − r_2) for face 0 of p,
    // c = ω/(4 + ω) (see `FourPoint::face_from_edge_points`); on the flat
    // patch the r's differ, so the two orders give different points and
    // only their mean treats both alike.
    for n in [3u32, 5, 6] {
        let (omega, tension) = (1.0, DEFAULT_TENSION);
        let (_, rows, columns) = kobbelt_face_by_hand(n, omega, tension);
        let mesh = shapes::extraordinary_patch(n, 4).unwrap();
        let poly = PolyMesh::from_mesh(&mesh).unwrap();
        let ring = poly.ring(0);
        let pos = poly.positions();
        let m = n as usize;
        let r = |i: usize| pos[ring.r[i % m] as usize];
        let c = omega / (4.0 + omega);
        let factor = (tension * (tension - (0.5 + tension) * c)) as f32;
        let expected = factor * (r(m - 2) - r(2));
        assert!(
            (rows - columns).distance(expected) < 1e-5,
            "valence {n}: {} vs {expected}",
            rows - columns
        );
        assert!(expected.length() > 1e-4, "valence {n}: the orders agree");
    }
}

#[test]
fn kobbelt_virtual_point_weights_at_valence_three_and_five() {
    // n = 3, ω = 1 (c = 1/5): q_i = 4/3 − 1; r_{−2} = r_1 has c twice:
    // r = −4c/3 + c·(1, 2, 1).
    let s = rules::kobbelt_virtual_point(3, 1.0);
    let c = 0.2;
    for (got, want) in s.q.iter().zip([1.0 / 3.0; 3]) {
        assert!((got - want).abs() < 1e-15, "{:?}", s.q);
    }
    for (got, want) in s.r.iter().zip([c, 2.0 * c, c].map(|x| x - 4.0 * c / 3.0)) {
        assert!((got - want).abs() < 1e-15, "{:?}", s.r);
    }
    assert!((s.sum() - 1.0).abs() < 1e-15);
    // n = 5: q = 4/5 − (1 at −1, 0, 1); r = −4c/5 + c at −2, −1, 0, 1.
    let s = rules::kobbelt_virtual_point(5, 1.0);
    let q = [-0.2, -0.2, 0.8, 0.8, -0.2];
    let r = [0.2 * c, 0.2 * c, -0.8 * c, 0.2 * c, 0.2 * c];
    for (got, want) in s.q.iter().zip(q) {
        assert!((got - want).abs() < 1e-15, "{:?}", s.q);
    }
    for (got, want) in s.r.iter().zip(r) {
        assert!((got - want).abs() < 1e-15, "{:?} vs {r:?}", s.r);
    }
    // Valence 4: the real opposite vertex q_2.
    let s = rules::kobbelt_virtual_point(4, 0.7);
    assert!(
        s.q.iter()
            .zip([0.0, 0.0, 1.0, 0.0])
            .all(|(a, b)| (a - b).abs() < 1e-15)
    );
    assert!(s.r.iter().all(|w| w.abs() < 1e-15), "{:?}", s.r);
}

#[test]
fn rule_files_keep_the_face_rule_and_old_files_get_the_presets() {
    let kobbelt = RuleSet::preset(Preset::Kobbelt { omega: 1.0 });
    assert_eq!(kobbelt.faces, FaceRule::FromEdgePoints);
    assert_eq!(RuleSet::preset(Preset::Exam).faces, FaceRule::TensorProduct);
    let back = RuleSet::from_json(&kobbelt.to_json()).unwrap();
    assert_eq!(back, kobbelt);
    // Kobbelt's virtual points with tensor-product faces: its own table,
    // read back as such, named custom.
    let mut hybrid = kobbelt.clone();
    hybrid.faces = FaceRule::TensorProduct;
    assert_eq!(hybrid.id(), "custom");
    assert_eq!(RuleSet::from_json(&hybrid.to_json()).unwrap(), hybrid);
    // A file without "faces" (written before it was a choice) takes the
    // base preset's rule.
    let old = kobbelt
        .to_json()
        .replace("\"faces\": \"from-edge-points\",", "");
    assert!(!old.contains("faces"), "{old}");
    assert_eq!(RuleSet::from_json(&old).unwrap(), kobbelt);
}

#[test]
fn rule_files_are_read_with_a_size_cap() {
    let dir = std::env::temp_dir().join(format!("gfxlab-rules-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.json");
    std::fs::write(&good, RuleSet::preset(Preset::Opposite).to_json()).unwrap();
    assert_eq!(
        RuleSet::read_file(&good).unwrap(),
        RuleSet::preset(Preset::Opposite)
    );
    let big = dir.join("big.json");
    std::fs::write(&big, vec![b' '; (rules::MAX_RULE_FILE_BYTES + 1) as usize]).unwrap();
    assert_eq!(
        RuleSet::read_file(&big),
        Err(rules::RuleFileError::TooLarge(
            rules::MAX_RULE_FILE_BYTES + 1
        ))
    );
    assert_eq!(
        RuleSet::from_bytes(&[0xff, 0xfe]),
        Err(rules::RuleFileError::NotText)
    );
    assert!(matches!(
        RuleSet::read_file(&dir.join("missing.json")),
        Err(rules::RuleFileError::Io(_))
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn params_serialise_as_scheme_tension_and_rules() {
    let p = params(Scheme::Interpolating, Preset::Kobbelt { omega: 0.8 });
    let text = serde_json::to_string(&p).unwrap();
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(value["scheme"], "interpolating");
    assert_eq!(value["tension"], DEFAULT_TENSION);
    assert_eq!(value["rules"]["format"], "gfxlab-rules");
    let back: Params = serde_json::from_str(&text).unwrap();
    assert_eq!(back, p);
    // The rules are validated on reading.
    let bad = text.replace("\"omega\":0.8", "\"omega\":80.0");
    assert!(serde_json::from_str::<Params>(&bad).is_err(), "{bad}");
}

#[test]
fn kobbelt_faces_are_the_tensor_faces_on_a_regular_mesh() {
    // A torus has no extraordinary vertex: Kobbelt's face points from the
    // edge points are the tensor product there, up to f32 rounding.
    let torus = shapes::torus(10, 8, 1.0, 0.4).unwrap();
    let base = prepare(&torus, Scheme::Interpolating).unwrap().mesh;
    let kobbelt = params(Scheme::Interpolating, Preset::Kobbelt { omega: 1.0 });
    let mut tensor = kobbelt.clone();
    tensor.rules.faces = FaceRule::TensorProduct;
    let apart = |mesh: &PolyMesh| {
        let (a, b) = (step(mesh, &kobbelt), step(mesh, &tensor));
        assert_eq!(a.vertex_count(), b.vertex_count());
        a.positions()
            .iter()
            .zip(b.positions())
            .map(|(x, y)| x.distance(*y))
            .fold(0.0, f32::max)
    };
    let worst = apart(&base);
    assert!(worst < 1e-6, "{worst}");
    // Next to an extraordinary vertex they are not.
    let patch = prepare(
        &shapes::extraordinary_patch(5, 3).unwrap(),
        Scheme::Interpolating,
    )
    .unwrap()
    .mesh;
    let worst = apart(&patch);
    assert!(worst > 1e-4, "{worst}");
}

#[test]
fn exam_and_opposite_only_coincide_exactly_at_valences_3_and_5() {
    let exam = RuleSet::preset(Preset::Exam);
    let opposite = RuleSet::preset(Preset::Opposite);
    let same: Vec<usize> = (3..=16)
        .filter(|&v| v != 4 && exam.same_stencils_at(&opposite, v))
        .collect();
    assert_eq!(same, [3, 5]);
    // Kobbelt's virtual point is another rule at every valence.
    let kobbelt = RuleSet::preset(Preset::Kobbelt { omega: 1.0 });
    assert!((3..=16).all(|v| v == 4 || !kobbelt.same_stencils_at(&exam, v)));
}

// ---- the parallel step ---------------------------------------------------

/// Every array of `m`, positions as bits.
fn arrays(m: &PolyMesh) -> (Vec<[u32; 3]>, [&[u32]; 6], u32, bool) {
    (
        m.positions
            .iter()
            .map(|p| p.to_array().map(f32::to_bits))
            .collect(),
        [
            &m.face_start,
            &m.corner_vertex,
            &m.corner_face,
            &m.twin,
            &m.edge,
            &m.vertex_start,
        ],
        m.edge_count,
        m.quads,
    )
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// Inputs whose later levels are refined in parallel: regular and closed, a
/// boundary with valence-5 and valence-3 vertices, triangles first.
fn parallel_inputs() -> Vec<(&'static str, Mesh, u32)> {
    vec![
        ("torus", shapes::torus(100, 100, 1.0, 0.35).unwrap(), 2),
        ("patch5", shapes::extraordinary_patch(5, 45).unwrap(), 2),
        ("patch3", shapes::extraordinary_patch(3, 20).unwrap(), 3),
        ("cube", shapes::cube(), 7),
        (
            "triangles",
            crate::tessellation::generate(
                &crate::tessellation::SphereSpec::Split {
                    base: crate::tessellation::Base::Icosahedron,
                    level: 3,
                },
                1.0,
            )
            .unwrap()
            .to_mesh()
            .unwrap(),
            3,
        ),
    ]
}

#[test]
fn parallel_steps_give_the_serial_bits() {
    for (name, mesh, k) in parallel_inputs() {
        for scheme in Scheme::ALL {
            for preset in PRESETS {
                let p = params(scheme, preset);
                let serial = crate::parallel::serially(|| levels(&mesh, &p, k));
                let finest = serial.last().unwrap().face_count();
                // The step into the finest level runs in parallel.
                assert!(
                    serial[serial.len() - 2].face_count() >= super::topology::PARALLEL_FACES,
                    "{name}: {finest} faces"
                );
                for threads in [2, 3] {
                    let par = pool(threads).install(|| levels(&mesh, &p, k));
                    for (level, (a, b)) in serial.iter().zip(&par).enumerate() {
                        assert!(
                            arrays(a) == arrays(b),
                            "{name} {scheme:?} {preset:?} level {level} on {threads} threads"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn a_kept_refiner_in_parallel_gives_the_serial_bits_after_a_larger_mesh() {
    let p = params(Scheme::Interpolating, Preset::Exam);
    let big = prepare(&shapes::torus(120, 120, 1.0, 0.3).unwrap(), p.scheme)
        .unwrap()
        .mesh;
    let patch = prepare(&shapes::extraordinary_patch(5, 45).unwrap(), p.scheme)
        .unwrap()
        .mesh;
    let serial = crate::parallel::serially(|| arrays(&step(&step(&patch, &p), &p)).0);
    pool(2).install(|| {
        let mut refiner = Refiner::new();
        for scheme in Scheme::ALL {
            let q = params(scheme, Preset::Exam);
            refiner.subdivide(&big, &q, 2).unwrap();
            let got = refiner.subdivide(&patch, &p, 2).unwrap();
            assert!(arrays(got).0 == serial, "after {scheme:?} of a larger mesh");
            // Again with every buffer of this size kept.
            let again = refiner.subdivide(&patch, &p, 2).unwrap();
            assert!(arrays(again).0 == serial);
        }
    });
}
