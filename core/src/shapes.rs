//! Generated teaching meshes. All are made of quads, faces are
//! counter-clockwise seen from outside (or from above, +Y, for the open
//! surfaces), right-handed with Y up.
//!
//! Trigonometry is evaluated in `f64` and rounded to `f32`, so the generated
//! positions (and the asset files written from them) are the same on every
//! platform in practice.

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use glam::DVec3;

use crate::mesh::{MAX_ELEMENTS, Mesh, MeshError};

/// Builds a quad mesh from generated data (the tests check that every
/// generator's output passes validation).
fn build(positions: Vec<DVec3>, faces: Vec<[u32; 4]>) -> Result<Mesh, MeshError> {
    let sizes = vec![4u32; faces.len()];
    Mesh::from_flat(
        positions.into_iter().map(DVec3::as_vec3).collect(),
        &sizes,
        faces.into_iter().flatten().collect(),
    )
}

fn too_small(parameter: &'static str, value: u32, min: u32) -> Result<(), MeshError> {
    if value < min {
        Err(MeshError::InvalidParameter {
            parameter,
            message: format!("must be at least {min} (got {value})"),
        })
    } else {
        Ok(())
    }
}

/// Refuses more than [`MAX_ELEMENTS`] of `what` before anything is built;
/// `count` comes from saturating arithmetic on the parameters.
fn check_count(what: &'static str, count: u64) -> Result<(), MeshError> {
    if count > MAX_ELEMENTS as u64 {
        Err(MeshError::TooLarge {
            what,
            count,
            limit: MAX_ELEMENTS,
        })
    } else {
        Ok(())
    }
}

/// Height field used by [`grid`] and [`extraordinary_patch`]: a gentle dome
/// so that smooth shading and subdivision are visible.
///
/// # Equation
///
/// `y = 0.25 · (1 − (x² + z²) / 2)`
fn dome(x: f64, z: f64) -> f64 {
    0.25 * (1.0 - f64::midpoint(x * x, z * z))
}

/// The unit cube centred at the origin with side 2 (corners at ±1): six quads,
/// eight vertices of valence 3.
///
/// Vertex `i` has `x = ±1` from bit 0, `y` from bit 1, `z` from bit 2
/// (bit set ⇒ +1).
///
/// # Equation
///
/// `V = 8`, `E = 12`, `F = 6`, `χ = V − E + F = 2`.
#[expect(
    clippy::expect_used,
    reason = "fixed data: six quads of the eight corners"
)]
pub fn cube() -> Mesh {
    let positions = (0..8u32)
        .map(|i| {
            let s = |bit: u32| if i & bit == 0 { -1.0 } else { 1.0 };
            DVec3::new(s(1), s(2), s(4))
        })
        .collect();
    let faces = vec![
        [1, 3, 7, 5], // +X
        [0, 4, 6, 2], // -X
        [2, 6, 7, 3], // +Y
        [0, 1, 5, 4], // -Y
        [4, 5, 7, 6], // +Z
        [0, 2, 3, 1], // -Z
    ];
    build(positions, faces).expect("the cube's six quads use only its eight finite corners")
}

