//! The latitude/longitude (UV) sphere.

use std::f64::consts::{PI, TAU};

use glam::DVec3;

use super::TriMesh;

/// The UV sphere with `rings` lines of latitude (counting both poles, `n`)
/// and `segments` lines of longitude (`m`), on a sphere of `radius` (the
/// caller has checked `n, m ≥ 3` and the size).
///
/// Vertex 0 is the north pole `(0, r, 0)`, then ring `i = 1 … n − 2` with
/// `m` vertices each, then the south pole. Ring `i` is at polar angle
/// `θᵢ = πi/(n − 1)`, vertex `j` at longitude `φⱼ = 2πj/m`:
/// `r·(sin θ sin φ, cos θ, sin θ cos φ)`. The seam is not duplicated (no
/// texture coordinates here), so no two vertices share a position.
///
/// The caps are triangle fans around the single pole vertex; each quad
/// between rings `i` and `i + 1` is split along the diagonal from
/// `(i, j)` to `(i + 1, j + 1)` (the two diagonals of these isosceles
/// trapezoids have the same length).
///
/// # Equation
///
/// `F = m + 2m(n − 3) + m = 2m(n − 2)`, `V = m(n − 2) + 2`,
/// `E = 3m(n − 2)`.
pub(crate) fn uv_sphere(rings: u32, segments: u32, radius: f64) -> TriMesh {
    let inner = rings - 2;
    let m = segments;
    let ring_count = inner as usize * m as usize;
    let mut positions = Vec::with_capacity(ring_count + 2);
    positions.push((DVec3::Y * radius).as_vec3());
    let longitudes: Vec<(f64, f64)> = (0..m)
        .map(|j| (TAU * f64::from(j) / f64::from(m)).sin_cos())
        .collect();
    for i in 1..=inner {
        let (sin_t, cos_t) = (PI * f64::from(i) / f64::from(rings - 1)).sin_cos();
        for &(sin_p, cos_p) in &longitudes {
            let p = DVec3::new(sin_t * sin_p, cos_t, sin_t * cos_p) * radius;
            positions.push(p.as_vec3());
        }
    }
    positions.push((DVec3::NEG_Y * radius).as_vec3());

    let south = inner * m + 1;
    let at = |i: u32, j: u32| 1 + (i - 1) * m + j % m;
    let mut triangles = Vec::with_capacity(2 * ring_count);
    for j in 0..m {
        triangles.push([0, at(1, j), at(1, j + 1)]);
    }
    for i in 1..inner {
        for j in 0..m {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    for j in 0..m {
        triangles.push([at(inner, j), south, at(inner, j + 1)]);
    }
    TriMesh {
        positions,
        triangles,
    }
}
