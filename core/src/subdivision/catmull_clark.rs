//! Catmull–Clark (1978), the well-known approximating reference, and the
//! linear split that makes any polygon mesh all-quad. Both share the
//! refinement connectivity of [`PolyMesh::refine_topology`].
//!
//! Catmull–Clark on faces of any size:
//!
//! * face point: the centroid of the face's corners;
//! * edge point: inside `(p + q + F_1 + F_2)/4`, on a boundary `(p + q)/2`;
//! * vertex point: inside, valence `n`: `(Q + R_n + (n − 2)S)/n` with `Q` the
//!   mean of the adjacent face points, `R_n` the mean of the neighbours and
//!   `S` the vertex (the same as the usual `(Q + 2R + (n−3)S)/n` with edge
//!   midpoints `R`); on a boundary with two faces or more, the cubic B-spline
//!   rule along the boundary `(p_− + 6p + p_+)/8`; a corner (one face) stays.

#![allow(clippy::indexing_slicing)] // indices come from the validated topology

use glam::Vec3;

use super::topology::{NONE, PolyMesh};

/// One Catmull–Clark step.
pub(crate) fn step(mesh: &PolyMesh) -> PolyMesh {
    let v_count = mesh.positions.len();
    let e_count = mesh.edge_count as usize;
    let f_count = mesh.face_count();
    let mut out = mesh.refine_topology();
    out.positions
        .resize(v_count + e_count + f_count, Vec3::ZERO);
    let (olds, new) = out.positions.split_at_mut(v_count);
    let (edges, faces) = new.split_at_mut(e_count);
    let pos = &mesh.positions;
    for (f, fp) in faces.iter_mut().enumerate() {
        let (s, e) = (mesh.face_start[f] as usize, mesh.face_start[f + 1] as usize);
        let mut sum = Vec3::ZERO;
        for &c in &mesh.corner_vertex[s..e] {
            sum += pos[c as usize];
        }
        *fp = sum / (e - s) as f32;
    }
    // Per vertex: sum of neighbours and of adjacent face points, faces
    // around it, and (boundary) the sum of its two boundary neighbours.
    let mut nbr = vec![Vec3::ZERO; v_count];
    let mut fsum = vec![Vec3::ZERO; v_count];
    let mut count = vec![0u32; v_count];
    let mut bsum = vec![Vec3::ZERO; v_count];
    for h in 0..mesh.corner_vertex.len() as u32 {
        let o = mesh.corner_vertex[h as usize] as usize;
        let d = mesh.dest(h) as usize;
        let fp = faces[mesh.face_of(h) as usize];
        nbr[o] += pos[d];
        fsum[o] += fp;
        count[o] += 1;
        let t = mesh.twin[h as usize];
        if t == NONE {
            edges[mesh.edge[h as usize] as usize] = 0.5 * (pos[o] + pos[d]);
            bsum[o] += pos[d];
            bsum[d] += pos[o];
        } else if h < t {
            let other = faces[mesh.face_of(t) as usize];
            edges[mesh.edge[h as usize] as usize] = 0.25 * (pos[o] + pos[d] + fp + other);
        }
    }
    for (p, np) in olds.iter_mut().enumerate() {
        let s = pos[p];
        let n = count[p] as f32;
        *np = if !mesh.is_boundary_vertex(p) {
            (fsum[p] / n + nbr[p] / n + (n - 2.0) * s) / n
        } else if count[p] >= 2 {
            (bsum[p] + 6.0 * s) / 8.0
        } else {
            s
        };
    }
    out
}

/// One linear split: face centroids and edge midpoints, old vertices kept
/// (every face of `n` corners becomes `n` quads, the surface does not move).
pub(crate) fn linear_split(mesh: &PolyMesh) -> PolyMesh {
    let v_count = mesh.positions.len();
    let e_count = mesh.edge_count as usize;
    let f_count = mesh.face_count();
    let mut out = mesh.refine_topology();
    out.positions.extend_from_slice(&mesh.positions);
    out.positions
        .resize(v_count + e_count + f_count, Vec3::ZERO);
    let (_, new) = out.positions.split_at_mut(v_count);
    let (edges, faces) = new.split_at_mut(e_count);
    let pos = &mesh.positions;
    for h in 0..mesh.corner_vertex.len() as u32 {
        let t = mesh.twin[h as usize];
        if t == NONE || h < t {
            let (o, d) = (mesh.origin(h) as usize, mesh.dest(h) as usize);
            edges[mesh.edge[h as usize] as usize] = 0.5 * (pos[o] + pos[d]);
        }
    }
    for (f, fp) in faces.iter_mut().enumerate() {
        let (s, e) = (mesh.face_start[f] as usize, mesh.face_start[f + 1] as usize);
        let mut sum = Vec3::ZERO;
        for &c in &mesh.corner_vertex[s..e] {
            sum += pos[c as usize];
        }
        *fp = sum / (e - s) as f32;
    }
    out
}
