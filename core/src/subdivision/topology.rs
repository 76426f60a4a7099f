//! The polygon mesh with adjacency that subdivision works on.
//!
//! Half-edges are the face corners, numbered face by face: half-edge `h` starts
//! at the vertex of corner `h` and runs to the next corner of the same face.
//! Each half-edge knows its twin (the same edge walked the other way in the
//! neighbouring face, or none on a boundary) and the id of its undirected edge.
//!
//! A [`PolyMesh`] is only made by [`PolyMesh::from_mesh`], which checks that the
//! mesh is a surface subdivision can work on (see [`TopologyError`]), or by a
//! subdivision step, which derives the refined connectivity directly from the
//! coarse one (no hashing after level 0).
//!
//! Around a vertex `p` the ring is walked counter-clockwise (seen from the
//! front): outgoing half-edge `h_k` runs from `p` to `q_k`; face `k` is
//! `(p, q_k, r_k, q_{k+1})` for quads, and `h_{k+1}` is the twin of the
//! half-edge that ends face `k`'s turn at `p`. On a boundary the walk starts at
//! the outgoing boundary half-edge, so `q_0` and `q_m` are the two boundary
//! neighbours.

// Indices in this module are produced by the builder and the refinement step
// and are in range by construction (checked by `PolyMesh::from_mesh` and by
// the tests of every step); the hot loops index directly.
#![allow(clippy::indexing_slicing)]

use std::collections::BTreeMap;

use glam::Vec3;
use rayon::prelude::*;

use crate::mesh::{Mesh, MeshError};
use crate::parallel::{self, Scatter};

/// Faces of a mesh from which a step's passes run on every thread (below,
/// splitting the work costs more than it saves).
pub(crate) const PARALLEL_FACES: usize = 8192;

/// Marks "no half-edge" (a boundary twin).
pub(crate) const NONE: u32 = u32::MAX;

/// Why a mesh cannot be subdivided. Messages name the problem and where it is.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TopologyError {
    /// A face uses the same vertex twice, or has no area.
    #[error("face {face} is degenerate: {reason}")]
    DegenerateFace {
        /// The face.
        face: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// More than two faces share one edge.
    #[error(
        "the edge between vertices {a} and {b} is shared by {count} faces (faces {faces:?}); \
         an edge of a surface belongs to at most 2"
    )]
    NonManifoldEdge {
        /// One end.
        a: u32,
        /// The other end.
        b: u32,
        /// How many faces use it.
        count: usize,
        /// The first few of them.
        faces: Vec<usize>,
    },
    /// Two neighbouring faces run around their shared edge the same way, so
    /// one of them faces backwards.
    #[error(
        "faces {first} and {second} have inconsistent orientation: both run from vertex {a} \
         to vertex {b} along their shared edge, so one of them is flipped"
    )]
    InconsistentOrientation {
        /// One face.
        first: usize,
        /// The other face.
        second: usize,
        /// Start of the shared edge as both faces walk it.
        a: u32,
        /// End of the shared edge.
        b: u32,
    },
    /// The faces around a vertex form more than one fan (e.g. two cones
    /// touching at their tips).
    #[error(
        "vertex {vertex} is non-manifold: its {faces} faces form {fans} separate fans that \
         only touch at this vertex"
    )]
    NonManifoldVertex {
        /// The vertex.
        vertex: u32,
        /// Faces around it.
        faces: usize,
        /// Separate fans they form (at least 2).
        fans: usize,
    },
    /// A vertex that no face uses.
    #[error("vertex {vertex} is isolated: no face uses it")]
    IsolatedVertex {
        /// The vertex.
        vertex: u32,
    },
}

/// A polygon mesh with half-edge adjacency. See the module documentation for
/// the numbering.
#[derive(Clone, Debug)]
pub struct PolyMesh {
    pub(crate) positions: Vec<Vec3>,
    /// Face `f`'s corners are `face_start[f] .. face_start[f + 1]`
    /// (length `F + 1`); empty when every face is a quad (then face `f` is
    /// `4f .. 4f + 4`: a refined mesh does not store what it implies).
    pub(crate) face_start: Vec<u32>,
    /// Vertex at the start of each half-edge (the face corners, flattened).
    pub(crate) corner_vertex: Vec<u32>,
    /// Face of each half-edge; empty when every face is a quad (then the face
    /// of `h` is `h / 4`).
    pub(crate) corner_face: Vec<u32>,
    /// Twin half-edge or [`NONE`].
    pub(crate) twin: Vec<u32>,
    /// Undirected edge id of each half-edge (`0 .. edge_count`).
    pub(crate) edge: Vec<u32>,
    pub(crate) edge_count: u32,
    /// One outgoing half-edge per vertex: the outgoing boundary half-edge
    /// for boundary vertices.
    pub(crate) vertex_start: Vec<u32>,
    /// Every face is a quad.
    pub(crate) quads: bool,
}

