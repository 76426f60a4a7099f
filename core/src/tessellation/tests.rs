//! Tests of the whole module: exact counts, the geometry of every generated
//! sphere, the budget rules, published error values and invariances.

use glam::{DQuat, DVec3, Vec3};
use proptest::prelude::*;

use super::*;
use crate::stats::MeshStats;

const R: f32 = 1.5;

/// Twice the signed area vector of triangle `t`.
fn normal(mesh: &TriMesh, t: [u32; 3]) -> DVec3 {
    let p = |i: u32| mesh.positions[i as usize].as_dvec3();
    (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]))
}

/// Checks everything a generated sphere promises, independently of
/// [`metrics`] where possible, then that [`metrics`] and [`MeshStats`] agree.
#[track_caller]
fn check_sphere(mesh: &TriMesh, r: f32, what: &str) {
    let rr = f64::from(r);
    for (i, p) in mesh.positions.iter().enumerate() {
        let off = (p.as_dvec3().length() - rr).abs();
        assert!(
            off <= 1e-6 * rr,
            "{what}: vertex {i} {p} is {off} off the sphere"
        );
    }
    // No two vertices at the same position (−0 and +0 are the same).
    let mut keys: Vec<[u32; 3]> = mesh
        .positions
        .iter()
        .map(|p| (*p + Vec3::ZERO).to_array().map(f32::to_bits))
        .collect();
    keys.sort_unstable();
    assert!(
        keys.windows(2).all(|w| w[0] != w[1]),
        "{what}: two vertices share a position"
    );
    let mut used = vec![false; mesh.positions.len()];
    for (f, &t) in mesh.triangles.iter().enumerate() {
        for i in t {
            used[i as usize] = true;
        }
        let n = normal(mesh, t);
        assert!(
            n.length() > 1e-12 * rr * rr,
            "{what}: triangle {f} {t:?} has zero area"
        );
        let centroid: DVec3 = t
            .iter()
            .map(|&i| mesh.positions[i as usize].as_dvec3())
            .sum();
        assert!(
            n.dot(centroid) > 0.0,
            "{what}: triangle {f} {t:?} faces inwards"
        );
    }
    assert!(used.iter().all(|&u| u), "{what}: a vertex is not used");
    // Every directed edge once, and its reverse present: each edge is used
    // by exactly two triangles in opposite directions.
    let mut directed: Vec<(u32, u32)> = mesh
        .triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .collect();
    directed.sort_unstable();
    assert!(
        directed.windows(2).all(|w| w[0] != w[1]),
        "{what}: a directed edge is used twice"
    );
    for &(a, b) in &directed {
        assert!(
            directed.binary_search(&(b, a)).is_ok(),
            "{what}: edge {a}->{b} has no opposite"
        );
    }

    let m = metrics(mesh, r);
    assert!(m.closed_manifold, "{what}: not a closed manifold");
    assert_eq!(m.euler, 2, "{what}: Euler characteristic");
    assert_eq!(m.edges * 2, directed.len() as u64, "{what}: edges");
    let stats = MeshStats::of(&mesh.to_mesh().unwrap());
    assert_eq!(
        (
            stats.vertices as u64,
            stats.edges as u64,
            stats.faces as u64,
            stats.euler_characteristic
        ),
        (m.vertices, m.edges, m.faces, 2),
        "{what}: MeshStats"
    );
    assert_eq!(
        (
            stats.boundary_edges,
            stats.non_manifold_edges,
            stats.isolated_vertices
        ),
        (0, 0, 0),
        "{what}"
    );
}

/// Generates `spec`, checks it, and checks the closed-form counts.
#[track_caller]
fn check_spec(spec: SphereSpec) -> TriMesh {
    let mesh = generate(&spec, R).unwrap();
    let what = spec.label();
    check_sphere(&mesh, R, &what);
    let m = metrics(&mesh, R);
    assert_eq!(
        (m.vertices, m.edges, m.faces),
        (
            spec.vertex_count(),
            spec.edge_count(),
            spec.triangle_count()
        ),
        "{what}: V, E, F"
    );
    mesh
}

#[test]
fn split_counts_for_every_base_and_level() {
    for base in Base::ALL {
        for level in 0..=6 {
            let spec = SphereSpec::Split { base, level };
            let f = base.faces() * 4u64.pow(level);
            assert_eq!(spec.triangle_count(), f);
            assert_eq!(spec.vertex_count(), f / 2 + 2);
            assert_eq!(spec.edge_count(), 3 * f / 2);
            check_spec(spec);
        }
    }
    // Published counts.
    let ico = |level| {
        let s = SphereSpec::Split {
            base: Base::Icosahedron,
            level,
        };
        (s.vertex_count(), s.edge_count(), s.triangle_count())
    };
    assert_eq!(ico(0), (12, 30, 20));
    assert_eq!(ico(1), (42, 120, 80));
    assert_eq!(ico(2), (162, 480, 320));
    assert_eq!(ico(8), (655_362, 1_966_080, 1_310_720));
    let tet = SphereSpec::Split {
        base: Base::Tetrahedron,
        level: 0,
    };
    assert_eq!(
        (tet.vertex_count(), tet.edge_count(), tet.triangle_count()),
        (4, 6, 4)
    );
    let oct = SphereSpec::Split {
        base: Base::Octahedron,
        level: 1,
    };
    assert_eq!(
        (oct.vertex_count(), oct.edge_count(), oct.triangle_count()),
        (18, 48, 32)
    );
}

