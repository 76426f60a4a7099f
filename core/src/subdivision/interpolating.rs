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
//!
//! # How the step is computed
//!
//! One pass over the faces makes every face point and, at each edge's
//! representative half-edge, its edge point. Per face corner `c` it needs
//! three points beyond `c`: straight on coming from the next corner, straight
//! on coming from the previous one, and diagonally opposite the face.
//!
//! * At a regular interior vertex (almost all of them) these are real
//!   vertices, found by stepping three faces on around `c` with the twins;
//!   the fourth step must come back to the corner, which is also the test
//!   that `c` is regular. Nothing is stored per half-edge.
//! * Every other vertex has its points made once, on first use, from its
//!   ring exactly as the rules above say, and kept in a small table.
//!
//! Old positions are read in place (virtual points are values, never
//! appended to a copy of the vertex array), and sums run in `Vec3A`.
//!
//! On a large mesh the faces are split into parts run on every thread
//! (see [`crate::parallel`]): each part keeps its own table of irregular
//! vertices (a vertex near two parts is made twice, the same bits), face
//! points go straight to their slots, and edge points, whose ids follow no
//! order of the faces, through a [`Scatter`].

#![allow(clippy::indexing_slicing)] // indices come from the validated topology

use std::collections::HashMap;

use glam::{Vec3, Vec3A};
use rayon::prelude::*;

use super::rules::{RuleSet, Stencil};
use super::topology::{NONE, PolyMesh, Ring, quad_next, quad_prev, size_positions};
use super::weights::{FaceRule, FourPoint};
use crate::parallel::Scatter;

/// The rule set's stencils in `f32`, looked up by valence and converted on
/// first use (a mesh without extraordinary vertices never converts, nor
/// allocates, anything).
pub(crate) struct Rules32<'a> {
    by_valence: Vec<Option<(Stencil32, Stencil32)>>,
    set: &'a RuleSet,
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
    fn apply(&self, pos: &[Vec3], p: Vec3, ring: &Ring, k: usize) -> Vec3 {
        let v = ring.q.len();
        let mut acc = p * self.centre;
        for i in 0..v {
            let j = (k + i) % v;
            acc += pos[ring.q[j] as usize] * self.q[i] + pos[ring.r[j] as usize] * self.r[i];
        }
        acc
    }
}

