//! Catmull–Clark (1978), the well-known approximating reference, and the
//! linear split that makes any polygon mesh all-quad. Both share the
//! refinement connectivity of [`PolyMesh::refine_topology_into`], and fill
//! the caller's buffers (their capacity is reused).
//!
//! Catmull–Clark's rules are written in [`weights`](super::weights)
//! ([`catmull_clark_vertex`](super::weights::catmull_clark_vertex),
//! [`CATMULL_CLARK_EDGE`](super::weights::CATMULL_CLARK_EDGE)): the face
//! point is the centroid, the edge point `(p + q + F_1 + F_2)/4` (on a
//! boundary `(p + q)/2`), the vertex point `(Q + R + (n − 2)S)/n` (on a
//! boundary `(p_− + 6p + p_+)/8`, a corner stays). This step evaluates them
//! in `f32` in the grouping written here (sums first, then the divisions),
//! which a test holds to the symbolic evaluation of the same rules.
//!
//! The step makes the face points and, in the same pass, every edge point
//! whose two faces are done (an interior edge at its second half-edge, a
//! boundary edge at once); then each vertex point from its ring. A vertex's
//! sums are taken over its outgoing half-edges in index order (the order
//! one pass over all half-edges would add them in), so the bits do not
//! depend on how the ring is walked. Nothing is accumulated per vertex in
//! separate arrays, and sums run in `Vec3A` (the same arithmetic as `Vec3`,
//! lane by lane, one SIMD instruction per operation).

#![allow(clippy::indexing_slicing)] // indices come from the validated topology

use glam::{Vec3, Vec3A};
use rayon::prelude::*;

use super::topology::{NONE, PolyMesh, quad_next, quad_prev, size_positions};
use crate::parallel::Scatter;

/// Tuned vertex rules by valence, in `f32` (empty for Catmull–Clark's own).
#[derive(Clone, Debug, Default)]
pub(crate) struct VertexRules32(Vec<(usize, [f32; 3])>);

impl VertexRules32 {
    pub(crate) fn new(rules: &super::RuleSet) -> VertexRules32 {
        VertexRules32(
            rules
                .vertex_rules
                .iter()
                .map(|(&v, r)| (v, [r.centre as f32, r.neighbour as f32, r.face as f32]))
                .collect(),
        )
    }

    fn get(&self, v: usize) -> Option<[f32; 3]> {
        self.0.iter().find(|(n, _)| *n == v).map(|(_, w)| *w)
    }
}

/// One Catmull–Clark step of `mesh` into `out`; `ring` and `scatter` are
/// work space. A mesh that [`PolyMesh::refines_in_parallel`] is refined
/// on every thread of the pool: face points, then edge points,
/// then vertex points, each pass in parallel, every point the same sum as
/// serially.
pub(crate) fn step_into(
    mesh: &PolyMesh,
    vertex: &VertexRules32,
    out: &mut PolyMesh,
    ring: &mut Vec<u32>,
    scatter: &mut Scatter,
) {
    let v_count = mesh.positions.len();
    let e_count = mesh.edge_count as usize;
    let f_count = mesh.face_count();
    let parallel = mesh.refines_in_parallel();
    mesh.refine_topology_into(out, scatter);
    size_positions(&mut out.positions, v_count + e_count + f_count, parallel);
    out.positions
        .resize(v_count + e_count + f_count, Vec3::ZERO);
    let (olds, new) = out.positions.split_at_mut(v_count);
    let (edges, faces) = new.split_at_mut(e_count);
    if parallel {
        quad_faces_and_edges_parallel(mesh, faces, edges, scatter);
        let faces = &*faces;
        olds.par_iter_mut()
            .enumerate()
            .with_min_len(1 << 12)
            .for_each_init(Vec::new, |ring, (p, np)| {
                *np = vertex_point(mesh, vertex, faces, p, ring);
            });
    } else {
        if mesh.quads {
            quad_faces_and_edges(mesh, faces, edges);
        } else {
            faces_and_edges(mesh, faces, edges);
        }
        let faces = &*faces;
        for (p, np) in olds.iter_mut().enumerate() {
            *np = vertex_point(mesh, vertex, faces, p, ring);
        }
    }
}

