//! The step's rules evaluated symbolically: each new point as weights over
//! the old vertices of a mesh, in `f64`.
//!
//! The rules are those of [`weights`](super::weights) and the
//! [`RuleSet`](super::RuleSet) — the same the fast step uses — written
//! here once more only as the bookkeeping of which old vertex gets which
//! weight: old vertices kept (interpolating) or moved by Catmull–Clark's
//! vertex rule; edge points `b(u + w) + a(s_u + s_w)` with the point
//! straight on beyond each end; face points the tensor product with the
//! points beyond each corner, or (Kobbelt's face rule) the 4-point rule on
//! the edge points. The points beyond a vertex are the real vertices at
//! valence 4 and the rule set's stencils elsewhere.
//!
//! It serves the local subdivision matrix of the stencil analysis and the
//! effective-weights table of the stencil editor. It needs every vertex
//! whose ring a rule reads to be interior (the analysis's neighbourhoods
//! are made one ring larger than the rows it asks for); boundary rules are
//! the fast step's alone. Tests hold the fast step to these weights by
//! linearity.

// Indexing review (the crate denies `clippy::indexing_slicing`): rows are
// as long as the mesh has vertices (checked in `Evaluator::row_len`), and
// every index is a vertex of a ring of that mesh, or a ring position taken
// modulo the ring's length.
#![allow(clippy::indexing_slicing)]

use std::collections::BTreeMap;

use super::rules::VertexRule;
use super::rules::{Stencil, ValenceRule};
use super::topology::{PolyMesh, Ring};
use super::weights::{CATMULL_CLARK_EDGE, FaceRule, FourPoint};
use super::{Params, Scheme};

/// Why a point could not be evaluated on the mesh given.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PatchError {
    /// A rule needs the ring of a vertex on the mesh's boundary.
    #[error("vertex {0} is not an interior vertex of the patch")]
    NotInterior(usize),
    /// Two vertices that should share an edge do not.
    #[error("vertex {neighbour} is not a neighbour of vertex {vertex}")]
    NotNeighbour {
        /// The vertex whose ring was searched.
        vertex: usize,
        /// The vertex not found in it.
        neighbour: usize,
    },
    /// A face's corners are not in the order of its first corner's ring.
    #[error("the face {face:?} does not turn like the ring of its corner {corner}")]
    Orientation {
        /// The face's corners.
        face: [usize; 4],
        /// The corner whose ring disagrees.
        corner: usize,
    },
    /// A row is shorter than the mesh has vertices.
    #[error("a row of {len} weights for a mesh of {vertices} vertices")]
    RowLength {
        /// The row's length.
        len: usize,
        /// The mesh's vertices.
        vertices: usize,
    },
}

/// The rules of one [`Params`] over one mesh.
pub(crate) struct Evaluator {
    rings: Vec<Ring>,
    scheme: Scheme,
    rule: FourPoint,
    faces: FaceRule,
    rules: BTreeMap<usize, ValenceRule>,
    vertex_rules: BTreeMap<usize, VertexRule>,
}

impl Evaluator {
    pub(crate) fn new(poly: &PolyMesh, params: &Params) -> Evaluator {
        let rings: Vec<Ring> = (0..poly.vertex_count()).map(|v| poly.ring(v)).collect();
        let mut rules = BTreeMap::new();
        for ring in &rings {
            let v = ring.q.len();
            if !ring.boundary && v != 4 {
                rules.entry(v).or_insert_with(|| params.rules.rule(v));
            }
        }
        Evaluator {
            rings,
            scheme: params.scheme,
            rule: params.four_point(),
            faces: params.rules.faces,
            rules,
            vertex_rules: params.rules.vertex_rules.clone(),
        }
    }

    /// Checks that `row` has one weight per vertex.
    fn row_len(&self, row: &[f64]) -> Result<(), PatchError> {
        if row.len() < self.rings.len() {
            return Err(PatchError::RowLength {
                len: row.len(),
                vertices: self.rings.len(),
            });
        }
        Ok(())
    }

    /// The ring of an interior vertex.
    fn interior(&self, u: usize) -> Result<&Ring, PatchError> {
        match self.rings.get(u) {
            Some(ring) if !ring.boundary && ring.r.len() == ring.q.len() => Ok(ring),
            _ => Err(PatchError::NotInterior(u)),
        }
    }

    /// Position of `w` among `u`'s edge neighbours.
    fn position(&self, u: usize, w: usize) -> Result<usize, PatchError> {
        self.interior(u)?
            .q
            .iter()
            .position(|&x| x as usize == w)
            .ok_or(PatchError::NotNeighbour {
                vertex: u,
                neighbour: w,
            })
    }