impl PolyMesh {
    /// Builds the adjacency of `mesh` and checks it, reporting the first
    /// problem in this order: degenerate faces, non-manifold edges,
    /// inconsistent orientation, isolated vertices, non-manifold vertices.
    pub fn from_mesh(mesh: &Mesh) -> Result<PolyMesh, TopologyError> {
        let positions = mesh.positions().to_vec();
        let mut face_start = Vec::with_capacity(mesh.face_count() + 1);
        let mut corner_vertex = Vec::with_capacity(mesh.corner_count());
        face_start.push(0u32);
        for (f, face) in mesh.faces().enumerate() {
            check_face(f, face, &positions)?;
            corner_vertex.extend_from_slice(face);
            face_start.push(corner_vertex.len() as u32);
        }
        let quads = mesh.faces().all(|f| f.len() == 4);
        let corner_face = if quads {
            Vec::new()
        } else {
            let mut cf = Vec::with_capacity(corner_vertex.len());
            for f in 0..mesh.face_count() {
                let n = face_start[f + 1] - face_start[f];
                cf.extend(std::iter::repeat_n(f as u32, n as usize));
            }
            cf
        };
        if quads {
            // Implied by the numbering (see the field), so not kept.
            face_start = Vec::new();
        }
        let mut pm = PolyMesh {
            positions,
            face_start,
            corner_vertex,
            corner_face,
            twin: Vec::new(),
            edge: Vec::new(),
            edge_count: 0,
            vertex_start: Vec::new(),
            quads,
        };
        pm.link_twins()?;
        pm.find_vertex_starts()?;
        pm.check_fans()?;
        Ok(pm)
    }

    /// Sorts the half-edges by undirected edge and pairs them up.
    fn link_twins(&mut self) -> Result<(), TopologyError> {
        let n = self.corner_vertex.len();
        let mut keys: Vec<(u64, u32)> = (0..n as u32)
            .map(|h| {
                let (a, b) = (self.origin(h), self.dest(h));
                ((u64::from(a.min(b)) << 32) | u64::from(a.max(b)), h)
            })
            .collect();
        keys.sort_unstable();
        self.twin = vec![NONE; n];
        self.edge = vec![NONE; n];
        let mut edge_id = 0u32;
        let mut orientation_problem = None;
        for group in keys.chunk_by(|x, y| x.0 == y.0) {
            match *group {
                [(_, h)] => self.edge[h as usize] = edge_id,
                [(_, h), (_, t)] => {
                    if self.origin(h) == self.origin(t) {
                        orientation_problem.get_or_insert(TopologyError::InconsistentOrientation {
                            first: self.face_of(h) as usize,
                            second: self.face_of(t) as usize,
                            a: self.origin(h),
                            b: self.dest(h),
                        });
                    }
                    self.twin[h as usize] = t;
                    self.twin[t as usize] = h;
                    self.edge[h as usize] = edge_id;
                    self.edge[t as usize] = edge_id;
                }
                _ => {
                    let &(key, _) = &group[0];
                    return Err(TopologyError::NonManifoldEdge {
                        a: (key >> 32) as u32,
                        b: key as u32,
                        count: group.len(),
                        faces: group
                            .iter()
                            .take(6)
                            .map(|&(_, h)| self.face_of(h) as usize)
                            .collect(),
                    });
                }
            }
            edge_id += 1;
        }
        self.edge_count = edge_id;
        orientation_problem.map_or(Ok(()), Err)
    }

    fn find_vertex_starts(&mut self) -> Result<(), TopologyError> {
        let mut start = vec![NONE; self.positions.len()];
        for h in 0..self.corner_vertex.len() as u32 {
            let p = self.origin(h) as usize;
            if start[p] == NONE || self.twin[h as usize] == NONE {
                start[p] = h;
            }
        }
        if let Some(v) = start.iter().position(|&s| s == NONE) {
            return Err(TopologyError::IsolatedVertex { vertex: v as u32 });
        }
        self.vertex_start = start;
        Ok(())
    }