/// The vertex point of old vertex `p`, with the new face points `faces`;
/// `ring` is work space.
#[inline]
fn vertex_point(
    mesh: &PolyMesh,
    vertex: &VertexRules32,
    faces: &[Vec3],
    p: usize,
    ring: &mut Vec<u32>,
) -> Vec3 {
    let pos = &mesh.positions[..];
    let at = |i: u32| Vec3A::from(pos[i as usize]);
    let s = at(p as u32);
    let start = mesh.vertex_start[p];
    Vec3::from(if mesh.twin[start as usize] == NONE {
        boundary_point(mesh, start, s)
    } else if let Some(out) = quad_valence_4(mesh, start) {
        // The general sum below, unrolled for four quads.
        let mut nbr = Vec3A::ZERO;
        let mut fsum = Vec3A::ZERO;
        for h in out {
            nbr += at(mesh.corner_vertex[quad_next(h) as usize]);
            fsum += Vec3A::from(faces[(h >> 2) as usize]);
        }
        (fsum / 4.0 + nbr / 4.0 + 2.0 * s) / 4.0
    } else {
        outgoing_sorted(mesh, start, ring);
        let mut nbr = Vec3A::ZERO;
        let mut fsum = Vec3A::ZERO;
        for &h in ring.iter() {
            nbr += at(mesh.dest(h));
            fsum += Vec3A::from(faces[mesh.face_of(h) as usize]);
        }
        if let Some([centre, neighbour, face]) = vertex.get(ring.len()) {
            return Vec3::from(centre * s + neighbour * nbr + face * fsum);
        }
        let n = ring.len() as f32;
        (fsum / n + nbr / n + (n - 2.0) * s) / n
    })
}

/// The edge point of the edge from `c` to `d` at half-edge `h` with twin
/// `t`, given the face point `centroid` of h's face and `faces` (which
/// holds the twin's): the boundary midpoint, or, at the edge's second
/// half-edge (the twin comes first), the sum in the order the
/// representative gives it; `None` at the first half-edge of an interior
/// edge.
#[inline]
fn edge_point(
    h: u32,
    t: u32,
    c: Vec3A,
    d: Vec3A,
    centroid: Vec3A,
    faces: &[Vec3],
    face_of_twin: impl Fn(u32) -> u32,
) -> Option<Vec3> {
    if t == NONE {
        Some(Vec3::from(0.5 * (c + d)))
    } else if t < h {
        let first = Vec3A::from(faces[face_of_twin(t) as usize]);
        Some(Vec3::from(0.25 * (d + c + first + centroid)))
    } else {
        None
    }
}

/// [`quad_faces_and_edges`] on every thread: every face point first, then
/// the edge points (stored through `scatter`, as the edge ids are in no
/// particular order), from the finished face points.
fn quad_faces_and_edges_parallel(
    mesh: &PolyMesh,
    faces: &mut [Vec3],
    edges: &mut [Vec3],
    scatter: &mut Scatter,
) {
    let at = |i: u32| Vec3A::from(mesh.positions[i as usize]);
    let (cv4, _) = mesh.corner_vertex.as_chunks::<4>();
    let (tw4, _) = mesh.twin.as_chunks::<4>();
    let (ed4, _) = mesh.edge.as_chunks::<4>();
    faces
        .par_iter_mut()
        .zip(cv4)
        .with_min_len(1 << 12)
        .for_each(|(face, c)| *face = Vec3::from(centroid(c.map(at))));
    scatter.reset(3 * edges.len());
    let faces = &*faces;
    let scatter = &*scatter;
    cv4.par_iter()
        .zip(tw4.par_iter().zip(ed4))
        .enumerate()
        .with_min_len(1 << 12)
        .for_each(|(f, (c, (t, ed)))| {
            let p = c.map(at);
            let own = Vec3A::from(faces[f]);
            for i in 0..4 {
                let h = 4 * f as u32 + i as u32;
                if let Some(point) =
                    edge_point(h, t[i], p[i], p[(i + 1) & 3], own, faces, |t| t >> 2)
                {
                    scatter.set_point(ed[i] as usize, point);
                }
            }
        });
    scatter.copy_points_to(edges);
}

/// The centroid of a quad's corners, summed in order.
#[inline]
fn centroid(p: [Vec3A; 4]) -> Vec3A {
    let mut sum = Vec3A::ZERO;
    for x in p {
        sum += x;
    }
    sum / 4.0
}

/// Face points, and the edge points whose faces are both made: a boundary
/// edge at once, an interior one at its second half-edge (the twin, which
/// comes first, is the edge's representative and its face point is made).
/// The sum is written in the order the representative gives it.
fn faces_and_edges(mesh: &PolyMesh, faces: &mut [Vec3], edges: &mut [Vec3]) {
    let at = |i: u32| Vec3A::from(mesh.positions[i as usize]);
    for f in 0..faces.len() {
        let (s, e) = mesh.face_range(f);
        let corners = &mesh.corner_vertex[s as usize..e as usize];
        let mut sum = Vec3A::ZERO;
        for &c in corners {
            sum += at(c);
        }
        let centroid = sum / (e - s) as f32;
        faces[f] = Vec3::from(centroid);
        // Half-edge h = s + i runs from corner i to corner i + 1.
        for (i, &c) in corners.iter().enumerate() {
            let h = s + i as u32;
            let t = mesh.twin[h as usize];
            let d = corners[(i + 1) % corners.len()];
            if let Some(point) =
                edge_point(h, t, at(c), at(d), centroid, faces, |t| mesh.face_of(t))
            {
                edges[mesh.edge[h as usize] as usize] = point;
            }
        }
    }
}