#[test]
fn uv_counts_and_geometry() {
    for (n, m) in [
        (3, 3),
        (3, 4),
        (3, 10),
        (4, 3),
        (5, 8),
        (9, 16),
        (17, 32),
        (40, 7),
    ] {
        let spec = SphereSpec::Uv {
            rings: n,
            segments: m,
        };
        let (n64, m64) = (u64::from(n), u64::from(m));
        assert_eq!(spec.triangle_count(), 2 * m64 * (n64 - 2));
        assert_eq!(spec.vertex_count(), m64 * (n64 - 2) + 2);
        assert_eq!(spec.edge_count(), 3 * m64 * (n64 - 2));
        let mesh = check_spec(spec);
        // One vertex per pole, shared by the whole fan.
        let north = Vec3::new(0.0, R, 0.0);
        let south = -north;
        assert_eq!(mesh.positions.iter().filter(|p| **p == north).count(), 1);
        assert_eq!(mesh.positions.iter().filter(|p| **p == south).count(), 1);
        let pole_valence = mesh.triangles.iter().filter(|t| t.contains(&0)).count();
        assert_eq!(pole_valence, m as usize);
    }
    assert_eq!(
        SphereSpec::Uv {
            rings: 3,
            segments: 3
        }
        .triangle_count(),
        6
    );
}

#[test]
fn geodesic_and_cube_counts_and_geometry() {
    for base in Base::ALL {
        for frequency in (1..=7).chain([16]) {
            let spec = SphereSpec::Geodesic { base, frequency };
            let f = u64::from(frequency);
            assert_eq!(spec.triangle_count(), base.faces() * f * f);
            check_spec(spec);
        }
    }
    assert_eq!(
        SphereSpec::Geodesic {
            base: Base::Icosahedron,
            frequency: 5
        }
        .vertex_count(),
        10 * 25 + 2
    );
    for k in (1..=6).chain([16]) {
        let kk = u64::from(k) * u64::from(k);
        for spec in [
            SphereSpec::NormalizedCube { subdivisions: k },
            SphereSpec::SpherifiedCube { subdivisions: k },
        ] {
            assert_eq!(spec.triangle_count(), 12 * kk);
            assert_eq!(spec.vertex_count(), 6 * kk + 2);
            check_spec(spec);
        }
    }
}

#[test]
fn spherified_cube_is_more_even_than_normalized() {
    let normalized = metrics(
        &generate(&SphereSpec::NormalizedCube { subdivisions: 8 }, R).unwrap(),
        R,
    );
    let spherified = metrics(
        &generate(&SphereSpec::SpherifiedCube { subdivisions: 8 }, R).unwrap(),
        R,
    );
    assert!(
        spherified.area_ratio < normalized.area_ratio,
        "{spherified:?} vs {normalized:?}"
    );
}

#[test]
fn platonic_solids_match_their_split_level_zero() {
    for base in Base::ALL {
        let solid = platonic(base, R);
        assert_eq!(
            generate(&SphereSpec::Split { base, level: 0 }, R).unwrap(),
            solid
        );
        check_sphere(&solid, R, base.id());
        assert_eq!(solid.triangles.len() as u64, base.faces());
    }
}

#[test]
fn split_step_keeps_both_halves() {
    let mut mesh = platonic(Base::Octahedron, R);
    for level in 1..=4 {
        let step = split_step(&mesh, R).unwrap();
        let v = mesh.positions.len() as u32;
        assert_eq!(step.new_vertices.start, v);
        assert_eq!(step.split.triangles, step.pushed.triangles);
        assert_eq!(step.split.positions.len(), step.pushed.positions.len());
        assert_eq!(step.split.positions[..v as usize], mesh.positions[..]);
        assert_eq!(step.pushed.positions[..v as usize], mesh.positions[..]);
        // The split half is the old shape: every new vertex is the midpoint
        // of an old edge, strictly inside the sphere; pushed, it is on it.
        for i in step.new_vertices.clone() {
            let flat = step.split.positions[i as usize];
            let pushed = step.pushed.positions[i as usize];
            assert!(flat.length() < R * 0.999);
            assert!((pushed.length() - R).abs() < 1e-6 * R);
            assert!(flat.normalize().dot(pushed.normalize()) > 1.0 - 1e-6);
        }
        // The first new triangle's second corner is the midpoint of the
        // first old triangle's first edge.
        let old = &mesh.triangles[0];
        let ab = step.split.triangles[0][1];
        let expected = (mesh.positions[old[0] as usize] + mesh.positions[old[1] as usize]) * 0.5;
        assert!((step.split.positions[ab as usize] - expected).length() < 1e-6);
        assert_eq!(
            step.new_vertices.len() as u64,
            3 * mesh.triangles.len() as u64 / 2,
            "one midpoint per edge"
        );
        let generated = generate(
            &SphereSpec::Split {
                base: Base::Octahedron,
                level,
            },
            R,
        )
        .unwrap();
        // The same mesh as generate's; from level 2 on the midpoints are
        // numbered in another order.
        assert_eq!(
            shape_of(&generated),
            shape_of(&step.pushed),
            "level {level}"
        );
        if level == 1 {
            assert_eq!(generated, step.pushed);
        }
        mesh = step.pushed;
    }
}

/// A mesh independent of its vertex numbering: the sorted positions, and
/// the sorted triangles as position triples, each starting at its smallest
/// corner (the winding kept).
fn shape_of(mesh: &TriMesh) -> (Vec<[u32; 3]>, Vec<[[u32; 3]; 3]>) {
    let key = |i: u32| {
        (mesh.positions[i as usize] + Vec3::ZERO)
            .to_array()
            .map(f32::to_bits)
    };
    let mut triangles: Vec<[[u32; 3]; 3]> = mesh
        .triangles
        .iter()
        .map(|&[a, b, c]| {
            let t = [key(a), key(b), key(c)];
            let first = (0..3).min_by_key(|&k| t[k]).unwrap_or(0);
            [t[first], t[(first + 1) % 3], t[(first + 2) % 3]]
        })
        .collect();
    triangles.sort_unstable();
    (position_set(mesh), triangles)
}

