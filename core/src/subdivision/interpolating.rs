//! One step of the interpolating 4-point quad scheme.
//!
//! Old vertices are kept. With the 1-D 4-point weights `a = −w`, `b = ½ + w`:
//!
//! * the edge point of edge `p q` is `b(p + q) + a(s(p; q) + s(q; p))`, where
//!   `s(p; q)` is the vertex straight on beyond `p` coming from `q`;
//! * the face point is the tensor product over the face's 4×4 neighbourhood:
//!   `b²` on the four corners, `ab` on the two points straight on beyond each
//!   corner along the face's edges, `a²` on the point diagonally beyond each
//!   corner.
//!
//! Where those points exist (regular interior vertices) they are real
//! vertices; elsewhere they are made per vertex:
//!
//! * **interior extraordinary vertex** (valence ≠ 4): from its ring by the
//!   [`RuleSet`](super::RuleSet);
//! * **boundary vertex** with `m` faces (neighbours `q_0 … q_m`, `q_0` and
//!   `q_m` on the boundary), extrapolating linearly as a tensor-product grid
//!   continued past its border would:
//!   - along the boundary, `m = 2`: the next boundary vertex (`q_2` beyond
//!     from `q_0`), so boundary curves follow the 1-D 4-point rule;
//!     at a corner (`m ≠ 2`): `2p − q` (the curve continued straight);
//!   - inwards, `s(p; q_j) = q_{j±2}` when exactly one of those exists
//!     (an L-shaped concave corner has them), otherwise `2p − q_j`;
//!   - diagonals: `m = 1` (a convex corner) `4p − 2q_0 − 2q_1 + r_0`;
//!     `m = 2` the point below the neighbouring boundary vertex, `2q_2 − r_1`
//!     for face 0 and `2q_0 − r_0` for face 1; otherwise the real `r_{k±2}`
//!     when exactly one exists, else the parallelogram `s(p; q_k) + s(p;
//!     q_{k+1}) − p`.
//!
//! On a regular grid (boundary included) this is exactly the tensor product
//! of the 1-D 4-point scheme with ends extrapolated as `P_{−1} = 2P_0 − P_1`.

#![allow(clippy::indexing_slicing)] // indices come from the validated topology

use glam::Vec3;

use super::rules::{RuleSet, Stencil, four_point};
use super::topology::{NONE, PolyMesh, Ring};

/// The rule set's stencils in `f32`, looked up by valence.
pub(crate) struct Rules32 {
    by_valence: Vec<Option<(Stencil32, Stencil32)>>,
    set: RuleSet,
}

#[derive(Clone)]
struct Stencil32 {
    centre: f32,
    q: Vec<f32>,
    r: Vec<f32>,
}

impl Stencil32 {
    fn of(s: &Stencil) -> Stencil32 {
        Stencil32 {
            centre: s.centre as f32,
            q: s.q.iter().map(|&w| w as f32).collect(),
            r: s.r.iter().map(|&w| w as f32).collect(),
        }
    }

    /// The virtual point counted from neighbour `k`.
    fn apply(&self, pts: &[Vec3], p: Vec3, ring: &Ring, k: usize) -> Vec3 {
        let v = ring.q.len();
        let mut acc = p * self.centre;
        for i in 0..v {
            let j = (k + i) % v;
            acc += pts[ring.q[j] as usize] * self.q[i] + pts[ring.r[j] as usize] * self.r[i];
        }
        acc
    }
}

impl Rules32 {
    pub(crate) fn new(set: &RuleSet) -> Rules32 {
        Rules32 {
            by_valence: Vec::new(),
            set: set.clone(),
        }
    }

    fn get(&mut self, v: usize) -> &(Stencil32, Stencil32) {
        if self.by_valence.len() <= v {
            self.by_valence.resize(v + 1, None);
        }
        let slot = &mut self.by_valence[v];
        slot.get_or_insert_with(|| {
            let rule = self.set.rule(v);
            (Stencil32::of(&rule.straight), Stencil32::of(&rule.diagonal))
        })
    }
}

/// A point a stencil needs: an existing vertex, or one made for it.
enum Beyond {
    Vertex(u32),
    Point(Vec3),
}

