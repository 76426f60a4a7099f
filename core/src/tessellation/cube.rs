//! The normalized and the spherified cube: a `k × k` grid on each face of
//! the cube `[−1, 1]³`, mapped onto the sphere.

use glam::{DVec3, IVec3, Vec3};

use super::TriMesh;
use super::geodesic::number_edges;

/// How a point of the cube's surface is moved onto the sphere.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CubeMap {
    /// `p / |p|`: simple, but cells near the cube's corners come out smaller
    /// than those at the face centres.
    Normalized,
    /// The spherified-cube mapping, which spreads the cells more evenly.
    Spherified,
}

impl CubeMap {
    /// Maps a point of the cube's surface onto the unit sphere.
    ///
    /// # Equation
    ///
    /// Normalized: `p' = p/|p|`. Spherified:
    /// `x' = x·√(1 − y²/2 − z²/2 + y²z²/3)`, and the same with the axes
    /// cycled for `y'` and `z'`; `|p'| = 1` exactly when one coordinate is
    /// `±1`. The result is normalized once more to remove rounding.
    fn apply(self, p: DVec3) -> DVec3 {
        match self {
            CubeMap::Normalized => p.normalize(),
            CubeMap::Spherified => {
                let (x2, y2, z2) = (p.x * p.x, p.y * p.y, p.z * p.z);
                let s = |a2: f64, b2: f64| (1.0 - a2 / 2.0 - b2 / 2.0 + a2 * b2 / 3.0).sqrt();
                DVec3::new(p.x * s(y2, z2), p.y * s(z2, x2), p.z * s(x2, y2)).normalize()
            }
        }
    }
}

/// Cube corner `i`: bit 0 gives `x = ±1`, bit 1 `y`, bit 2 `z` (set ⇒ +1).
fn corner(i: u32) -> IVec3 {
    let s = |bit: u32| if i & bit == 0 { -1 } else { 1 };
    IVec3::new(s(1), s(2), s(4))
}

/// The six faces, counter-clockwise seen from outside (as
/// [`crate::shapes::cube`]).
const FACES: [[u32; 4]; 6] = [
    [1, 3, 7, 5], // +X
    [0, 4, 6, 2], // −X
    [2, 6, 7, 3], // +Y
    [0, 1, 5, 4], // −Y
    [4, 5, 7, 6], // +Z
    [0, 2, 3, 1], // −Z
];

/// The cube sphere with `subdivisions` `k` (the caller has checked `k ≥ 1`
/// and the size).
///
/// Face `(q0, q1, q2, q3)`'s grid point `(u, v)`, `0 ≤ u, v ≤ k`, is the
/// bilinear point `[(k−u)(k−v)q0 + u(k−v)q1 + uv·q2 + (k−u)v·q3]/k²`,
/// computed from whole numbers and divided once, so every coordinate is the
/// correctly rounded `(2s − k)/k` or `±1`. Points on a cube edge are made
/// once per edge and shared by both faces.
///
/// Each grid quad `p00, p10, p11, p01` (counter-clockwise) is split along its
/// shorter diagonal measured on the sphere, which avoids the thin triangles
/// the fixed diagonal would give in the stretched cells near the cube's
/// corners; when the two are equal (within one part in 10⁹) the diagonal
/// `p00–p11` is used.
///
/// # Equation
///
/// `F = 6·2k² = 12k²`, `V = 8 + 12(k − 1) + 6(k − 1)² = 6k² + 2`.
pub(crate) fn cube_sphere(subdivisions: u32, map: CubeMap, radius: f64) -> TriMesh {
    let k = subdivisions.max(1);
    let (edges, face_edges) = number_edges(&FACES);
    let per_edge = (k - 1) as usize;
    let grid = (k + 1) as usize;
    let total = 8 + edges.len() * per_edge + FACES.len() * per_edge * per_edge;
    let kk = f64::from(k) * f64::from(k);
    let ki = i64::from(k);
    let on_sphere = |numerator: [i64; 3]| -> Vec3 {
        let p = DVec3::new(
            numerator[0] as f64 / kk,
            numerator[1] as f64 / kk,
            numerator[2] as f64 / kk,
        );
        (map.apply(p) * radius).as_vec3()
    };
    // Whole-number numerator of the point with weights `w` on corners `q`.
    let combine = |q: &[u32], w: &[i64]| -> [i64; 3] {
        let mut n = [0i64; 3];
        for (&c, &weight) in q.iter().zip(w) {
            let c = corner(c);
            n[0] += weight * i64::from(c.x);
            n[1] += weight * i64::from(c.y);
            n[2] += weight * i64::from(c.z);
        }
        n
    };

    let mut positions: Vec<Vec3> = Vec::with_capacity(total);
    positions.extend((0..8).map(|i| on_sphere(combine(&[i], &[ki * ki]))));
    let edge_start = positions.len();
    for &[lo, hi] in &edges {
        for s in 1..i64::from(k) {
            positions.push(on_sphere(combine(&[lo, hi], &[(ki - s) * ki, s * ki])));
        }
    }
    let edge_point = |(edge, forward): (usize, bool), s: u32| -> u32 {
        let from_lo = if forward { s } else { k - s };
        (edge_start + edge * per_edge + from_lo as usize - 1) as u32
    };

    let mut ids = vec![0u32; grid * grid];
    let mut triangles = Vec::with_capacity(12 * k as usize * k as usize);
    for (face, own) in FACES.iter().zip(&face_edges) {
        // Grid point (u, v) is ids[v * grid + u].
        for (v, row) in (0..=k).zip(ids.chunks_exact_mut(grid)) {
            for (u, id) in (0..=k).zip(row.iter_mut()) {
                *id = match (u, v) {
                    (0, 0) => face[0],
                    (u, 0) if u == k => face[1],
                    (u, v) if u == k && v == k => face[2],
                    (0, v) if v == k => face[3],
                    (u, 0) => edge_point(own[0], u),
                    (u, v) if u == k => edge_point(own[1], v),
                    // Edge (q2, q3) runs from q2 = (k, k).
                    (u, v) if v == k => edge_point(own[2], k - u),
                    // Edge (q3, q0) runs from q3 = (0, k).
                    (0, v) => edge_point(own[3], k - v),
                    (u, v) => {
                        let (u, v) = (i64::from(u), i64::from(v));
                        let w = [(ki - u) * (ki - v), u * (ki - v), u * v, (ki - u) * v];
                        positions.push(on_sphere(combine(face, &w)));
                        (positions.len() - 1) as u32
                    }
                };
            }
        }
        let rows = ids.chunks_exact(grid);
        for (row, above) in rows.clone().zip(rows.skip(1)) {
            for (bottom, top) in row.windows(2).zip(above.windows(2)) {
                let (&[p00, p10], &[p01, p11]) = (bottom, top) else {
                    continue;
                };
                // Every id is a vertex made above.
                let at = |i: u32| {
                    positions
                        .get(i as usize)
                        .copied()
                        .unwrap_or(Vec3::ZERO)
                        .as_dvec3()
                };
                let main = at(p00).distance(at(p11));
                let other = at(p10).distance(at(p01));
                if other < main * (1.0 - 1e-9) {
                    triangles.push([p00, p10, p01]);
                    triangles.push([p10, p11, p01]);
                } else {
                    triangles.push([p00, p10, p11]);
                    triangles.push([p00, p11, p01]);
                }
            }
        }
    }
    TriMesh {
        positions,
        triangles,
    }
}