/// The positions of `mesh` as a sorted list of bit patterns.
fn position_set(mesh: &TriMesh) -> Vec<[u32; 3]> {
    let mut v: Vec<[u32; 3]> = mesh
        .positions
        .iter()
        .map(|p| (*p + Vec3::ZERO).to_array().map(f32::to_bits))
        .collect();
    v.sort_unstable();
    v
}

/// Largest distance from a point of `a` to the nearest point of `b`.
fn farthest_from(a: &TriMesh, b: &TriMesh) -> f32 {
    a.positions
        .iter()
        .map(|p| {
            b.positions
                .iter()
                .map(|q| p.distance(*q))
                .fold(f32::INFINITY, f32::min)
        })
        .fold(0.0, f32::max)
}

#[test]
fn geodesic_frequency_and_split_levels_agree_where_they_coincide() {
    for base in Base::ALL {
        let geo = |frequency| generate(&SphereSpec::Geodesic { base, frequency }, R).unwrap();
        let split = |level| generate(&SphereSpec::Split { base, level }, R).unwrap();
        // f = 1 is the base itself, bit for bit.
        assert_eq!(geo(1), split(0));
        // f = 2^n and level n: the same counts...
        for n in 0..=5u32 {
            let g = SphereSpec::Geodesic {
                base,
                frequency: 1 << n,
            };
            let s = SphereSpec::Split { base, level: n };
            assert_eq!(
                (g.triangle_count(), g.vertex_count(), g.edge_count()),
                (s.triangle_count(), s.vertex_count(), s.edge_count())
            );
        }
        for n in 0..=4u32 {
            let (g, s) = (geo(1 << n), split(n));
            assert_eq!(
                (g.positions.len(), g.triangles.len()),
                (s.positions.len(), s.triangles.len())
            );
        }
        // ...and for f = 2 the same vertex set (edge midpoints pushed out).
        let (g, s) = (geo(2), split(1));
        assert!(farthest_from(&g, &s) < 1e-6 * R);
        assert!(farthest_from(&s, &g) < 1e-6 * R);
        // From f = 4 on the points differ: the geodesic grid is evenly
        // spaced on the flat face, the repeated split halves the arcs.
        let (g, s) = (geo(4), split(2));
        assert!(farthest_from(&s, &g) > 1e-3 * R, "{base:?}");
        // The coarse levels' vertices are kept exactly in both hierarchies.
        for f in 1..=4 {
            let (coarse, fine) = (position_set(&geo(f)), position_set(&geo(2 * f)));
            assert!(coarse.iter().all(|p| fine.binary_search(p).is_ok()));
        }
        for n in 0..4 {
            let (coarse, fine) = (split(n), split(n + 1));
            assert_eq!(
                fine.positions[..coarse.positions.len()],
                coarse.positions[..]
            );
        }
    }
}

// ---- published error values -------------------------------------------

#[test]
fn icosahedron_published_deviations() {
    let mesh = platonic(Base::Icosahedron, R);
    let m = metrics(&mesh, R);
    // 1 − inradius/circumradius = 1 − √((5 + 2√5)/15).
    let face = 1.0 - ((5.0 + 2.0 * 5f64.sqrt()) / 15.0).sqrt();
    assert!((face - 0.205_346).abs() < 1e-6);
    assert!(
        (m.max_deviation - 0.205_346).abs() < 1e-6,
        "{}",
        m.max_deviation
    );
    assert!((m.max_deviation - face).abs() < 1e-6);
    let edge = edge_deviation(&mesh, R);
    assert!((edge - 0.149_349).abs() < 1e-6, "{edge}");
    assert!(
        m.mean_deviation > 0.0 && m.mean_deviation < face,
        "{}",
        m.mean_deviation
    );
    eprintln!("icosahedron mean deviation {}", m.mean_deviation);
    // Area and volume of the icosahedron with circumradius 1:
    // a = 1/sin(2π/5), A = 5√3·a², V = 5(3 + √5)a³/12.
    let a = 1.0 / (2.0 * std::f64::consts::PI / 5.0).sin();
    let area = 5.0 * 3f64.sqrt() * a * a;
    let volume = 5.0 * (3.0 + 5f64.sqrt()) * a * a * a / 12.0;
    let pi = std::f64::consts::PI;
    assert!((m.area_error - (area / (4.0 * pi) - 1.0)).abs() < 1e-6);
    assert!((m.volume_error - (volume / (4.0 * pi / 3.0) - 1.0)).abs() < 1e-6);
    assert!((m.area_ratio - 1.0).abs() < 1e-5);
    assert!((m.min_angle_deg - 60.0).abs() < 1e-4);
    assert!((m.max_angle_deg - 60.0).abs() < 1e-4);
}

#[test]
fn other_solids_deviations() {
    // Tetrahedron: inradius 1/3, midradius 1/√3; octahedron 1/√3, 1/√2.
    let cases = [
        (Base::Tetrahedron, 1.0 - 1.0 / 3.0, 1.0 - 1.0 / 3f64.sqrt()),
        (
            Base::Octahedron,
            1.0 - 1.0 / 3f64.sqrt(),
            1.0 - 0.5f64.sqrt(),
        ),
    ];
    for (base, face, edge) in cases {
        let mesh = platonic(base, R);
        let m = metrics(&mesh, R);
        assert!((m.max_deviation - face).abs() < 1e-6, "{base:?}");
        assert!((edge_deviation(&mesh, R) - edge).abs() < 1e-6, "{base:?}");
    }
}