impl<'a> Rules32<'a> {
    pub(crate) fn new(set: &'a RuleSet) -> Rules32<'a> {
        Rules32 {
            by_valence: Vec::new(),
            set,
        }
    }

    /// How the rule set makes face points.
    pub(crate) fn faces(&self) -> FaceRule {
        self.set.faces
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

/// The three points beyond one face corner `c` (whose half-edge in the face
/// runs from `c` to the next corner):
/// `[straight on from the next corner, straight on from the previous
/// corner, diagonal]`.
type Beyond = [Vec3; 3];

/// Work space of [`step_into`], kept between steps so that refining again
/// allocates nothing new.
#[derive(Clone, Debug, Default)]
pub(crate) struct Scratch {
    /// Per vertex: where its entries start in `entries`, or [`NONE`] before
    /// it is made. Filled on the first irregular corner of a step only.
    first: Vec<u32>,
    /// The same for one part of a parallel step, which meets few of the
    /// vertices: only those made, by vertex (used instead of `first` when
    /// `sparse`).
    first_sparse: HashMap<u32, u32>,
    sparse: bool,
    /// One entry per outgoing half-edge of each irregular vertex made so
    /// far, in ring order.
    entries: Vec<(u32, Beyond)>,
    ring: Ring,
    straight: Vec<Vec3>,
}

impl Scratch {
    /// Work space for one part of a parallel step.
    fn sparse() -> Scratch {
        Scratch {
            sparse: true,
            ..Scratch::default()
        }
    }
}

/// The points beyond the corners at irregular vertices (boundary, or
/// interior of valence ≠ 4), made on first use.
struct Irregular<'m, 'r, 's, 'w> {
    mesh: &'m PolyMesh,
    rules: &'r mut Rules32<'s>,
    work: &'w mut Scratch,
    /// `work.first` and `work.entries` have been reset for this mesh.
    started: bool,
}

impl Irregular<'_, '_, '_, '_> {
    /// The points beyond vertex `p` at its outgoing half-edge `h`. Rare
    /// next to regular corners: marked cold so the face loop keeps its
    /// registers for the regular path.
    #[cold]
    fn beyond(&mut self, p: u32, h: u32) -> Beyond {
        let first = if self.work.sparse {
            let next = self.work.entries.len() as u32;
            let first = *self.work.first_sparse.entry(p).or_insert(next);
            if first == next {
                self.make(p);
            }
            first
        } else {
            if !self.started {
                self.work.first.clear();
                self.work.first.resize(self.mesh.positions.len(), NONE);
                self.work.entries.clear();
                self.started = true;
            }
            if self.work.first[p as usize] == NONE {
                self.work.first[p as usize] = self.work.entries.len() as u32;
                self.make(p);
            }
            self.work.first[p as usize]
        };
        // The vertex's entries hold every outgoing half-edge, so this stops
        // inside them.
        let entries = &self.work.entries;
        let mut at = first as usize;
        while entries[at].0 != h {
            at += 1;
        }
        entries[at].1
    }

    /// Appends the entries of vertex `p`, following the rules in the module
    /// documentation.
    fn make(&mut self, p: u32) {
        let pos = &self.mesh.positions[..];
        let Scratch {
            entries,
            ring,
            straight: s,
            ..
        } = &mut *self.work;
        self.mesh.ring_into(p, ring);
        let m = ring.out.len();
        let (q, r) = (&ring.q, &ring.r);
        let pp = pos[p as usize];
        let at = |i: u32| pos[i as usize];
        s.clear();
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
                s.push(real.map_or_else(|| 2.0 * pp - at(q[j]), at));
            }
            for k in 0..m {
                let diagonal = match (m, k) {
                    (1, _) => 4.0 * pp - 2.0 * at(q[0]) - 2.0 * at(q[1]) + at(r[0]),
                    (2, 0) => 2.0 * at(q[2]) - at(r[1]),
                    (2, _) => 2.0 * at(q[0]) - at(r[0]),
                    _ => match (k + 2 < m, k >= 2) {
                        (true, false) => at(r[k + 2]),
                        (false, true) => at(r[k - 2]),
                        _ => s[k] + s[k + 1] - pp,
                    },
                };
                entries.push((ring.out[k], [s[k], s[k + 1], diagonal]));
            }
        } else if m == 4 {
            // Interior valence 4, the real vertices. The fast test in `step`
            // catches these first; kept so this function covers every vertex.
            for k in 0..4 {
                let beyond = [at(q[(k + 2) & 3]), at(q[(k + 3) & 3]), at(r[(k + 2) & 3])];
                entries.push((ring.out[k], beyond));
            }
        } else {
            let (straight, diagonal) = self.rules.get(m);
            for k in 0..m {
                s.push(straight.apply(pos, pp, ring, k));
            }
            for k in 0..m {
                let d = diagonal.apply(pos, pp, ring, k);
                entries.push((ring.out[k], [s[k], s[(k + 1) % m], d]));
            }
        }
    }
}

/// Walks round the four corners of the face whose half-edges are
/// `h0 .. h0 + 3` (with twins `t`), and gives for each corner whose vertex is
/// regular — interior with valence 4 — the two half-edges `(o2, o3)` that
/// lead to the vertices beyond it; `None` for any other vertex.
///
/// Stepping counter-clockwise round the vertex of corner `h` (to the twin
/// of the previous half-edge), `o1` is the outgoing half-edge after `h`, `o2`
/// the one opposite `h` and `o3` the one opposite `o1`. The vertex is regular
/// when a fourth step leads back to `h` and `o2` is not `h` itself (valence
/// 2). A step from [`NONE`] gives [`NONE`] (its previous corner is past the
/// end of `twin`, which `get` turns into [`NONE`]), so a boundary ends the
/// walk without a branch, and the four corners' walks are four independent
/// chains of loads that the processor runs side by side.
#[inline]
fn walk_corners(twin: &[u32], h0: u32, t: &[u32; 4]) -> [Option<(u32, u32)>; 4] {
    let step = |o: u32| twin.get(quad_prev(o) as usize).copied().unwrap_or(NONE);
    let o1 = [t[3], t[0], t[1], t[2]];
    let o2 = o1.map(step);
    let o3 = o2.map(step);
    let o4 = o3.map(step);
    std::array::from_fn(|i| {
        let h = h0 + i as u32;
        (o4[i] == h && o2[i] != h).then_some((o2[i], o3[i]))
    })
}

/// Input faces per part of a parallel step.
const FACE_CHUNK: usize = 1 << 12;

/// One refinement step of the all-quad `mesh` into `out` (whose arrays are
/// refilled), with `work` and `scatter` as work space, by the 4-point
/// `rule` (its weights taken once, in `f32`). A mesh that
/// [`PolyMesh::refines_in_parallel`] is refined on every thread of the pool, in
/// parts of [`FACE_CHUNK`] faces, each with its own table of irregular
/// vertices; every point is the same sum as serially.
pub(crate) fn step_into(
    mesh: &PolyMesh,
    rule: FourPoint,
    rules: &mut Rules32,
    work: &mut Scratch,
    scatter: &mut Scatter,
    out: &mut PolyMesh,
) {
    debug_assert!(mesh.quads);
    let kernel = Kernel::new(mesh, rule);
    let faces_from_edges = rules.faces() == FaceRule::FromEdgePoints;
    let v_count = mesh.positions.len();
    let e_count = mesh.edge_count as usize;
    let f_count = mesh.face_count();
    let pos = &mesh.positions[..];
    let parallel = mesh.refines_in_parallel();

    mesh.refine_topology_into(out, scatter);
    // Old vertices are kept. Serially, edge points are written by edge id
    // (in no particular order), so their part is zero-filled first.
    size_positions(&mut out.positions, v_count + e_count + f_count, parallel);
    if !parallel {
        out.positions.extend_from_slice(pos);
        out.positions
            .resize(v_count + e_count + f_count, Vec3::ZERO);
    }
    let (olds, new) = out.positions.split_at_mut(v_count);
    let (edges, faces) = new.split_at_mut(e_count);
    let (cv4, _) = mesh.corner_vertex.as_chunks::<4>();
    let (tw4, _) = mesh.twin.as_chunks::<4>();

    if parallel {
        scatter.reset(3 * e_count);
        let set = rules.set;
        let scatter = &*scatter;
        let old_points = || {
            olds.par_chunks_mut(FACE_CHUNK)
                .zip(pos.par_chunks(FACE_CHUNK))
                .for_each(|(o, p)| o.copy_from_slice(p));
        };
        let new_points = || {
            faces
                .par_chunks_mut(FACE_CHUNK)
                .zip(cv4.par_chunks(FACE_CHUNK).zip(tw4.par_chunks(FACE_CHUNK)))
                .enumerate()
                .for_each_init(
                    || (Rules32::new(set), Scratch::sparse()),
                    |(rules, work), (k, (face_points, (cs, ts)))| {
                        let mut irregular = Irregular {
                            mesh,
                            rules,
                            work,
                            started: false,
                        };
                        let first = k * FACE_CHUNK;
                        let corners = face_points.iter_mut().zip(cs.iter().zip(ts));
                        for (j, (face_point, (c, t))) in corners.enumerate() {
                            *face_point = kernel.face(first + j, c, t, &mut irregular, |id, p| {
                                scatter.set_point(id as usize, p);
                            });
                        }
                    },
                );
        };
        rayon::join(new_points, old_points);
        scatter.copy_points_to(edges);
    } else {
        let mut irregular = Irregular {
            mesh,
            rules,
            work,
            started: false,
        };
        for (f, (face_point, (c, t))) in faces.iter_mut().zip(cv4.iter().zip(tw4)).enumerate() {
            *face_point = kernel.face(f, c, t, &mut irregular, |id, point| {
                edges[id as usize] = point;
            });
        }
    }
    if faces_from_edges {
        faces_from_edge_points(mesh, rule, edges, faces, parallel);
    }
}

/// The arithmetic of one face of the step: its face point, and the edge
/// points of the edges it represents.
struct Kernel<'m> {
    pos: &'m [Vec3],
    cv: &'m [u32],
    twin: &'m [u32],
    edge_ids: &'m [[u32; 4]],
    /// The 1-D weights `a = −w`, `b = ½ + w` in f32.
    a: f32,
    b: f32,
    /// The tensor face's weights, `inner·outer`, `outer²`, `inner²`, in f32.
    ab: f32,
    aa: f32,
    bb: f32,
}