    /// Every outgoing half-edge of a vertex must be reached by one walk around it.
    fn check_fans(&self) -> Result<(), TopologyError> {
        let mut outgoing = vec![0u32; self.positions.len()];
        for &v in &self.corner_vertex {
            outgoing[v as usize] += 1;
        }
        let mut seen = vec![false; self.corner_vertex.len()];
        for (v, &count) in outgoing.iter().enumerate() {
            let reached = self.walk_count(v as u32);
            if reached < count {
                // Count the fans for the message.
                let mut fans = 0;
                for h in 0..self.corner_vertex.len() as u32 {
                    if self.origin(h) as usize == v && !seen[h as usize] {
                        fans += 1;
                        let mut g = h;
                        // Walk back to the fan's start, then mark it all.
                        for _ in 0..count {
                            let back = self.twin[g as usize];
                            if back == NONE {
                                break;
                            }
                            let b = self.next(back);
                            if b == h {
                                break;
                            }
                            g = b;
                        }
                        for _ in 0..count {
                            seen[g as usize] = true;
                            let t = self.twin[self.prev(g) as usize];
                            if t == NONE || seen[t as usize] {
                                break;
                            }
                            g = t;
                        }
                    }
                }
                return Err(TopologyError::NonManifoldVertex {
                    vertex: v as u32,
                    faces: count as usize,
                    fans: fans.max(2),
                });
            }
        }
        Ok(())
    }

    /// Outgoing half-edges reached walking around `v` from its start.
    fn walk_count(&self, v: u32) -> u32 {
        let s = self.vertex_start[v as usize];
        let mut h = s;
        let mut n = 0;
        loop {
            n += 1;
            let t = self.twin[self.prev(h) as usize];
            if t == NONE || t == s || n > self.corner_vertex.len() as u32 {
                return n;
            }
            h = t;
        }
    }

    /// Vertex positions.
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of faces.
    pub fn face_count(&self) -> usize {
        if self.quads {
            self.corner_vertex.len() / 4
        } else {
            self.face_start.len() - 1
        }
    }

    /// Number of undirected edges.
    pub fn edge_count(&self) -> usize {
        self.edge_count as usize
    }

    /// Number of half-edges (face corners).
    pub fn half_edge_count(&self) -> usize {
        self.corner_vertex.len()
    }

    /// Edges with a face on one side only.
    pub fn boundary_edge_count(&self) -> usize {
        self.twin.iter().filter(|&&t| t == NONE).count()
    }

    /// True when every face is a quad.
    pub fn is_all_quads(&self) -> bool {
        self.quads
    }

    /// The corners of face `f`.
    pub fn face(&self, f: usize) -> &[u32] {
        let (a, b) = self.face_range(f);
        &self.corner_vertex[a as usize..b as usize]
    }

    /// The half-edges of face `f`, `start .. end`.
    #[inline]
    pub(crate) fn face_range(&self, f: usize) -> (u32, u32) {
        if self.quads {
            (4 * f as u32, 4 * f as u32 + 4)
        } else {
            (self.face_start[f], self.face_start[f + 1])
        }
    }

    /// Whether vertex `v` lies on a boundary.
    pub fn is_boundary_vertex(&self, v: usize) -> bool {
        self.twin[self.vertex_start[v] as usize] == NONE
    }

    /// Number of edges at vertex `v`.
    pub fn valence(&self, v: usize) -> usize {
        let faces = self.walk_count(v as u32) as usize;
        faces + usize::from(self.is_boundary_vertex(v))
    }

    /// Interior vertices whose valence is not 4, counted by valence.
    pub fn extraordinary_histogram(&self) -> BTreeMap<usize, usize> {
        let mut hist = BTreeMap::new();
        for v in 0..self.vertex_count() {
            if !self.is_boundary_vertex(v) {
                let n = self.valence(v);
                if n != 4 {
                    *hist.entry(n).or_insert(0) += 1;
                }
            }
        }
        hist
    }

    /// The interior extraordinary vertices (valence ≠ 4) with their valence.
    pub fn extraordinary_vertices(&self) -> Vec<(u32, usize)> {
        (0..self.vertex_count())
            .filter(|&v| !self.is_boundary_vertex(v))
            .map(|v| (v as u32, self.valence(v)))
            .filter(|&(_, n)| n != 4)
            .collect()
    }