/// `∫ (r − |p|) dA / (A r)` over one face by brute force: the centroid rule
/// on `n²` sub-triangles, at `n` and `2n`, extrapolated (Richardson, error
/// `O(1/n²)`).
fn brute_mean_deviation(a: DVec3, b: DVec3, c: DVec3, r: f64, n: u32) -> f64 {
    let once = |n: u32| {
        let m = f64::from(n);
        let (e1, e2) = ((b - a) / m, (c - a) / m);
        let mut sum = 0.0;
        for j in 0..n {
            for i in 0..n - j {
                let p = a + e1 * f64::from(i) + e2 * f64::from(j);
                sum += r - ((p + p + e1 + p + e2) / 3.0).length();
                if i + j + 1 < n {
                    sum += r - ((p + e1 + p + e1 + e2 + p + e2) / 3.0).length();
                }
            }
        }
        sum / (m * m) / r
    };
    (4.0 * once(2 * n) - once(n)) / 3.0
}

#[test]
fn mean_deviation_matches_brute_force_integration() {
    for base in Base::ALL {
        let mesh = platonic(base, R);
        let m = metrics(&mesh, R);
        // All faces are congruent, so one face's mean is the mesh's.
        let t = mesh.triangles[0];
        let p = |i: u32| mesh.positions[i as usize].as_dvec3();
        let brute = brute_mean_deviation(p(t[0]), p(t[1]), p(t[2]), f64::from(R), 300);
        assert!(
            (m.mean_deviation - brute).abs() < 1e-7 * brute,
            "{base:?}: {} vs {brute}",
            m.mean_deviation
        );
    }
}

#[test]
fn max_deviation_is_at_the_closest_point_not_only_at_samples() {
    // A triangle whose plane's foot point lies outside it: the nearest
    // point is on an edge, not at a vertex, midpoint or centroid.
    let mesh = TriMesh {
        positions: vec![
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.9, 0.9, 0.1),
        ],
        triangles: vec![[0, 1, 2]],
    };
    let m = metrics(&mesh, 1.0);
    // Closest point: the midpoint of edge 0–1, at distance 1/√2.
    assert!((m.max_deviation - (1.0 - 0.5f64.sqrt())).abs() < 1e-7);
    // The foot of the perpendicular (0, 0, 0.3) inside the triangle: the
    // corners give only 1.4457 − 1, the centroid 1 − 0.4485.
    let mesh = TriMesh {
        positions: vec![
            Vec3::new(-1.0, -1.0, 0.3),
            Vec3::new(1.0, -1.0, 0.3),
            Vec3::new(0.0, 1.0, 0.3),
        ],
        triangles: vec![[0, 1, 2]],
    };
    let m = metrics(&mesh, 1.0);
    assert!((m.max_deviation - 0.7).abs() < 1e-7, "{}", m.max_deviation);
}

// ---- invariance --------------------------------------------------------

/// A few fixed, arbitrary rotations.
fn rotations() -> Vec<DQuat> {
    vec![
        DQuat::from_axis_angle(DVec3::new(0.3, -0.5, 0.8).normalize(), 1.234),
        DQuat::from_axis_angle(DVec3::new(-0.9, 0.1, 0.2).normalize(), 2.9),
        DQuat::from_euler(glam::EulerRot::YXZ, 0.7, -1.1, 0.05),
    ]
}

#[track_caller]
fn assert_rel(a: f64, b: f64, tolerance: f64, what: &str) {
    assert!(
        (a - b).abs() <= tolerance * a.abs().max(b.abs()),
        "{what}: {a} vs {b}"
    );
}

#[track_caller]
fn assert_same_measures(a: &Metrics, b: &Metrics, tolerance: f64, what: &str) {
    assert_eq!(
        (a.vertices, a.edges, a.faces, a.euler, a.closed_manifold),
        (b.vertices, b.edges, b.faces, b.euler, b.closed_manifold)
    );
    assert_rel(a.max_deviation, b.max_deviation, tolerance, what);
    assert_rel(a.mean_deviation, b.mean_deviation, tolerance, what);
    assert_rel(a.area_error, b.area_error, tolerance, what);
    assert_rel(a.volume_error, b.volume_error, tolerance, what);
    assert_rel(a.area_ratio, b.area_ratio, tolerance, what);
    assert_rel(a.min_angle_deg, b.min_angle_deg, tolerance, what);
    assert_rel(a.max_angle_deg, b.max_angle_deg, tolerance, what);
}

#[test]
fn metrics_do_not_depend_on_the_frame() {
    let specs = [
        SphereSpec::Split {
            base: Base::Icosahedron,
            level: 0,
        },
        SphereSpec::Split {
            base: Base::Tetrahedron,
            level: 3,
        },
        SphereSpec::Uv {
            rings: 9,
            segments: 16,
        },
        SphereSpec::Geodesic {
            base: Base::Octahedron,
            frequency: 5,
        },
        SphereSpec::NormalizedCube { subdivisions: 4 },
        SphereSpec::SpherifiedCube { subdivisions: 3 },
    ];
    let r = f64::from(R);
    for spec in specs {
        let mesh = generate(&spec, R).unwrap();
        let positions: Vec<DVec3> = mesh.positions.iter().map(|p| p.as_dvec3()).collect();
        let base = metrics_f64(&positions, &mesh.triangles, r);
        assert_eq!(base, metrics(&mesh, R));
        // Arbitrary rotations, applied in f64.
        for q in rotations() {
            let turned: Vec<DVec3> = positions.iter().map(|p| q * *p).collect();
            let m = metrics_f64(&turned, &mesh.triangles, r);
            assert_same_measures(&base, &m, 1e-9, &spec.label());
        }
        // Rotations that are exact in f32 (axis permutations and sign
        // flips), applied to the f32 mesh itself.
        let swaps: [fn(Vec3) -> Vec3; 3] = [
            |p| Vec3::new(p.y, p.z, p.x),
            |p| Vec3::new(-p.x, p.z, p.y),
            |p| Vec3::new(p.z, -p.y, p.x),
        ];
        for swap in swaps {
            let turned = TriMesh {
                positions: mesh.positions.iter().map(|p| swap(*p)).collect(),
                triangles: mesh.triangles.clone(),
            };
            assert_same_measures(&base, &metrics(&turned, R), 1e-9, &spec.label());
        }
        // Scaling the sphere and the mesh together changes nothing relative.
        let big = generate(&spec, 2.0 * R).unwrap();
        assert_same_measures(&base, &metrics(&big, 2.0 * R), 1e-5, &spec.label());
    }
}