impl<'m> Kernel<'m> {
    fn new(mesh: &'m PolyMesh, rule: FourPoint) -> Kernel<'m> {
        let (a, b) = (rule.outer as f32, rule.inner as f32);
        Kernel {
            pos: &mesh.positions,
            cv: &mesh.corner_vertex,
            twin: &mesh.twin,
            edge_ids: mesh.edge.as_chunks::<4>().0,
            a,
            b,
            ab: a * b,
            aa: a * a,
            bb: b * b,
        }
    }

    /// The face point of face `f` (corners `c`, twins `t`); each edge point
    /// of an edge whose representative half-edge is in this face goes to
    /// `edge(edge id, point)`.
    ///
    /// The sums run in 16-byte `Vec3A` registers (one SIMD instruction per
    /// vector operation; lane by lane the same arithmetic as `Vec3`, so the
    /// same bits) and are stored back as `Vec3`.
    #[inline]
    fn face(
        &self,
        f: usize,
        c: &[u32; 4],
        t: &[u32; 4],
        irregular: &mut Irregular,
        mut edge: impl FnMut(u32, Vec3),
    ) -> Vec3 {
        let (cv, twin) = (self.cv, self.twin);
        let at = |i: u32| Vec3A::from(self.pos[i as usize]);
        let h0 = 4 * f as u32;
        let corner = c.map(at);
        let mut corners = Vec3A::ZERO;
        let mut sides = Vec3A::ZERO;
        let mut diagonals = Vec3A::ZERO;
        // Per corner: straight on beyond it from the next corner, and from
        // the previous corner.
        let mut from_next = [Vec3A::ZERO; 4];
        let mut from_prev = [Vec3A::ZERO; 4];
        let walks = walk_corners(twin, h0, t);
        for i in 0..4 {
            let [s_next, s_prev, diagonal] = match walks[i] {
                // The far ends of o2 and o3, and the corner opposite the
                // vertex in o2's face (two corners on: `o2 ^ 2` in a quad).
                Some((o2, o3)) => [
                    at(cv[quad_next(o2) as usize]),
                    at(cv[quad_next(o3) as usize]),
                    at(cv[(o2 ^ 2) as usize]),
                ],
                None => irregular.beyond(c[i], h0 + i as u32).map(Vec3A::from),
            };
            from_next[i] = s_next;
            from_prev[i] = s_prev;
            corners += corner[i];
            sides += s_next + s_prev;
            diagonals += diagonal;
        }
        // Edge i runs from corner i to corner j = i + 1: straight on beyond
        // corner i is `from_next[i]`, beyond corner j `from_prev[j]`. Each
        // edge is made once, at its representative half-edge.
        for i in 0..4 {
            let h = h0 + i as u32;
            if t[i] == NONE || h < t[i] {
                let j = (i + 1) & 3;
                let s = from_next[i] + from_prev[j];
                let point = self.b * (corner[i] + corner[j]) + self.a * s;
                edge(self.edge_ids[f][i], Vec3::from(point));
            }
        }
        Vec3::from(self.bb * corners + self.ab * sides + self.aa * diagonals)
    }
}

/// Kobbelt's face points ([`FourPoint::face_from_edge_points`]), once every
/// edge point is made: for each face, the 4-point rule through its two
/// pairs of opposite edges, each continued by the edge opposite it in the
/// face across (a boundary edge has none: the row is continued straight,
/// `E_−1 = 2E_0 − E_1`, as the boundary rules extrapolate vertices).
fn faces_from_edge_points(
    mesh: &PolyMesh,
    rule: FourPoint,
    edges: &[Vec3],
    faces: &mut [Vec3],
    parallel: bool,
) {
    let w = rule.face_from_edge_points().map(|w| w as f32);
    let edge_of = |h: u32| Vec3A::from(edges[mesh.edge[h as usize] as usize]);
    // The edge point beyond half-edge h's edge, away from its own face.
    let beyond = |h: u32, near: Vec3A, far: Vec3A| {
        let t = mesh.twin[h as usize];
        if t == NONE {
            2.0 * near - far
        } else {
            edge_of(quad_next(quad_next(t)))
        }
    };
    // The face's edge h and the one opposite it, each continued beyond.
    let line = |h: u32| {
        let o = quad_next(quad_next(h));
        let (e0, e1) = (edge_of(h), edge_of(o));
        [beyond(h, e0, e1), e0, e1, beyond(o, e1, e0)]
    };
    let face_point = |f: usize| {
        let h0 = 4 * f as u32;
        let (rows, columns) = (line(h0), line(h0 + 1));
        let mut point = Vec3A::ZERO;
        for ((w, row), column) in w.iter().zip(rows).zip(columns) {
            point += *w * (row + column);
        }
        Vec3::from(point)
    };
    if parallel {
        faces
            .par_iter_mut()
            .enumerate()
            .with_min_len(FACE_CHUNK)
            .for_each(|(f, p)| *p = face_point(f));
    } else {
        for (f, p) in faces.iter_mut().enumerate() {
            *p = face_point(f);
        }
    }
}