    /// The edges as vertex pairs, each once (the control net).
    pub fn edge_segments(&self) -> Vec<[u32; 2]> {
        (0..self.corner_vertex.len() as u32)
            .filter(|&h| {
                let t = self.twin[h as usize];
                t == NONE || h < t
            })
            .map(|h| [self.origin(h), self.dest(h)])
            .collect()
    }

    /// The ring of vertex `v` (counter-clockwise): its edge neighbours `q_k`
    /// and, for quads, the vertex opposite `v` in face `k` (`r_k`).
    /// On a boundary there is one more neighbour than faces.
    pub fn ring(&self, v: usize) -> Ring {
        let mut ring = Ring::default();
        self.ring_into(v as u32, &mut ring);
        ring
    }

    pub(crate) fn ring_into(&self, v: u32, ring: &mut Ring) {
        ring.q.clear();
        ring.r.clear();
        ring.out.clear();
        let s = self.vertex_start[v as usize];
        let mut h = s;
        loop {
            ring.out.push(h);
            let n = self.next(h);
            ring.q.push(self.corner_vertex[n as usize]);
            ring.r.push(self.corner_vertex[self.next(n) as usize]);
            let p = self.prev(h);
            let t = self.twin[p as usize];
            if t == NONE {
                ring.boundary = true;
                ring.q.push(self.corner_vertex[p as usize]);
                return;
            }
            if t == s || ring.out.len() > self.corner_vertex.len() {
                ring.boundary = false;
                return;
            }
            h = t;
        }
    }

    /// Converts back to a plain [`Mesh`].
    pub fn to_mesh(&self) -> Result<Mesh, MeshError> {
        let sizes: Vec<u32> = if self.quads {
            vec![4; self.face_count()]
        } else {
            self.face_start.windows(2).map(|w| w[1] - w[0]).collect()
        };
        Mesh::from_flat(self.positions.clone(), &sizes, self.corner_vertex.clone())
    }

    #[inline]
    pub(crate) fn origin(&self, h: u32) -> u32 {
        self.corner_vertex[h as usize]
    }

    #[inline]
    pub(crate) fn dest(&self, h: u32) -> u32 {
        self.corner_vertex[self.next(h) as usize]
    }

    #[inline]
    pub(crate) fn face_of(&self, h: u32) -> u32 {
        if self.quads {
            h >> 2
        } else {
            self.corner_face[h as usize]
        }
    }

    #[inline]
    pub(crate) fn next(&self, h: u32) -> u32 {
        if self.quads {
            quad_next(h)
        } else {
            self.poly_next(h)
        }
    }

    #[inline]
    pub(crate) fn prev(&self, h: u32) -> u32 {
        if self.quads {
            quad_prev(h)
        } else {
            self.poly_prev(h)
        }
    }

    /// [`PolyMesh::next`] for a mesh with faces of any size.
    #[inline]
    fn poly_next(&self, h: u32) -> u32 {
        let f = self.corner_face[h as usize] as usize;
        if h + 1 == self.face_start[f + 1] {
            self.face_start[f]
        } else {
            h + 1
        }
    }

    /// [`PolyMesh::prev`] for a mesh with faces of any size.
    #[inline]
    fn poly_prev(&self, h: u32) -> u32 {
        let f = self.corner_face[h as usize] as usize;
        if h == self.face_start[f] {
            self.face_start[f + 1] - 1
        } else {
            h - 1
        }
    }

    /// A mesh with nothing in it: the buffers a refinement fills.
    pub(crate) fn empty() -> PolyMesh {
        PolyMesh {
            positions: Vec::new(),
            face_start: Vec::new(),
            corner_vertex: Vec::new(),
            corner_face: Vec::new(),
            twin: Vec::new(),
            edge: Vec::new(),
            edge_count: 0,
            vertex_start: Vec::new(),
            quads: true,
        }
    }