#[test]
fn metrics_are_the_same_with_more_threads_or_fewer() {
    let mesh = generate(
        &SphereSpec::Split {
            base: Base::Icosahedron,
            level: 4,
        },
        R,
    )
    .unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let one = pool.install(|| metrics(&mesh, R));
    assert_eq!(one, metrics(&mesh, R));
}

// ---- metrics on meshes that are not spheres ----------------------------

#[test]
fn metrics_never_panic_and_flag_broken_meshes() {
    let tet = platonic(Base::Tetrahedron, 1.0);
    assert!(metrics(&tet, 1.0).closed_manifold);
    // Empty.
    let m = metrics(&TriMesh::default(), 1.0);
    assert_eq!((m.vertices, m.edges, m.faces, m.euler), (0, 0, 0, 0));
    assert!(!m.closed_manifold);
    assert!((m.area_error + 1.0).abs() < 1e-12);
    // Open: one triangle.
    let one = TriMesh {
        positions: tet.positions.clone(),
        triangles: vec![tet.triangles[0]],
    };
    let m = metrics(&one, 1.0);
    assert!(!m.closed_manifold);
    assert_eq!((m.edges, m.faces), (3, 1));
    // A flipped triangle.
    let mut flipped = tet.clone();
    flipped.triangles[0].swap(1, 2);
    assert!(!metrics(&flipped, 1.0).closed_manifold);
    // An index out of range.
    let mut bad = tet.clone();
    bad.triangles[0][0] = 99;
    let m = metrics(&bad, 1.0);
    assert!(!m.closed_manifold);
    assert_eq!(m.faces, 4);
    // An unused vertex.
    let mut extra = tet.clone();
    extra.positions.push(Vec3::ONE);
    let m = metrics(&extra, 1.0);
    assert!(!m.closed_manifold);
    assert_eq!(m.euler, 3);
    // Two tetrahedra sharing one vertex: every edge is fine, the vertex is
    // not (two fans).
    let mut bowtie = tet.clone();
    let shift = Vec3::new(2.0, 2.0, 2.0);
    bowtie
        .positions
        .extend(tet.positions[1..].iter().map(|p| -(*p) + shift));
    // The copy's vertex 0 is the original's vertex 0.
    let map = |i: u32| if i == 0 { 0 } else { i + 3 };
    let copy: Vec<[u32; 3]> = tet
        .triangles
        .iter()
        .map(|t| [map(t[0]), map(t[1]), map(t[2])])
        .collect();
    bowtie.triangles.extend(copy);
    let m = metrics(&bowtie, 1.0);
    assert_eq!((m.vertices, m.edges, m.faces), (7, 12, 8));
    assert!(!m.closed_manifold);
    // A degenerate triangle and a zero radius: no panic.
    let degenerate = TriMesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0],
        triangles: vec![[0, 1, 2], [0, 0, 1]],
    };
    let m = metrics(&degenerate, 1.0);
    assert!(!m.closed_manifold);
    assert!(m.area_ratio.is_nan() || m.area_ratio.is_infinite());
    assert!(m.min_angle_deg.abs() < 1e-12);
    let _ = metrics(&tet, 0.0);
    let _ = metrics(&tet, f32::NAN);
    let _ = edge_deviation(&degenerate, 1.0);
}

// ---- budgets -----------------------------------------------------------

/// The spec one step above `spec` (what [`Fit::Nearest`] may choose).
fn above(spec: SphereSpec) -> SphereSpec {
    match spec {
        SphereSpec::Split { base, level } => SphereSpec::Split {
            base,
            level: level + 1,
        },
        SphereSpec::Geodesic { base, frequency } => SphereSpec::Geodesic {
            base,
            frequency: frequency + 1,
        },
        SphereSpec::Uv { rings, segments } => SphereSpec::Uv {
            rings: rings + 1,
            segments,
        },
        SphereSpec::NormalizedCube { subdivisions } => SphereSpec::NormalizedCube {
            subdivisions: subdivisions + 1,
        },
        SphereSpec::SpherifiedCube { subdivisions } => SphereSpec::SpherifiedCube {
            subdivisions: subdivisions + 1,
        },
    }
}

/// The budget rules, checked against their definitions.
fn check_budget(method: Method, budget: u64) {
    let under = plan(method, budget, Fit::Under).unwrap();
    assert_eq!(under.method(), method);
    let count = under.triangle_count();
    assert!(count <= budget, "{method:?} {budget}: {count}");
    let next = above(under);
    assert!(
        next.triangle_count() > budget,
        "{method:?} {budget}: not the largest"
    );
    if let SphereSpec::Uv { rings, segments } = under {
        let m = budget.isqrt().max(3);
        assert_eq!(u64::from(segments), m);
        assert_eq!(u64::from(rings), 2 + budget / (2 * m));
    }
    let nearest = plan(method, budget, Fit::Nearest).unwrap();
    let up = next.triangle_count();
    let expected = if up <= MAX_TRIANGLES && up - budget < budget - count {
        next
    } else {
        under
    };
    assert_eq!(nearest, expected, "{method:?} {budget}");
}