/// A torus around the Y axis: `major_segments` around the ring,
/// `minor_segments` around the tube. Every vertex has valence 4.
///
/// Vertex `(i, j)` is at angle `u = 2πi/major_segments` around Y and
/// `v = 2πj/minor_segments` around the tube:
/// `((R + r cos v) cos u, r sin v, −(R + r cos v) sin u)`.
///
/// Both segment counts must be at least 3 and the radii finite with
/// `0 < minor_radius < major_radius` (so the tube does not cross the axis).
///
/// # Equation
///
/// With `M = major_segments`, `m = minor_segments`:
/// `V = F = M·m`, `E = 2·M·m`, `χ = V − E + F = 0`.
pub fn torus(
    major_segments: u32,
    minor_segments: u32,
    major_radius: f32,
    minor_radius: f32,
) -> Result<Mesh, MeshError> {
    too_small("major_segments", major_segments, 3)?;
    too_small("minor_segments", minor_segments, 3)?;
    let radii_ok = major_radius.is_finite()
        && minor_radius.is_finite()
        && minor_radius > 0.0
        && minor_radius < major_radius;
    if !radii_ok {
        return Err(MeshError::InvalidParameter {
            parameter: "minor_radius",
            message: format!(
                "must be a number between 0 and major_radius ({major_radius}), exclusive \
                 (got {minor_radius})"
            ),
        });
    }
    let quads = u64::from(major_segments) * u64::from(minor_segments);
    check_count("positions", quads)?;
    check_count("face corners", quads.saturating_mul(4))?;
    let (big_m, small_m) = (major_segments, minor_segments);
    let (big_r, small_r) = (f64::from(major_radius), f64::from(minor_radius));
    let mut positions = Vec::with_capacity((big_m * small_m) as usize);
    for i in 0..big_m {
        let u = TAU * f64::from(i) / f64::from(big_m);
        for j in 0..small_m {
            let v = TAU * f64::from(j) / f64::from(small_m);
            let ring = big_r + small_r * v.cos();
            positions.push(DVec3::new(
                ring * u.cos(),
                small_r * v.sin(),
                -ring * u.sin(),
            ));
        }
    }
    let id = |i: u32, j: u32| (i % big_m) * small_m + (j % small_m);
    let mut faces = Vec::with_capacity((big_m * small_m) as usize);
    for i in 0..big_m {
        for j in 0..small_m {
            faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    build(positions, faces)
}

/// A regular open grid of `n × m` quads on the XZ plane, side 2, centred on
/// the origin (`x, z ∈ [−1, 1]`), lifted by the gentle height field
/// `y = 0.25·(1 − (x² + z²)/2)`. Faces point up (+Y). `n, m ≥ 1`.
///
/// Vertex `(i, j)` (`i` along X, `j` along Z) has index `i·(m + 1) + j`.
///
/// # Equation
///
/// `V = (n+1)(m+1)`, `E = n(m+1) + m(n+1)`, `F = n·m`,
/// boundary edges `= 2(n + m)`, `χ = 1` (a disk).
pub fn grid(n: u32, m: u32) -> Result<Mesh, MeshError> {
    too_small("n", n, 1)?;
    too_small("m", m, 1)?;
    check_count(
        "positions",
        (u64::from(n) + 1).saturating_mul(u64::from(m) + 1),
    )?;
    check_count(
        "face corners",
        u64::from(n).saturating_mul(u64::from(m)).saturating_mul(4),
    )?;
    let mut positions = Vec::with_capacity(((n + 1) * (m + 1)) as usize);
    for i in 0..=n {
        let x = -1.0 + 2.0 * f64::from(i) / f64::from(n);
        for j in 0..=m {
            let z = -1.0 + 2.0 * f64::from(j) / f64::from(m);
            positions.push(DVec3::new(x, dome(x, z), z));
        }
    }
    let id = |i: u32, j: u32| i * (m + 1) + j;
    let mut faces = Vec::with_capacity((n * m) as usize);
    for i in 0..n {
        for j in 0..m {
            faces.push([id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i + 1, j)]);
        }
    }
    build(positions, faces)
}

/// A disk made of `valence` sectors around one centre vertex of that valence;
/// every other interior vertex has valence 4. Use it to see how a surface
/// behaves around an extraordinary vertex.
///
/// Sector `s` is a `rings × rings` quad grid spanned by the directions
/// `e_s` and `e_{s+1}`, where `e_k = (cos θ, 0, −sin θ)` with
/// `θ = 2πk/valence` (counter-clockwise seen from +Y). Its point `(i, j)`
/// lies at `(i/rings)·e_s + (j/rings)·e_{s+1}`, scaled by
/// `1 / max(1, 2 cos(π/valence))` so the patch fits in radius 1, then
/// lifted by the same height field as [`grid`]. Neighbouring sectors share
/// the points on their common ray (no duplicate vertices). Faces point up.
///
/// Numbering: vertex 0 is the centre; sector `s` owns the `rings` points on
/// ray `e_s` (`(i, 0)`, `i = 1…rings`) followed by its `rings²` inner points
/// `(i, j)`, `i, j = 1…rings`, row by row.
///
/// `valence ≥ 3`, `rings ≥ 1`.
///
/// # Equation
///
/// With `k = valence`, `r = rings`:
/// `V = 1 + k·r·(r + 1)`, `E = k·r·(2r + 1)`, `F = k·r²`, `χ = 1`,
/// boundary edges `= 2·k·r`.
pub fn extraordinary_patch(valence: u32, rings: u32) -> Result<Mesh, MeshError> {
    too_small("valence", valence, 3)?;
    too_small("rings", rings, 1)?;
    let (k, r) = (u64::from(valence), u64::from(rings));
    check_count(
        "positions",
        k.saturating_mul(r).saturating_mul(r + 1).saturating_add(1),
    )?;
    check_count(
        "face corners",
        k.saturating_mul(r).saturating_mul(r).saturating_mul(4),
    )?;
    let (k, r) = (valence, rings);
    let per_sector = r + r * r;
    let dir = |s: u32| {
        let theta = TAU * f64::from(s % k) / f64::from(k);
        DVec3::new(theta.cos(), 0.0, -theta.sin())
    };
    let scale = 1.0 / (2.0 * (std::f64::consts::PI / f64::from(k)).cos()).max(1.0);
    let point = |s: u32, i: u32, j: u32| {
        let p = (dir(s) * f64::from(i) + dir(s + 1) * f64::from(j)) * (scale / f64::from(r));
        DVec3::new(p.x, dome(p.x, p.z), p.z)
    };
    // Index of point (i, j) of sector s.
    let id = |s: u32, i: u32, j: u32| -> u32 {
        let s = s % k;
        match (i, j) {
            (0, 0) => 0,
            (i, 0) => 1 + s * per_sector + (i - 1),
            (0, j) => 1 + ((s + 1) % k) * per_sector + (j - 1),
            (i, j) => 1 + s * per_sector + r + (i - 1) * r + (j - 1),
        }
    };
    let mut positions = Vec::with_capacity((1 + k * per_sector) as usize);
    positions.push(point(0, 0, 0));
    for s in 0..k {
        positions.extend((1..=r).map(|i| point(s, i, 0)));
        for i in 1..=r {
            positions.extend((1..=r).map(|j| point(s, i, j)));
        }
    }
    let mut faces = Vec::with_capacity((k * r * r) as usize);
    for s in 0..k {
        for i in 0..r {
            for j in 0..r {
                faces.push([
                    id(s, i, j),
                    id(s, i + 1, j),
                    id(s, i + 1, j + 1),
                    id(s, i, j + 1),
                ]);
            }
        }
    }
    build(positions, faces)
}

/// A triangle's vertex indices and the positions of its corners.
type Triangle = ([u32; 3], [DVec3; 3]);

/// The 12 vertices and 20 outward counter-clockwise triangles of a regular
/// icosahedron (vertices `(0, ±1, ±φ)` and cyclic permutations).
fn icosahedron() -> (Vec<DVec3>, Vec<Triangle>) {
    let phi = f64::midpoint(1.0, 5f64.sqrt());
    let mut v = Vec::with_capacity(12);
    for a in [-1.0, 1.0] {
        for b in [-phi, phi] {
            v.push(DVec3::new(0.0, a, b));
            v.push(DVec3::new(a, b, 0.0));
            v.push(DVec3::new(b, 0.0, a));
        }
    }
    // Faces are the triples of mutually adjacent vertices (edge length 2).
    let adjacent = |a: DVec3, b: DVec3| (a.distance_squared(b) - 4.0).abs() < 1e-9;
    let mut faces = Vec::with_capacity(20);
    for (a, &pa) in v.iter().enumerate() {
        for (b, &pb) in v.iter().enumerate().skip(a + 1) {
            for (c, &pc) in v.iter().enumerate().skip(b + 1) {
                if adjacent(pa, pb) && adjacent(pb, pc) && adjacent(pa, pc) {
                    let outward = (pb - pa).cross(pc - pa).dot(pa + pb + pc) > 0.0;
                    let [a, b, c] = [a, b, c].map(|i| i as u32);
                    faces.push(if outward {
                        ([a, b, c], [pa, pb, pc])
                    } else {
                        ([a, c, b], [pa, pc, pb])
                    });
                }
            }
        }
    }
    (v, faces)
}

/// An icosahedron with each triangle split into three quads (corner, edge
/// midpoint, face centre, edge midpoint), projected onto the unit sphere.
/// It has many extraordinary vertices: the 12 original corners have valence
/// 5 and the 20 face centres valence 3; the 30 edge midpoints have valence 4.
///
/// Numbering: the 12 corners, then the 30 edge midpoints (in order of first
/// use), then the 20 face centres.
///
/// # Equation
///
/// `V = 12 + 30 + 20 = 62`, `E = 2·30 + 3·20 = 120`, `F = 3·20 = 60`,
/// `χ = 2`.
#[expect(
    clippy::expect_used,
    reason = "fixed data: quads of the icosahedron's corners, edge midpoints and face centres"
)]
pub fn icosahedron_quads() -> Mesh {
    // No point to project is at the origin: corners, midpoints of adjacent
    // corners and face centres all lie at distance ≥ 1.
    let (corners, triangles) = icosahedron();
    let mut positions: Vec<DVec3> = corners.iter().map(|p| p.normalize()).collect();
    let mut midpoints: BTreeMap<(u32, u32), u32> = BTreeMap::new();
    let mut mids = Vec::with_capacity(triangles.len());
    for &([a, b, c], [pa, pb, pc]) in &triangles {
        let mut mid = |(p, at_p): (u32, DVec3), (q, at_q): (u32, DVec3)| {
            let key = (p.min(q), p.max(q));
            *midpoints.entry(key).or_insert_with(|| {
                positions.push((at_p + at_q).normalize());
                positions.len() as u32 - 1
            })
        };
        let (a, b, c) = ((a, pa), (b, pb), (c, pc));
        mids.push([mid(a, b), mid(b, c), mid(c, a)]);
    }
    let mut faces = Vec::with_capacity(3 * triangles.len());
    for (&([a, b, c], [pa, pb, pc]), [ab, bc, ca]) in triangles.iter().zip(mids) {
        positions.push((pa + pb + pc).normalize());
        let centre = positions.len() as u32 - 1;
        faces.push([a, ab, centre, ca]);
        faces.push([b, bc, centre, ab]);
        faces.push([c, ca, centre, bc]);
    }
    build(positions, faces).expect("every quad uses positions made above, all finite")
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::mesh::tests::{assert_close, assert_vec_close};
    use crate::stats::MeshStats;
    use glam::Vec3;

    /// Every face normal points away from `centre` (closed shapes) — checked
    /// through the dot product with the face's centroid direction.
    fn assert_outward(mesh: &Mesh, centre: Vec3) {
        for (f, (face, n)) in mesh.faces().zip(mesh.face_normals()).enumerate() {
            let c = face
                .iter()
                .map(|&i| mesh.positions()[i as usize])
                .sum::<Vec3>()
                / face.len() as f32;
            assert!(
                n.dot(c - centre) > 0.0,
                "face {f} {face:?} has normal {n:?} pointing inwards"
            );
        }
    }

    fn assert_counts(mesh: &Mesh, v: usize, e: usize, f: usize, chi: i64) {
        let s = MeshStats::of(mesh);
        assert_eq!(
            (s.vertices, s.edges, s.faces, s.euler_characteristic),
            (v, e, f, chi),
            "(V, E, F, χ)"
        );
        assert_eq!(s.quads, f, "all faces are quads");
        assert_eq!(s.isolated_vertices, 0);
        assert_eq!(s.non_manifold_edges, 0);
    }

    #[test]
    fn cube_counts_orientation() {
        let m = cube();
        assert_counts(&m, 8, 12, 6, 2);
        assert_outward(&m, Vec3::ZERO);
        let expected = [
            Vec3::X,
            Vec3::NEG_X,
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::Z,
            Vec3::NEG_Z,
        ];
        for (n, e) in m.face_normals().into_iter().zip(expected) {
            assert_vec_close(n, e, 1e-6);
        }
        let s = MeshStats::of(&m);
        assert_eq!(s.valence_histogram, [(3, 8)].into_iter().collect());
    }

    #[test]
    fn torus_counts_orientation() {
        for (big, small) in [(3, 3), (24, 12), (5, 7)] {
            let m = torus(big, small, 1.0, 0.4).unwrap();
            let n = (big * small) as usize;
            assert_counts(&m, n, 2 * n, n, 0);
            let s = MeshStats::of(&m);
            assert_eq!(s.valence_histogram, [(4, n)].into_iter().collect());
            assert_eq!(s.boundary_edges, 0);
            // Outward: along the analytic normal at the face's middle
            // (faces are numbered like their first vertex (i, j)).
            for (f, (face, normal)) in m.faces().zip(m.face_normals()).enumerate() {
                let (i, j) = ((f as u32 / small) as f32, (f as u32 % small) as f32);
                let u = std::f32::consts::TAU * (i + 0.5) / big as f32;
                let v = std::f32::consts::TAU * (j + 0.5) / small as f32;
                let expected = Vec3::new(v.cos() * u.cos(), v.sin(), -v.cos() * u.sin());
                assert!(normal.dot(expected) > 0.5, "face {face:?} points inwards");
            }
        }
        let b = torus(24, 12, 1.0, 0.4).unwrap().bounding_box();
        assert_vec_close(b.max, Vec3::new(1.4, 0.4, 1.4), 1e-3);
    }

    #[test]
    fn torus_rejects_bad_parameters() {
        assert!(matches!(
            torus(2, 5, 1.0, 0.4),
            Err(MeshError::InvalidParameter {
                parameter: "major_segments",
                ..
            })
        ));
        assert!(matches!(
            torus(5, 2, 1.0, 0.4),
            Err(MeshError::InvalidParameter {
                parameter: "minor_segments",
                ..
            })
        ));
        for (big, small) in [
            (1.0, 1.0),
            (1.0, 0.0),
            (f32::NAN, 0.5),
            (1.0, f32::INFINITY),
        ] {
            assert!(torus(4, 4, big, small).is_err(), "radii {big} {small}");
        }
        assert_eq!(
            torus(100_000, 100_000, 1.0, 0.4),
            Err(MeshError::TooLarge {
                what: "positions",
                count: 10_000_000_000,
                limit: MAX_ELEMENTS
            })
        );
        assert_eq!(
            torus(2, 5, 1.0, 0.4).unwrap_err().to_string(),
            "major_segments must be at least 3 (got 2)"
        );
    }

    #[test]
    fn grid_counts_height_orientation() {
        for (n, m) in [(1, 1), (8, 8), (3, 5)] {
            let g = grid(n, m).unwrap();
            let (n_, m_) = (n as usize, m as usize);
            assert_counts(
                &g,
                (n_ + 1) * (m_ + 1),
                n_ * (m_ + 1) + m_ * (n_ + 1),
                n_ * m_,
                1,
            );
            assert_eq!(MeshStats::of(&g).boundary_edges, 2 * (n_ + m_));
            assert!(g.face_normals().iter().all(|n| n.y > 0.0));
            for p in g.positions() {
                assert_close(
                    p.y,
                    0.25 * (1.0 - f32::midpoint(p.x * p.x, p.z * p.z)),
                    1e-6,
                );
            }
            let b = g.bounding_box();
            assert_eq!((b.min.x, b.max.x, b.min.z, b.max.z), (-1.0, 1.0, -1.0, 1.0));
        }
        assert!(grid(0, 3).is_err());
        assert!(grid(3, 0).is_err());
    }

    #[test]
    fn absurd_sizes_are_refused_with_the_count_they_would_need() {
        // 2^32 · 2^32 positions do not fit in 64 bits: the count saturates
        // and reads as a floor.
        let e = grid(u32::MAX, u32::MAX).unwrap_err();
        assert_eq!(
            e,
            MeshError::TooLarge {
                what: "positions",
                count: u64::MAX,
                limit: MAX_ELEMENTS
            }
        );
        assert_eq!(
            e.to_string(),
            "the mesh is too large: it has more than 1.8 \u{d7} 10^19 positions, more than the \
             limit of 50000000"
        );
        assert_eq!(
            grid(10_000, 5_000).unwrap_err().to_string(),
            "the mesh is too large: it has 50015001 positions, more than the limit of 50000000"
        );
        // Few enough positions, but four corners per quad are too many:
        // refused before the positions are made.
        assert_eq!(
            grid(5_000, 2_501),
            Err(MeshError::TooLarge {
                what: "face corners",
                count: 50_020_000,
                limit: MAX_ELEMENTS
            })
        );
        assert!(matches!(
            torus(4_000, 3_126, 1.0, 0.4),
            Err(MeshError::TooLarge {
                what: "face corners",
                count: 50_016_000,
                ..
            })
        ));
        assert!(matches!(
            extraordinary_patch(3, 2_042),
            Err(MeshError::TooLarge {
                what: "face corners",
                count: 50_037_168,
                ..
            })
        ));
        for (valence, rings) in [(u32::MAX, u32::MAX), (3, u32::MAX), (u32::MAX, 1)] {
            assert!(
                matches!(
                    extraordinary_patch(valence, rings),
                    Err(MeshError::TooLarge {
                        what: "positions",
                        ..
                    })
                ),
                "{valence} {rings}"
            );
        }
        assert!(matches!(
            extraordinary_patch(u32::MAX, u32::MAX),
            Err(MeshError::TooLarge {
                count: u64::MAX,
                ..
            })
        ));
    }

    #[test]
    fn extraordinary_patch_counts_valences() {
        for k in 3..=8u32 {
            for r in 1..=4u32 {
                let m = extraordinary_patch(k, r).unwrap();
                let (kk, rr) = (k as usize, r as usize);
                assert_counts(
                    &m,
                    1 + kk * rr * (rr + 1),
                    kk * rr * (2 * rr + 1),
                    kk * rr * rr,
                    1,
                );
                let s = MeshStats::of(&m);
                assert_eq!(s.boundary_edges, 2 * kk * rr, "k={k} r={r}");
                assert!(m.face_normals().iter().all(|n| n.y > 0.0), "k={k} r={r}");
                // Valences: centre k; interior (not on the outer border) 4.
                let edges = m.edges();
                let mut valence = vec![0usize; m.vertex_count()];
                for [a, b] in edges {
                    valence[a as usize] += 1;
                    valence[b as usize] += 1;
                }
                assert_eq!(valence[0], kk);
                let on_border = border_vertices(&m);
                for (v, &val) in valence.iter().enumerate().skip(1) {
                    if !on_border[v] {
                        assert_eq!(val, 4, "vertex {v} (k={k} r={r})");
                    }
                }
                let interior = on_border.iter().filter(|b| !**b).count();
                // All but the 2·k·r border vertices are interior.
                assert_eq!(interior, 1 + kk * rr * (rr + 1) - 2 * kk * rr);
                for p in m.positions() {
                    assert!(Vec3::new(p.x, 0.0, p.z).length() <= 1.0 + 1e-5);
                    assert_close(
                        p.y,
                        0.25 * (1.0 - f32::midpoint(p.x * p.x, p.z * p.z)),
                        1e-6,
                    );
                }
            }
        }
        assert!(extraordinary_patch(2, 4).is_err());
        assert!(extraordinary_patch(5, 0).is_err());
    }

    fn border_vertices(m: &Mesh) -> Vec<bool> {
        let mut uses: BTreeMap<[u32; 2], usize> = BTreeMap::new();
        for f in m.faces() {
            for (a, b) in crate::mesh::face_edges(f) {
                *uses.entry([a.min(b), a.max(b)]).or_insert(0) += 1;
            }
        }
        let mut border = vec![false; m.vertex_count()];
        for ([a, b], n) in uses {
            if n == 1 {
                border[a as usize] = true;
                border[b as usize] = true;
            }
        }
        border
    }

    #[test]
    fn icosahedron_quads_counts_valences() {
        let m = icosahedron_quads();
        assert_counts(&m, 62, 120, 60, 2);
        assert_outward(&m, Vec3::ZERO);
        let s = MeshStats::of(&m);
        assert_eq!(
            s.valence_histogram,
            [(3, 20), (4, 30), (5, 12)].into_iter().collect()
        );
        for p in m.positions() {
            assert_close(p.length(), 1.0, 1e-6);
        }
        assert_eq!(s.boundary_edges, 0);
    }

    #[test]
    fn generators_are_deterministic() {
        assert_eq!(icosahedron_quads(), icosahedron_quads());
        assert_eq!(extraordinary_patch(5, 4), extraordinary_patch(5, 4));
    }
}