    /// Derives the connectivity of one refinement step into `out`, whose
    /// arrays are cleared and refilled (their capacity is kept). Every face
    /// of `n` corners becomes `n` quads: corner, edge point, face point,
    /// edge point. Vertices of the result: the old ones, then one per edge
    /// (by edge id), then one per face. `out`'s positions are left as they
    /// were, for the scheme to size with [`size_positions`] and fill in.
    ///
    /// An all-quad mesh of at least [`PARALLEL_FACES`] faces is refined on
    /// every thread of the pool, with `scatter` as work space (the same
    /// arrays as the serial passes make).
    pub(crate) fn refine_topology_into(&self, out: &mut PolyMesh, scatter: &mut Scatter) {
        let v = self.positions.len() as u32;
        let e = self.edge_count;
        let n = self.corner_vertex.len();
        let face_count = self.face_count() as u32;
        let child_vertices = (v + e + face_count) as usize;
        let parallel = self.refines_in_parallel();
        if parallel {
            scatter.reset(e as usize);
            self.refine_quads_parallel(out, scatter);
        } else {
            for array in [&mut out.corner_vertex, &mut out.twin, &mut out.edge] {
                array.clear();
                array.reserve(4 * n);
            }
            if self.quads {
                self.refine_quads(out);
            } else {
                self.refine_polygons(out);
            }
        }
        // Vertex starts: the old vertices keep their corner (its first
        // child), an edge vertex starts at the child of its representative
        // half-edge that runs inwards (from the boundary on a boundary), a
        // face vertex at the child of the face's first corner.
        // (The parallel pass stored the edge vertices' starts in `scatter`.)
        let vertex_start = &mut out.vertex_start;
        if parallel {
            vertex_start.resize(child_vertices, 0);
            let (olds, rest) = vertex_start.split_at_mut(v as usize);
            let (edges, faces) = rest.split_at_mut(e as usize);
            let old_starts = || {
                olds.par_iter_mut()
                    .zip(&self.vertex_start)
                    .with_min_len(1 << 14)
                    .for_each(|(o, &s)| *o = 4 * s);
            };
            let face_starts = || {
                faces
                    .par_iter_mut()
                    .enumerate()
                    .with_min_len(1 << 14)
                    .for_each(|(f, o)| *o = 16 * f as u32 + 2);
            };
            rayon::join(old_starts, || {
                rayon::join(|| scatter.copy_to(edges), face_starts)
            });
        } else {
            // Only the edge part is written out of order, so only it is
            // zero-filled.
            vertex_start.clear();
            vertex_start.reserve(child_vertices);
            vertex_start.extend(self.vertex_start.iter().map(|&s| 4 * s));
            vertex_start.resize((v + e) as usize, 0);
            let edges = &mut vertex_start[v as usize..];
            for (h, (&t, &eh)) in self.twin.iter().zip(&self.edge).enumerate() {
                if let Some(start) = self.edge_start(h as u32, t) {
                    edges[eh as usize] = start;
                }
            }
            vertex_start.extend((0..face_count as usize).map(|f| 4 * self.face_range(f).0 + 2));
        }
        out.face_start.clear();
        out.corner_face.clear();
        out.edge_count = 2 * e + n as u32;
        out.quads = true;
    }

    /// The child corner, twin and edge arrays of an all-quad mesh, appended
    /// to `out`'s (empty) arrays.
    ///
    /// Parent face `f` (half-edges `4f + i`) becomes 16 child half-edges,
    /// so each array is extended face by face with `[u32; 16]` blocks from
    /// an exact-size iterator (written in place, no per-element capacity
    /// checks, no zero-fill). Each array is its own pass, reading only the
    /// parent arrays it needs.
    fn refine_quads(&self, out: &mut PolyMesh) {
        let (cv4, _) = self.corner_vertex.as_chunks::<4>();
        let (tw4, _) = self.twin.as_chunks::<4>();
        let (ed4, _) = self.edge.as_chunks::<4>();
        out.corner_vertex.extend(
            cv4.iter()
                .zip(ed4)
                .enumerate()
                .flat_map(|(f, (c, ed))| self.corner_block(f, c, ed)),
        );
        out.twin
            .extend(tw4.iter().enumerate().flat_map(|(f, t)| twin_block(f, t)));
        out.edge.extend(
            tw4.iter()
                .zip(ed4)
                .enumerate()
                .flat_map(|(f, (t, ed))| self.edge_block(f, t, ed)),
        );
    }