#[test]
fn every_budget_up_to_5000_follows_the_rules() {
    for method in Method::ALL {
        for budget in method.min_triangles()..=5000 {
            check_budget(method, budget);
        }
    }
}

#[test]
fn split_budget_boundaries() {
    for base in Base::ALL {
        let method = Method::Split(base);
        for n in 0..=8u32 {
            let d = base.faces() * 4u64.pow(n);
            let level = |budget, fit| match plan(method, budget, fit).unwrap() {
                SphereSpec::Split { level, .. } => level,
                other => panic!("{other:?}"),
            };
            assert_eq!(level(d, Fit::Under), n);
            assert_eq!(level(d + 1, Fit::Under), n);
            assert_eq!(level(d, Fit::Nearest), n);
            assert_eq!(level(d + 1, Fit::Nearest), n);
            if n > 0 {
                assert_eq!(level(d - 1, Fit::Under), n - 1);
                // d − 1 is 1 below level n and far above level n − 1.
                assert_eq!(level(d - 1, Fit::Nearest), n);
            } else {
                assert!(matches!(
                    plan(method, d - 1, Fit::Under),
                    Err(TessError::BudgetTooSmall { .. })
                ));
            }
            // Halfway between d and 4d is 2.5d: a tie goes below.
            let half = d * 5 / 2;
            assert_eq!(level(half, Fit::Nearest), n);
            assert_eq!(level(half + 1, Fit::Nearest), n + 1);
            assert_eq!(level(half + 1, Fit::Under), n);
        }
    }
}

#[test]
fn uv_geodesic_and_cube_budget_boundaries() {
    let uv = |d| plan(Method::Uv, d, Fit::Under).unwrap();
    assert_eq!(
        uv(6),
        SphereSpec::Uv {
            rings: 3,
            segments: 3
        }
    );
    assert_eq!(
        uv(8),
        SphereSpec::Uv {
            rings: 3,
            segments: 3
        }
    );
    assert_eq!(
        uv(100),
        SphereSpec::Uv {
            rings: 7,
            segments: 10
        }
    );
    assert_eq!(
        uv(1000),
        SphereSpec::Uv {
            rings: 18,
            segments: 31
        }
    );
    assert_eq!(uv(1000).triangle_count(), 992);
    // m = 32 for 1030: 2·32·16 = 1024 below, 1088 above.
    assert_eq!(
        plan(Method::Uv, 1030, Fit::Nearest)
            .unwrap()
            .triangle_count(),
        1024
    );
    // m = 30 for 959 (30² = 900): 900 below, 960 above (closer).
    assert_eq!(
        plan(Method::Uv, 959, Fit::Nearest).unwrap(),
        SphereSpec::Uv {
            rings: 18,
            segments: 30
        }
    );
    for base in Base::ALL {
        for f in 1..=60u64 {
            let d = base.faces() * f * f;
            for budget in [d - 1, d, d + 1] {
                check_budget(Method::Geodesic(base), budget.max(base.faces()));
            }
            let got = |budget| plan(Method::Geodesic(base), budget, Fit::Under).unwrap();
            assert_eq!(u64::from(got(d).parameter()), f);
            assert_eq!(u64::from(got(d + 1).parameter()), f);
            if f > 1 {
                assert_eq!(u64::from(got(d - 1).parameter()), f - 1);
            }
        }
    }
    for method in [Method::NormalizedCube, Method::SpherifiedCube] {
        for k in 1..=60u64 {
            let d = 12 * k * k;
            let got = |budget| plan(method, budget, Fit::Under).unwrap();
            assert_eq!(u64::from(got(d).parameter()), k);
            assert_eq!(u64::from(got(d + 1).parameter()), k);
            if k > 1 {
                assert_eq!(u64::from(got(d - 1).parameter()), k - 1);
            }
        }
    }
}

#[test]
fn budgets_below_the_smallest_mesh_say_the_minimum() {
    for method in Method::ALL {
        let minimum = method.min_triangles();
        for budget in [0, minimum - 1] {
            for fit in [Fit::Under, Fit::Nearest] {
                let err = plan(method, budget, fit).unwrap_err();
                assert_eq!(
                    err,
                    TessError::BudgetTooSmall {
                        method,
                        budget,
                        minimum
                    }
                );
                let message = err.to_string();
                assert!(
                    message.contains(&format!("at least {minimum}")),
                    "{message}"
                );
                assert!(message.contains(method.title()), "{message}");
            }
        }
        let spec = plan(method, minimum, Fit::Under).unwrap();
        assert_eq!(spec.triangle_count(), minimum);
    }
    assert_eq!(Method::Split(Base::Icosahedron).min_triangles(), 20);
    assert_eq!(Method::Uv.min_triangles(), 6);
    assert_eq!(Method::NormalizedCube.min_triangles(), 12);
}

