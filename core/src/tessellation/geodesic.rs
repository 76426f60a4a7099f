//! Frequency (geodesic) subdivision: every face of a platonic solid cut into
//! an `f × f` triangular grid, projected onto the sphere.

use glam::{DVec3, Vec3};

use super::Base;
use super::TriMesh;
use super::platonic::unit_solid;

/// The numbered edges of a base mesh and, per face, its edges' numbers and
/// directions (see [`number_edges`]).
pub(crate) type BaseEdges<const N: usize> = (Vec<[u32; 2]>, Vec<[(usize, bool); N]>);

/// Numbers the edges of a small base mesh (linear search, at most 30 edges)
/// as `(smaller, larger)` vertex pairs, and returns for each face and each of
/// its edges `(a, b)`, `(b, c)`, `(c, a)` the edge's number and whether the
/// face runs along it from the smaller end.
pub(crate) fn number_edges<const N: usize>(faces: &[[u32; N]]) -> BaseEdges<N> {
    let mut edges: Vec<[u32; 2]> = Vec::new();
    let mut face_edges = Vec::with_capacity(faces.len());
    for face in faces {
        let mut own = [(0usize, true); N];
        // Corner k and the next one, k + 1 (mod N).
        let next = face.iter().cycle().skip(1);
        for (slot, (&a, &b)) in own.iter_mut().zip(face.iter().zip(next)) {
            let key = [a.min(b), a.max(b)];
            let index = edges.iter().position(|e| *e == key).unwrap_or_else(|| {
                edges.push(key);
                edges.len() - 1
            });
            *slot = (index, a < b);
        }
        face_edges.push(own);
    }
    (edges, face_edges)
}

/// `radius · p/|p|`, rounded to `f32`.
fn project(p: DVec3, radius: f64) -> Vec3 {
    (p.normalize() * radius).as_vec3()
}

/// The geodesic sphere of `frequency` `f` on `base` (the caller has checked
/// `f ≥ 1` and the size).
///
/// Face `(A, B, C)`'s grid point `(i, j)`, `i, j ≥ 0`, `i + j ≤ f`, is
/// `((f − i − j)·A + i·B + j·C)/f`, projected onto the sphere along the ray
/// from the centre (flat spacing, as three.js's `PolyhedronGeometry`). The
/// points on a base edge are made once per edge and shared by both faces;
/// corners are the base's vertices. The grid's "up" triangles are
/// `(i, j), (i + 1, j), (i, j + 1)` and its "down" triangles
/// `(i + 1, j), (i + 1, j + 1), (i, j + 1)`, both counter-clockwise like
/// `A, B, C`.
///
/// Because the weights are the exact ratios `i/f`, the vertices of frequency
/// `f` are, bit for bit, among those of every multiple of `f`.
///
/// # Equation
///
/// Per face `f(f + 1)/2` up and `f(f − 1)/2` down triangles: `F = N0·f²`.
/// `V = V0 + E0(f − 1) + F0(f − 1)(f − 2)/2 = F/2 + 2`
/// (icosahedron: `10f² + 2`).
pub(crate) fn geodesic(base: Base, frequency: u32, radius: f64) -> TriMesh {
    let (corners, faces) = unit_solid(base);
    let (edges, face_edges) = number_edges(faces);
    let f = frequency.max(1);
    let ff = f64::from(f);
    let per_edge = (f - 1) as usize;
    let per_face = per_edge * per_edge.saturating_sub(1) / 2;
    let total = corners.len() + edges.len() * per_edge + faces.len() * per_face;

    let mut positions: Vec<Vec3> = Vec::with_capacity(total);
    positions.extend(corners.iter().map(|c| (*c * radius).as_vec3()));
    let edge_start = positions.len();
    // The base's indices are in range (its faces are constants over its
    // corners), so `corner` never falls back.
    let corner = |i: u32| corners.get(i as usize).copied().unwrap_or(DVec3::ZERO);
    for &[lo, hi] in &edges {
        let (a, b) = (corner(lo), corner(hi));
        for s in 1..f {
            let p = a * (f64::from(f - s) / ff) + b * (f64::from(s) / ff);
            positions.push(project(p, radius));
        }
    }
    // Index of the point `s` parts along face edge `k` from its start.
    let edge_point = |(edge, forward): (usize, bool), s: u32| -> u32 {
        let from_lo = if forward { s } else { f - s };
        (edge_start + edge * per_edge + from_lo as usize - 1) as u32
    };

    let grid_len = (f as usize + 1) * (f as usize + 2) / 2;
    let mut ids = vec![0u32; grid_len];
    let mut triangles = Vec::with_capacity(faces.len() * f as usize * f as usize);
    for (face, own) in faces.iter().zip(&face_edges) {
        let [ia, ib, ic] = *face;
        let (a, b, c) = (corner(ia), corner(ib), corner(ic));
        // Row j holds i = 0..=f − j.
        let points = (0..=f).flat_map(|j| (0..=f - j).map(move |i| (i, j)));
        for (id, (i, j)) in ids.iter_mut().zip(points) {
            *id = if j == 0 && i == 0 {
                ia
            } else if j == 0 && i == f {
                ib
            } else if j == f {
                ic
            } else if j == 0 {
                edge_point(own[0], i)
            } else if i + j == f {
                edge_point(own[1], j)
            } else if i == 0 {
                // Edge (c, a) runs from C: j parts from A is f − j from C.
                edge_point(own[2], f - j)
            } else {
                let p = a * (f64::from(f - i - j) / ff)
                    + b * (f64::from(i) / ff)
                    + c * (f64::from(j) / ff);
                positions.push(project(p, radius));
                (positions.len() - 1) as u32
            };
        }
        let mut rest: &[u32] = &ids;
        for j in 0..f {
            let len = (f - j) as usize + 1;
            let Some((row, tail)) = rest.split_at_checked(len) else {
                break;
            };
            let next = tail.get(..len - 1).unwrap_or_default();
            // The up triangle at each (i, j), i < f − j, then the down
            // triangle after it, except after the last.
            for (i, (pair, &p01)) in row.windows(2).zip(next).enumerate() {
                let &[p00, p10] = pair else {
                    continue;
                };
                triangles.push([p00, p10, p01]);
                if let Some(&p11) = next.get(i + 1) {
                    triangles.push([p10, p11, p01]);
                }
            }
            rest = tail;
        }
    }
    TriMesh {
        positions,
        triangles,
    }
}