    /// [`PolyMesh::refine_quads`] on every thread, the three arrays in one
    /// pass that also stores each edge vertex's start (see
    /// [`PolyMesh::edge_start`]) in `edge_starts`: the same blocks, written
    /// into arrays sized first (kept at their length when a step of the
    /// same mesh filled them before, so nothing is zero-filled then).
    fn refine_quads_parallel(&self, out: &mut PolyMesh, edge_starts: &Scatter) {
        let half_edges = 4 * self.corner_vertex.len();
        let (cv4, _) = self.corner_vertex.as_chunks::<4>();
        let (tw4, _) = self.twin.as_chunks::<4>();
        let (ed4, _) = self.edge.as_chunks::<4>();
        let corners = sized(&mut out.corner_vertex, half_edges);
        let twins = sized(&mut out.twin, half_edges);
        let edges = sized(&mut out.edge, half_edges);
        (corners, twins, edges, cv4, tw4, ed4)
            .into_par_iter()
            .enumerate()
            .with_min_len(1 << 12)
            .for_each(|(f, (corners, twins, edges, c, t, ed))| {
                *corners = self.corner_block(f, c, ed);
                *twins = twin_block(f, t);
                *edges = self.edge_block(f, t, ed);
                for i in 0..4 {
                    if let Some(start) = self.edge_start(4 * f as u32 + i as u32, t[i]) {
                        edge_starts.set(ed[i] as usize, start);
                    }
                }
            });
    }

    /// Whether a step of this mesh runs on every thread of the pool: an
    /// all-quad mesh of at least [`PARALLEL_FACES`] faces, and more than one
    /// thread. The connectivity and the schemes' points decide alike.
    pub(crate) fn refines_in_parallel(&self) -> bool {
        self.quads && parallel::worth_it(self.face_count(), PARALLEL_FACES)
    }

    /// The start of the child vertex of half-edge `h`'s edge (`t` its
    /// twin), given at the edge's representative half-edge: the child of
    /// `h` that runs inwards (from the boundary on a boundary).
    #[inline]
    fn edge_start(&self, h: u32, t: u32) -> Option<u32> {
        if t == NONE {
            Some(4 * self.next(h) + 3)
        } else {
            (h < t).then_some(4 * h + 1)
        }
    }

    /// The child corners' vertices of quad `f` (corners `c`, edges `ed`).
    #[inline]
    fn corner_block(&self, f: usize, c: &[u32; 4], ed: &[u32; 4]) -> [u32; 16] {
        let v = self.positions.len() as u32;
        let face_vertex = v + self.edge_count + f as u32;
        flat16(std::array::from_fn(|i| {
            [c[i], v + ed[i], face_vertex, v + ed[prev_corner(i)]]
        }))
    }

    /// The child half-edges' edge ids of quad `f` (twins `t`, edges `ed`).
    #[inline]
    fn edge_block(&self, f: usize, t: &[u32; 4], ed: &[u32; 4]) -> [u32; 16] {
        let e = self.edge_count;
        let h0 = 4 * f as u32;
        flat16(std::array::from_fn(|i| {
            let p = prev_corner(i);
            let (h, pv) = (h0 + i as u32, h0 + p as u32);
            // The half of edge `ed[i]` at h's origin: 2e for the
            // representative half-edge (the lower index, or the only one),
            // 2e + 1 otherwise. NONE is u32::MAX, so `t < h` is false on a
            // boundary.
            [
                2 * ed[i] + u32::from(t[i] < h),
                2 * e + h,
                2 * e + pv,
                2 * ed[p] + u32::from(pv < t[p]),
            ]
        }))
    }

    /// The child corner, twin and edge arrays of a mesh with faces of any
    /// size (level 0 only: every refined mesh is all quads), appended to
    /// `out`'s (empty) arrays.
    fn refine_polygons(&self, out: &mut PolyMesh) {
        let v = self.positions.len() as u32;
        let e = self.edge_count;
        for f in 0..self.face_count() {
            let (s, end) = (self.face_start[f], self.face_start[f + 1]);
            for h in s..end {
                let nx = if h + 1 == end { s } else { h + 1 };
                let pv = if h == s { end - 1 } else { h - 1 };
                let eh = self.edge[h as usize];
                let ep = self.edge[pv as usize];
                let th = self.twin[h as usize];
                let tp = self.twin[pv as usize];
                out.corner_vertex.extend_from_slice(&[
                    self.corner_vertex[h as usize],
                    v + eh,
                    v + e + f as u32,
                    v + ep,
                ]);
                out.twin.extend_from_slice(&[
                    if th == NONE {
                        NONE
                    } else {
                        4 * self.poly_next(th) + 3
                    },
                    4 * nx + 2,
                    4 * pv + 1,
                    if tp == NONE { NONE } else { 4 * tp },
                ]);
                out.edge.extend_from_slice(&[
                    2 * eh + u32::from(th < h),
                    2 * e + h,
                    2 * e + pv,
                    2 * ep + u32::from(pv < tp),
                ]);
            }
        }
    }
}