#[test]
fn budgets_at_and_over_the_cap() {
    for method in Method::ALL {
        for fit in [Fit::Under, Fit::Nearest] {
            let spec = plan(method, MAX_TRIANGLES, fit).unwrap();
            assert!(spec.triangle_count() <= MAX_TRIANGLES, "{spec:?}");
            let err = plan(method, MAX_TRIANGLES + 1, fit).unwrap_err();
            assert_eq!(
                err,
                TessError::BudgetTooLarge {
                    budget: MAX_TRIANGLES + 1,
                    maximum: MAX_TRIANGLES
                }
            );
            assert!(err.to_string().contains("20000000"));
        }
    }
    assert_eq!(
        plan(Method::Uv, MAX_TRIANGLES, Fit::Under).unwrap(),
        SphereSpec::Uv {
            rings: 2238,
            segments: 4472
        }
    );
    assert!(matches!(
        plan(Method::Uv, u64::MAX, Fit::Nearest),
        Err(TessError::BudgetTooLarge { .. })
    ));
}

#[test]
fn budget_share_is_count_over_budget() {
    let spec = plan(Method::Split(Base::Icosahedron), 1000, Fit::Under).unwrap();
    assert_eq!(spec.triangle_count(), 320);
    assert!((budget_share(&spec, 1000) - 0.32).abs() < 1e-12);
    assert!(budget_share(&spec, 0).is_infinite());
}

proptest! {
    #[test]
    fn random_budgets_follow_the_rules(budget in 0u64..=MAX_TRIANGLES, index in 0usize..9) {
        let method = Method::ALL[index];
        if budget < method.min_triangles() {
            let refused = matches!(
                plan(method, budget, Fit::Under),
                Err(TessError::BudgetTooSmall { .. })
            );
            prop_assert!(refused);
        } else {
            check_budget(method, budget);
        }
    }
}

// ---- generate: refusals ------------------------------------------------

#[test]
fn the_cap_refuses_without_building() {
    let spec = SphereSpec::Split {
        base: Base::Icosahedron,
        level: 12,
    };
    let start = std::time::Instant::now();
    let err = generate(&spec, 1.0).unwrap_err();
    assert!(start.elapsed().as_millis() < 100, "refused up front");
    let triangles = 20 * 4u64.pow(12);
    assert_eq!(
        err,
        TessError::TooLarge {
            triangles,
            bytes_needed: 12 * (triangles + triangles / 2 + 2),
        }
    );
    let message = err.to_string();
    assert!(message.contains("would need about 6.0 GB"), "{message}");
    assert!(message.contains("335544320"), "{message}");
    // Just over the cap, and absurd parameters: refused, no overflow.
    let over = [
        SphereSpec::Split {
            base: Base::Icosahedron,
            level: 10,
        },
        SphereSpec::Split {
            base: Base::Tetrahedron,
            level: u32::MAX,
        },
        SphereSpec::Geodesic {
            base: Base::Octahedron,
            frequency: u32::MAX,
        },
        SphereSpec::Uv {
            rings: u32::MAX,
            segments: u32::MAX,
        },
        SphereSpec::NormalizedCube {
            subdivisions: u32::MAX,
        },
        SphereSpec::SpherifiedCube {
            subdivisions: 1291 + 1,
        },
    ];
    for spec in over {
        assert!(
            matches!(generate(&spec, 1.0), Err(TessError::TooLarge { .. })),
            "{spec:?}"
        );
        assert!(spec.triangle_count() > MAX_TRIANGLES);
    }
    let level_40 = SphereSpec::Split {
        base: Base::Icosahedron,
        level: 40,
    };
    assert_eq!(level_40.triangle_count(), u64::MAX);
    assert_eq!(level_40.bytes_needed(), u64::MAX);
}

#[test]
fn bad_parameters_are_refused() {
    let bad = [
        SphereSpec::Uv {
            rings: 2,
            segments: 8,
        },
        SphereSpec::Uv {
            rings: 8,
            segments: 2,
        },
        SphereSpec::Geodesic {
            base: Base::Icosahedron,
            frequency: 0,
        },
        SphereSpec::NormalizedCube { subdivisions: 0 },
        SphereSpec::SpherifiedCube { subdivisions: 0 },
    ];
    for spec in bad {
        let err = generate(&spec, 1.0).unwrap_err();
        assert!(matches!(err, TessError::BadParameter { .. }), "{spec:?}");
        assert!(err.to_string().contains("must be at least"));
        assert_eq!(
            (
                spec.triangle_count(),
                spec.vertex_count(),
                spec.edge_count()
            ),
            (0, 0, 0)
        );
    }
    let ok = SphereSpec::Split {
        base: Base::Octahedron,
        level: 1,
    };
    for r in [
        0.0,
        -1.0,
        f32::NAN,
        f32::INFINITY,
        1e-7,
        2e6,
        f32::MIN_POSITIVE,
    ] {
        assert!(matches!(
            generate(&ok, r),
            Err(TessError::BadParameter {
                parameter: "radius",
                ..
            })
        ));
    }
    for r in [1e-6, 1e6] {
        check_sphere(&generate(&ok, r).unwrap(), r, "extreme radius");
    }
}

// ---- names -------------------------------------------------------------

#[test]
fn method_ids_are_the_command_line_names() {
    let ids: Vec<&str> = Method::ALL.iter().map(|m| m.id()).collect();
    assert_eq!(
        ids,
        [
            "tetrahedron",
            "octahedron",
            "icosahedron",
            "uv",
            "geodesic-tetrahedron",
            "geodesic-octahedron",
            "geodesic-icosahedron",
            "normalized-cube",
            "spherified-cube"
        ]
    );
    for m in Method::ALL {
        assert_eq!(Method::from_id(m.id()), Some(m));
        assert!(!m.title().is_empty());
    }
    assert_eq!(Method::from_id("Icosahedron"), None);
    assert_eq!(Method::from_id("cube"), None);
    assert_eq!(
        Base::ALL.map(Base::id),
        ["tetrahedron", "octahedron", "icosahedron"]
    );
    assert_eq!(Base::ALL.map(Base::faces), [4, 8, 20]);
    let spec = SphereSpec::Geodesic {
        base: Base::Octahedron,
        frequency: 3,
    };
    assert_eq!(spec.method(), Method::Geodesic(Base::Octahedron));
    let json = serde_json::to_string(&spec).unwrap();
    assert_eq!(serde_json::from_str::<SphereSpec>(&json).unwrap(), spec);
    let m = metrics(&generate(&spec, 1.0).unwrap(), 1.0);
    assert!(serde_json::to_string(&m).unwrap().contains("max_deviation"));
}