/// One refinement step of an all-quad mesh.
pub(crate) fn step(mesh: &PolyMesh, tension: f32, rules: &mut Rules32) -> PolyMesh {
    debug_assert!(mesh.quads);
    let (a, b) = {
        let (a, b) = four_point(f64::from(tension));
        (a as f32, b as f32)
    };
    let n = mesh.corner_vertex.len();
    let v_count = mesh.positions.len();
    // Old positions followed by the virtual points made below.
    let mut pts: Vec<Vec3> = Vec::with_capacity(v_count + v_count / 8 + 16);
    pts.extend_from_slice(&mesh.positions);
    // Per half-edge h: the point beyond its origin (coming from its end), the
    // point beyond its end (coming from its origin), and the point diagonally
    // beyond its origin, opposite h's face.
    let mut beyond_origin = vec![0u32; n];
    let mut beyond_dest = vec![0u32; n];
    let mut diagonal = vec![0u32; n];
    let mut ring = Ring::default();
    let mut s_idx: Vec<u32> = Vec::new();
    for p in 0..v_count as u32 {
        mesh.ring_into(p, &mut ring);
        let m = ring.out.len();
        let q = &ring.q;
        let r = &ring.r;
        if !ring.boundary && m == 4 {
            for k in 0..4 {
                let h = ring.out[k];
                beyond_origin[h as usize] = q[(k + 2) & 3];
                diagonal[h as usize] = r[(k + 2) & 3];
                beyond_dest[mesh.prev(h) as usize] = q[(k + 3) & 3];
            }
            continue;
        }
        let pp = pts[p as usize];
        let push = |pts: &mut Vec<Vec3>, x: Vec3| {
            pts.push(x);
            (pts.len() - 1) as u32
        };
        s_idx.clear();
        if ring.boundary {
            // m faces, m + 1 neighbours.
            for j in 0..=m {
                let real = if j == 0 || j == m {
                    (m == 2).then(|| q[m - j])
                } else {
                    match (j + 2 <= m, j >= 2) {
                        (true, false) => Some(q[j + 2]),
                        (false, true) => Some(q[j - 2]),
                        _ => None,
                    }
                };
                let idx = real.unwrap_or_else(|| {
                    let x = 2.0 * pp - pts[q[j] as usize];
                    push(&mut pts, x)
                });
                s_idx.push(idx);
            }
            for k in 0..m {
                let h = ring.out[k];
                beyond_origin[h as usize] = s_idx[k];
                beyond_dest[mesh.prev(h) as usize] = s_idx[k + 1];
                let at = |i: u32| pts[i as usize];
                let made = match (m, k) {
                    (1, _) => Beyond::Point(4.0 * pp - 2.0 * at(q[0]) - 2.0 * at(q[1]) + at(r[0])),
                    (2, 0) => Beyond::Point(2.0 * at(q[2]) - at(r[1])),
                    (2, _) => Beyond::Point(2.0 * at(q[0]) - at(r[0])),
                    _ => match (k + 2 < m, k >= 2) {
                        (true, false) => Beyond::Vertex(r[k + 2]),
                        (false, true) => Beyond::Vertex(r[k - 2]),
                        _ => Beyond::Point(at(s_idx[k]) + at(s_idx[k + 1]) - pp),
                    },
                };
                diagonal[h as usize] = match made {
                    Beyond::Vertex(i) => i,
                    Beyond::Point(x) => push(&mut pts, x),
                };
            }
        } else {
            let (straight, diag) = rules.get(m);
            for k in 0..m {
                let x = straight.apply(&pts, pp, &ring, k);
                s_idx.push(push(&mut pts, x));
            }
            for k in 0..m {
                let h = ring.out[k];
                beyond_origin[h as usize] = s_idx[k];
                beyond_dest[mesh.prev(h) as usize] = s_idx[(k + 1) % m];
                let x = diag.apply(&pts, pp, &ring, k);
                diagonal[h as usize] = push(&mut pts, x);
            }
        }
    }

    let mut out = mesh.refine_topology();
    let e_count = mesh.edge_count as usize;
    let f_count = mesh.face_count();
    out.positions.extend_from_slice(&mesh.positions);
    out.positions
        .resize(v_count + e_count + f_count, Vec3::ZERO);
    let (_, new) = out.positions.split_at_mut(v_count);
    let (edges, faces) = new.split_at_mut(e_count);
    for h in 0..n as u32 {
        let t = mesh.twin[h as usize];
        if t == NONE || h < t {
            let o = pts[mesh.corner_vertex[h as usize] as usize];
            let d = pts[mesh.corner_vertex[mesh.next(h) as usize] as usize];
            let s = pts[beyond_origin[h as usize] as usize] + pts[beyond_dest[h as usize] as usize];
            edges[mesh.edge[h as usize] as usize] = b * (o + d) + a * s;
        }
    }
    let (ab, aa, bb) = (a * b, a * a, b * b);
    for (f, out_face) in faces.iter_mut().enumerate() {
        let mut corners = Vec3::ZERO;
        let mut sides = Vec3::ZERO;
        let mut diagonals = Vec3::ZERO;
        for i in 0..4 {
            let h = 4 * f + i;
            let prev = 4 * f + ((i + 3) & 3);
            corners += pts[mesh.corner_vertex[h] as usize];
            sides += pts[beyond_origin[h] as usize] + pts[beyond_dest[prev] as usize];
            diagonals += pts[diagonal[h] as usize];
        }
        *out_face = bb * corners + ab * sides + aa * diagonals;
    }
    out
}