/// `array` given length `len` (kept when it has it: nothing is written
/// then) as blocks of sixteen.
fn sized(array: &mut Vec<u32>, len: usize) -> &mut [[u32; 16]] {
    array.resize(len, 0);
    array.as_chunks_mut::<16>().0
}

/// Sizes `positions` for a child mesh of `total` vertices. Serially it is
/// emptied with room for them all (a scheme appends or fills it); for a
/// parallel step it is given the length `total`, keeping what it held (a
/// step of the same mesh as before writes nothing here), and the scheme
/// then overwrites every entry.
pub(crate) fn size_positions(positions: &mut Vec<Vec3>, total: usize, parallel: bool) {
    if parallel {
        positions.resize(total, Vec3::ZERO);
    } else {
        positions.clear();
        positions.reserve(total);
    }
}

/// Corner `i` of a quad: its previous corner is `i + 3` (mod 4).
#[inline]
fn prev_corner(i: usize) -> usize {
    (i + 3) & 3
}

/// The child half-edges' twins of quad `f` (twins `t`).
#[inline]
fn twin_block(f: usize, t: &[u32; 4]) -> [u32; 16] {
    let h0 = 4 * f as u32;
    flat16(std::array::from_fn(|i| {
        let p = prev_corner(i);
        let (th, tp) = (t[i], t[p]);
        [
            if th == NONE {
                NONE
            } else {
                4 * quad_next(th) + 3
            },
            4 * (h0 + ((i as u32 + 1) & 3)) + 2,
            4 * (h0 + p as u32) + 1,
            if tp == NONE { NONE } else { 4 * tp },
        ]
    }))
}

/// The sixteen child half-edges of a quad, corner by corner, as one array.
#[inline]
fn flat16(blocks: [[u32; 4]; 4]) -> [u32; 16] {
    let mut flat = [0u32; 16];
    for (out, &x) in flat.iter_mut().zip(blocks.iter().flatten()) {
        *out = x;
    }
    flat
}

/// The next corner of a quad: half-edges `4f .. 4f + 3` form face `f`.
#[inline]
pub(crate) fn quad_next(h: u32) -> u32 {
    (h & !3) | ((h + 1) & 3)
}

/// The previous corner of a quad.
#[inline]
pub(crate) fn quad_prev(h: u32) -> u32 {
    (h & !3) | (h.wrapping_sub(1) & 3)
}

/// The neighbourhood of one vertex (see [`PolyMesh::ring`]).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Ring {
    /// Edge neighbours, counter-clockwise (`m + 1` of them on a boundary with
    /// `m` faces, `m` inside).
    pub q: Vec<u32>,
    /// For each face around the vertex, the corner two steps on from the
    /// vertex (opposite it in a quad).
    pub r: Vec<u32>,
    /// Outgoing half-edge `k` runs to `q[k]` and lies in face `k`.
    pub out: Vec<u32>,
    /// The vertex is on a boundary.
    pub boundary: bool,
}

fn check_face(f: usize, face: &[u32], positions: &[Vec3]) -> Result<(), TopologyError> {
    for (i, a) in face.iter().enumerate() {
        if face.get(i + 1..).is_some_and(|rest| rest.contains(a)) {
            return Err(TopologyError::DegenerateFace {
                face: f,
                reason: format!("it uses vertex {a} twice"),
            });
        }
    }
    // Newell's normal: zero exactly when the polygon has no area at all.
    let mut normal = Vec3::ZERO;
    let at = |i: u32| positions.get(i as usize).copied().unwrap_or(Vec3::ZERO);
    for (i, &a) in face.iter().enumerate() {
        let b = face.get((i + 1) % face.len()).copied().unwrap_or(a);
        let (pa, pb) = (at(a), at(b));
        normal += Vec3::new(
            (pa.y - pb.y) * (pa.z + pb.z),
            (pa.z - pb.z) * (pa.x + pb.x),
            (pa.x - pb.x) * (pa.y + pb.y),
        );
    }
    if normal == Vec3::ZERO {
        return Err(TopologyError::DegenerateFace {
            face: f,
            reason: "its corners are collinear or coincide, so it has no area".into(),
        });
    }
    Ok(())
}