// ---- compare -----------------------------------------------------------

#[test]
fn compare_plans_every_method_and_picks_the_best() {
    let c = compare(1000, Fit::Under, Criterion::MaxDeviation, R).unwrap();
    assert_eq!(c.rows.len(), 9);
    let methods: Vec<Method> = c.rows.iter().map(|(s, _)| s.method()).collect();
    assert_eq!(methods, Method::ALL);
    let best = c.best.unwrap();
    for (spec, m) in &c.rows {
        assert!(spec.triangle_count() <= 1000);
        assert_eq!(m.faces, spec.triangle_count());
        assert!(m.max_deviation >= c.rows[best].1.max_deviation * (1.0 - 1e-9));
    }
    for criterion in Criterion::ALL {
        let c = compare(1000, Fit::Nearest, criterion, R).unwrap();
        let best = c.best.unwrap();
        let score = criterion.score(&c.rows[best].1);
        assert!(
            c.rows
                .iter()
                .all(|(_, m)| criterion.score(m) >= score - 1e-12)
        );
    }
    // UV spheres have the thinnest triangles.
    let c = compare(1000, Fit::Under, Criterion::MinAngle, R).unwrap();
    assert_ne!(c.rows[c.best.unwrap()].0.method(), Method::Uv);

    // Budget 5: only the tetrahedron (twice, as split level 0 and geodesic
    // f = 1: the same mesh) fits. The tie goes to the first row.
    let c = compare(5, Fit::Under, Criterion::MeanDeviation, R).unwrap();
    let methods: Vec<Method> = c.rows.iter().map(|(s, _)| s.method()).collect();
    assert_eq!(
        methods,
        [
            Method::Split(Base::Tetrahedron),
            Method::Geodesic(Base::Tetrahedron)
        ]
    );
    assert_eq!(c.best, Some(0));
    // Nothing fits.
    let c = compare(3, Fit::Under, Criterion::MaxDeviation, R).unwrap();
    assert!(c.rows.is_empty());
    assert_eq!(c.best, None);
    assert!(matches!(
        compare(MAX_TRIANGLES + 1, Fit::Under, Criterion::MaxDeviation, R),
        Err(TessError::BudgetTooLarge { .. })
    ));
    assert!(matches!(
        compare(100, Fit::Under, Criterion::MaxDeviation, -1.0),
        Err(TessError::BadParameter { .. })
    ));
}

#[test]
fn ties_go_to_fewer_triangles() {
    let m = metrics(&platonic(Base::Octahedron, 1.0), 1.0);
    let rows = vec![
        (
            SphereSpec::Split {
                base: Base::Octahedron,
                level: 1,
            },
            m,
        ),
        (
            SphereSpec::Split {
                base: Base::Octahedron,
                level: 0,
            },
            m,
        ),
    ];
    assert_eq!(planner_best(&rows, Criterion::AreaRatio), Some(1));
}

fn planner_best(rows: &[(SphereSpec, Metrics)], criterion: Criterion) -> Option<usize> {
    super::planner::best_row(rows, criterion)
}

// ---- timing (run with --release -- --ignored --nocapture) --------------

/// Best wall time of `f` over `runs` runs, in ms (freeing the result is not
/// counted).
fn time_ms<T>(runs: usize, mut f: impl FnMut() -> T) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..runs {
        let t = std::time::Instant::now();
        let out = f();
        best = best.min(t.elapsed().as_secs_f64() * 1e3);
        drop(out);
    }
    best
}

#[test]
#[ignore = "timing; run in release"]
fn timing_icosahedron_level_8() {
    let level = |level| SphereSpec::Split {
        base: Base::Icosahedron,
        level,
    };
    let level7 = generate(&level(7), 1.0).unwrap();
    let generate_ms = time_ms(20, || generate(&level(8), 1.0).unwrap());
    let step_ms = time_ms(10, || split_step(&level7, 1.0).unwrap());
    let mesh = generate(&level(8), 1.0).unwrap();
    let metrics_ms = time_ms(3, || metrics(&mesh, 1.0));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let metrics_one = pool.install(|| time_ms(3, || metrics(&mesh, 1.0)));
    let others = [
        SphereSpec::Geodesic {
            base: Base::Icosahedron,
            frequency: 256,
        },
        plan(Method::Uv, 1_310_720, Fit::Under).unwrap(),
        plan(Method::NormalizedCube, 1_310_720, Fit::Under).unwrap(),
        plan(Method::SpherifiedCube, 1_310_720, Fit::Under).unwrap(),
    ];
    println!("best wall times:");
    println!("  generate icosahedron level 8 (1,310,720 triangles): {generate_ms:.2} ms");
    println!("  split_step level 7 -> 8, both halves: {step_ms:.2} ms");
    println!("  metrics of level 8: {metrics_ms:.1} ms, one thread {metrics_one:.1} ms");
    for spec in others {
        let ms = time_ms(5, || generate(&spec, 1.0).unwrap());
        println!(
            "  generate {} ({} triangles): {ms:.2} ms",
            spec.label(),
            spec.triangle_count()
        );
    }
}
