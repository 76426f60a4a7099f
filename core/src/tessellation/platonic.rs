//! The three platonic solids with triangular faces, vertices on the unit
//! sphere, faces counter-clockwise seen from outside.

use glam::DVec3;

use super::{Base, TriMesh};

/// Tetrahedron: alternate corners of the cube `(±1, ±1, ±1)`.
const TETRAHEDRON_CORNERS: [[f64; 3]; 4] = [
    [1.0, 1.0, 1.0],
    [1.0, -1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
];
const TETRAHEDRON_FACES: [[u32; 3]; 4] = [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]];

/// Octahedron: `±X`, `±Y`, `±Z`.
const OCTAHEDRON_CORNERS: [[f64; 3]; 6] = [
    [1.0, 0.0, 0.0],
    [-1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, -1.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.0, 0.0, -1.0],
];
const OCTAHEDRON_FACES: [[u32; 3]; 8] = [
    [0, 2, 4],
    [0, 5, 2],
    [0, 4, 3],
    [0, 3, 5],
    [1, 4, 2],
    [1, 2, 5],
    [1, 3, 4],
    [1, 5, 3],
];

/// Icosahedron faces for the corners of [`icosahedron_corners`].
const ICOSAHEDRON_FACES: [[u32; 3]; 20] = [
    [0, 11, 5],
    [0, 5, 1],
    [0, 1, 7],
    [0, 7, 10],
    [0, 10, 11],
    [1, 5, 9],
    [5, 11, 4],
    [11, 10, 2],
    [10, 7, 6],
    [7, 1, 8],
    [3, 9, 4],
    [3, 4, 2],
    [3, 2, 6],
    [3, 6, 8],
    [3, 8, 9],
    [4, 9, 5],
    [2, 4, 11],
    [6, 2, 10],
    [8, 6, 7],
    [9, 8, 1],
];

/// Icosahedron: the cyclic permutations of `(0, ±1, ±φ)` with
/// `φ = (1 + √5)/2`, here as `(±1, ±φ, 0)`, `(0, ±1, ±φ)`, `(±φ, 0, ±1)`.
fn icosahedron_corners() -> [[f64; 3]; 12] {
    let p = f64::midpoint(1.0, 5f64.sqrt());
    [
        [-1.0, p, 0.0],
        [1.0, p, 0.0],
        [-1.0, -p, 0.0],
        [1.0, -p, 0.0],
        [0.0, -1.0, p],
        [0.0, 1.0, p],
        [0.0, -1.0, -p],
        [0.0, 1.0, -p],
        [p, 0.0, -1.0],
        [p, 0.0, 1.0],
        [-p, 0.0, -1.0],
        [-p, 0.0, 1.0],
    ]
}

/// The solid's vertices on the unit sphere (in `f64`) and its faces.
pub(crate) fn unit_solid(base: Base) -> (Vec<DVec3>, &'static [[u32; 3]]) {
    let unit = |c: &[f64; 3]| DVec3::from_array(*c).normalize();
    match base {
        Base::Tetrahedron => (
            TETRAHEDRON_CORNERS.iter().map(unit).collect(),
            &TETRAHEDRON_FACES,
        ),
        Base::Octahedron => (
            OCTAHEDRON_CORNERS.iter().map(unit).collect(),
            &OCTAHEDRON_FACES,
        ),
        Base::Icosahedron => (
            icosahedron_corners().iter().map(unit).collect(),
            &ICOSAHEDRON_FACES,
        ),
    }
}

/// The tetrahedron (4 vertices, 4 faces), octahedron (6, 8) or icosahedron
/// (12, 20) with its vertices on the sphere of `radius` around the origin,
/// faces counter-clockwise seen from outside.
///
/// The radius is used as given (no checks); [`super::generate`] refuses
/// radii outside [`super::RADIUS_RANGE`].
///
/// # Equation
///
/// `V − E + F = 2`: tetrahedron `4 − 6 + 4`, octahedron `6 − 12 + 8`,
/// icosahedron `12 − 30 + 20`.
pub fn platonic(base: Base, radius: f32) -> TriMesh {
    let (corners, faces) = unit_solid(base);
    let r = f64::from(radius);
    TriMesh {
        positions: corners.iter().map(|c| (*c * r).as_vec3()).collect(),
        triangles: faces.to_vec(),
    }
}