/// [`faces_and_edges`] for an all-quad mesh: face `f` is half-edges
/// `4f .. 4f + 3`, read four at a time.
fn quad_faces_and_edges(mesh: &PolyMesh, faces: &mut [Vec3], edges: &mut [Vec3]) {
    let at = |i: u32| Vec3A::from(mesh.positions[i as usize]);
    let (cv4, _) = mesh.corner_vertex.as_chunks::<4>();
    let (tw4, _) = mesh.twin.as_chunks::<4>();
    let (ed4, _) = mesh.edge.as_chunks::<4>();
    for (f, ((c, t), ed)) in cv4.iter().zip(tw4).zip(ed4).enumerate() {
        let p = c.map(at);
        let centroid = centroid(p);
        faces[f] = Vec3::from(centroid);
        for i in 0..4 {
            let h = 4 * f as u32 + i as u32;
            if let Some(point) =
                edge_point(h, t[i], p[i], p[(i + 1) & 3], centroid, faces, |t| t >> 2)
            {
                edges[ed[i] as usize] = point;
            }
        }
    }
}

/// A boundary vertex `s` with outgoing boundary half-edge `start`: with two
/// faces or more the cubic B-spline rule along the boundary, with one (a
/// corner) it stays.
fn boundary_point(mesh: &PolyMesh, start: u32, s: Vec3A) -> Vec3A {
    // Walk to the last face; its half-edge into the vertex is the incoming
    // boundary half-edge.
    let mut h = start;
    let mut faces = 1;
    loop {
        let t = mesh.twin[mesh.prev(h) as usize];
        if t == NONE {
            break;
        }
        h = t;
        faces += 1;
    }
    if faces < 2 {
        return s;
    }
    let at = |i: u32| Vec3A::from(mesh.positions[i as usize]);
    // The two neighbours along the boundary; the order of a two-term sum
    // does not change it.
    let sum = at(mesh.dest(start)) + at(mesh.origin(mesh.prev(h)));
    (sum + 6.0 * s) / 8.0
}

/// The four outgoing half-edges, sorted by index, of an interior vertex of
/// valence 4 in an all-quad mesh (`None` for any other vertex): four steps
/// round lead back to the start. Sorted with a five-comparator network.
#[inline]
fn quad_valence_4(mesh: &PolyMesh, start: u32) -> Option<[u32; 4]> {
    if !mesh.quads {
        return None;
    }
    let step = |h: u32| mesh.twin[quad_prev(h) as usize];
    let h1 = step(start);
    let h2 = step(h1);
    let h3 = step(h2);
    if h2 == start || step(h3) != start {
        return None;
    }
    let sort2 = |x: u32, y: u32| (x.min(y), x.max(y));
    let (a, b) = sort2(start, h1);
    let (c, d) = sort2(h2, h3);
    let (a, c) = sort2(a, c);
    let (b, d) = sort2(b, d);
    let (b, c) = sort2(b, c);
    Some([a, b, c, d])
}

/// The outgoing half-edges of the interior vertex starting at `start`,
/// sorted by index, into `ring`.
fn outgoing_sorted(mesh: &PolyMesh, start: u32, ring: &mut Vec<u32>) {
    ring.clear();
    let mut h = start;
    loop {
        ring.push(h);
        let t = mesh.twin[mesh.prev(h) as usize];
        if t == start || t == NONE || ring.len() > mesh.corner_vertex.len() {
            break;
        }
        h = t;
    }
    ring.sort_unstable();
}

/// One linear split: face centroids and edge midpoints, old vertices kept
/// (every face of `n` corners becomes `n` quads, the surface does not move).
pub(crate) fn linear_split(mesh: &PolyMesh) -> PolyMesh {
    let mut out = PolyMesh::empty();
    linear_split_into(mesh, &mut out);
    out
}

/// [`linear_split`] into `out`.
pub(crate) fn linear_split_into(mesh: &PolyMesh, out: &mut PolyMesh) {
    let v_count = mesh.positions.len();
    let e_count = mesh.edge_count as usize;
    let f_count = mesh.face_count();
    mesh.refine_topology_into(out, &mut Scatter::default());
    size_positions(&mut out.positions, v_count + e_count + f_count, false);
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
        let corners = mesh.face(f);
        let mut sum = Vec3::ZERO;
        for &c in corners {
            sum += pos[c as usize];
        }
        *fp = sum / corners.len() as f32;
    }
}