    /// The rule at valence `v` (every interior valence of the mesh has one:
    /// [`Evaluator::new`] took them all).
    #[allow(
        clippy::expect_used,
        reason = "`new` takes the rule of every interior valence other than 4, \
                  and only interior rings of those valences ask for one"
    )]
    fn rule(&self, v: usize) -> &ValenceRule {
        self.rules
            .get(&v)
            .expect("a rule for every interior valence of the mesh")
    }

    /// Old vertex `u` in the new mesh, `scale` times, added to `row`.
    pub(crate) fn vertex(&self, row: &mut [f64], scale: f64, u: usize) -> Result<(), PatchError> {
        self.row_len(row)?;
        match self.scheme {
            Scheme::Interpolating => {
                row[u] += scale;
                Ok(())
            }
            Scheme::CatmullClark => {
                let ring = self.interior(u)?;
                let v = ring.q.len();
                let VertexRule {
                    centre,
                    neighbour,
                    face,
                } = self
                    .vertex_rules
                    .get(&v)
                    .copied()
                    .unwrap_or_else(|| VertexRule::standard(v));
                row[u] += scale * centre;
                for k in 0..v {
                    row[ring.q[k] as usize] += scale * neighbour;
                    add_centroid(row, scale * face, ring_face(u, ring, k));
                }
                Ok(())
            }
        }
    }

    /// The edge point of `u w`, `scale` times, added to `row`.
    pub(crate) fn edge(
        &self,
        row: &mut [f64],
        scale: f64,
        u: usize,
        w: usize,
    ) -> Result<(), PatchError> {
        self.row_len(row)?;
        match self.scheme {
            Scheme::Interpolating => {
                // b(u + w) + a(beyond u from w + beyond w from u).
                let FourPoint { outer, inner } = self.rule;
                row[u] += scale * inner;
                row[w] += scale * inner;
                self.add_straight(row, scale * outer, u, self.position(u, w)?)?;
                self.add_straight(row, scale * outer, w, self.position(w, u)?)
            }
            Scheme::CatmullClark => {
                // (u + w + F_1 + F_2)/4 with the two faces at the edge.
                let ring = self.interior(u)?;
                let v = ring.q.len();
                let k = self.position(u, w)?;
                let e = scale * CATMULL_CLARK_EDGE;
                row[u] += e;
                row[w] += e;
                add_centroid(row, e, ring_face(u, ring, k));
                add_centroid(row, e, ring_face(u, ring, (k + v - 1) % v));
                Ok(())
            }
        }
    }

    /// The face point of the quad `corners` (counter-clockwise), `scale`
    /// times, added to `row`.
    pub(crate) fn face(
        &self,
        row: &mut [f64],
        scale: f64,
        corners: [usize; 4],
    ) -> Result<(), PatchError> {
        self.row_len(row)?;
        match (self.scheme, self.faces) {
            (Scheme::CatmullClark, _) => {
                add_centroid(row, scale, corners);
                Ok(())
            }
            (Scheme::Interpolating, FaceRule::TensorProduct) => {
                self.tensor_face(row, scale, corners)
            }
            (Scheme::Interpolating, FaceRule::FromEdgePoints) => {
                self.face_from_edges(row, scale, corners)
            }
        }
    }

    fn tensor_face(
        &self,
        row: &mut [f64],
        scale: f64,
        corners: [usize; 4],
    ) -> Result<(), PatchError> {
        let t = self.rule.face();
        for c in 0..4 {
            let u = corners[c];
            let ring = self.interior(u)?;
            let v = ring.q.len();
            // Face k of u is (u, q_k, r_k, q_{k+1}) = this face from corner c.
            let k = self.position(u, corners[(c + 1) % 4])?;
            if ring.q[(k + 1) % v] as usize != corners[(c + 3) % 4] {
                return Err(PatchError::Orientation {
                    face: corners,
                    corner: u,
                });
            }
            row[u] += scale * t.corner;
            // Beyond u coming from the next corner and from the previous one,
            // and diagonally beyond u opposite the face.
            self.add_straight(row, scale * t.side, u, k)?;
            self.add_straight(row, scale * t.side, u, (k + 1) % v)?;
            self.add_diagonal(row, scale * t.diagonal, u, k)?;
        }
        Ok(())
    }

    /// Kobbelt's face rule ([`FourPoint::face_from_edge_points`]).
    fn face_from_edges(
        &self,
        row: &mut [f64],
        scale: f64,
        corners: [usize; 4],
    ) -> Result<(), PatchError> {
        let half = self.rule.face_from_edge_points();
        let [c0, c1, c2, c3] = corners;
        // Rows: the edges c0 c1 and c3 c2; columns: c1 c2 and c0 c3. Each
        // line: the edge beyond the first, the two, the edge beyond the second.
        let lines = [
            [
                self.across(c0, c1, c3)?,
                (c0, c1),
                (c3, c2),
                self.across(c3, c2, c0)?,
            ],
            [
                self.across(c1, c2, c0)?,
                (c1, c2),
                (c0, c3),
                self.across(c0, c3, c1)?,
            ],
        ];
        for line in lines {
            for (&w, (u, x)) in half.iter().zip(line) {
                self.edge(row, scale * w, u, x)?;
            }
        }
        Ok(())
    }

    /// The edge opposite `u w` in the face across it from the face that
    /// holds `u`, `w` and `other` (`u`'s other neighbour in that face).
    fn across(&self, u: usize, w: usize, other: usize) -> Result<(usize, usize), PatchError> {
        let ring = self.interior(u)?;
        let v = ring.q.len();
        let k = self.position(u, w)?;
        let at = |i: usize| (ring.q[i % v] as usize, ring.r[i % v] as usize);
        // Faces k = (u, q_k, r_k, q_{k+1}) and k − 1 = (u, q_{k−1}, r_{k−1}, q_k)
        // hold the edge u q_k.
        if ring.q[(k + 1) % v] as usize == other {
            // This is face k; across is face k − 1, whose edge opposite u q_k
            // is q_{k−1} r_{k−1}.
            Ok(at(k + v - 1))
        } else if ring.q[(k + v - 1) % v] as usize == other {
            // This is face k − 1; across is face k: q_{k+1} r_k.
            Ok((ring.q[(k + 1) % v] as usize, ring.r[k] as usize))
        } else {
            Err(PatchError::NotNeighbour {
                vertex: u,
                neighbour: other,
            })
        }
    }

    /// The point straight on beyond `u`, opposite its neighbour `q_k`.
    fn add_straight(
        &self,
        row: &mut [f64],
        scale: f64,
        u: usize,
        k: usize,
    ) -> Result<(), PatchError> {
        self.add_beyond(row, scale, u, k, false)
    }

    /// The point diagonally beyond `u`, opposite its face `k`.
    fn add_diagonal(
        &self,
        row: &mut [f64],
        scale: f64,
        u: usize,
        k: usize,
    ) -> Result<(), PatchError> {
        self.add_beyond(row, scale, u, k, true)
    }

    /// The real vertex two steps round a regular `u` (`q_{k+2}`, or
    /// `r_{k+2}` for the diagonal), or the rule's stencil counted from `k`.
    fn add_beyond(
        &self,
        row: &mut [f64],
        scale: f64,
        u: usize,
        k: usize,
        diagonal: bool,
    ) -> Result<(), PatchError> {
        let ring = self.interior(u)?;
        if ring.q.len() == 4 {
            let far = if diagonal { &ring.r } else { &ring.q };
            row[far[(k + 2) % 4] as usize] += scale;
            return Ok(());
        }
        let rule = self.rule(ring.q.len());
        let stencil = if diagonal {
            &rule.diagonal
        } else {
            &rule.straight
        };
        add_stencil(row, scale, stencil, u, ring, k);
        Ok(())
    }
}

/// Face `k` of `u`'s ring: `(u, q_k, r_k, q_{k+1})`.
fn ring_face(u: usize, ring: &Ring, k: usize) -> [usize; 4] {
    let v = ring.q.len();
    [
        u,
        ring.q[k] as usize,
        ring.r[k] as usize,
        ring.q[(k + 1) % v] as usize,
    ]
}

fn add_centroid(row: &mut [f64], scale: f64, corners: [usize; 4]) {
    for c in corners {
        row[c] += 0.25 * scale;
    }
}

/// A rule's stencil counted from neighbour `k` of `u`, as the step applies
/// it: its weight on `q_i` goes to `q_{k+i}`.
fn add_stencil(row: &mut [f64], scale: f64, st: &Stencil, u: usize, ring: &Ring, k: usize) {
    let v = ring.q.len();
    row[u] += scale * st.centre;
    for (i, (wq, wr)) in st.q.iter().zip(&st.r).enumerate() {
        let j = (k + i) % v;
        row[ring.q[j] as usize] += scale * wq;
        row[ring.r[j] as usize] += scale * wr;
    }
}
