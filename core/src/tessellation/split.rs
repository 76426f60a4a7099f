//! The 1-to-4 split: every triangle is cut into four through its edge
//! midpoints, and the midpoints are pushed onto the sphere.
//!
//! Each edge gets exactly one midpoint, found by index through a per-level
//! **edge table** (no hashing): the edges are numbered, `edges[e]` holds the
//! two ends of edge `e`, and `tri_edges[t]` the numbers of triangle `t`'s
//! three edges. The midpoint of edge `e` is vertex `V + e`.
//!
//! * For an arbitrary input mesh ([`split_step`]) the table is built once:
//!   the half-edges are bucketed by their smaller vertex index (a counting
//!   pass and a prefix sum give each vertex a slice of one flat array), and
//!   each bucket, which holds only the few half-edges whose smaller end is
//!   that vertex, is sorted so that repeats sit together.
//! * After a split the next level's table follows from the old one without
//!   any search: old edge `e` becomes its two halves `2e` (at its smaller
//!   end) and `2e + 1`, and triangle `t`'s three inner edges are
//!   `2E + 3t + k`. [`super::generate`] builds level after level this way.
//!
//! Midpoints are made in the order of their edges, so the positions are
//! appended, never scattered, and in batches ([`Midpoints`]) whose square
//! roots and divisions run side by side in SIMD lanes.
//!
//! [`split_step`] allocates each output array once, at its final size.
//! [`super::generate`] allocates its output once, keeps the levels before
//! the last two on the side (a sixteenth of the output or less: the peak
//! is about 1.1 times the output) and writes the last two levels'
//! triangles straight into the output.

use std::ops::Range;

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use crate::parallel;

use super::{BYTES_PER_ELEMENT, Base, MAX_TRIANGLES, TessError, TriMesh, check_radius, platonic};

/// One 1-to-4 split step, in its two halves (see [`split_step`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SplitStep {
    /// The four-times finer mesh with the new midpoints still on the old flat
    /// faces (same shape as the input).
    pub split: TriMesh,
    /// The same triangles with the midpoints moved onto the sphere along the
    /// ray from the centre.
    pub pushed: TriMesh,
    /// Indices of the new midpoints in both meshes; the input's vertices keep
    /// their indices `0..V` and positions.
    pub new_vertices: Range<u32>,
}

/// Splits every triangle of `mesh` 1-to-4 through its edge midpoints and
/// pushes the midpoints onto the sphere of `radius` centred at the origin.
///
/// Triangle `(a, b, c)` with edge midpoints `ab`, `bc`, `ca` becomes
/// `(a, ab, ca)`, `(ab, b, bc)`, `(ca, bc, c)` and `(ab, bc, ca)`, in that
/// order, so the winding is kept. Midpoints are numbered from `V` in the
/// order of their edges' ends (smaller end first, then larger end). The old
/// vertices are not moved; a midpoint at the exact centre
/// (the two ends of its edge opposite each other) has no direction and is
/// left there.
///
/// The pushed mesh has the same vertex positions and triangles as the next
/// level of [`super::generate`], which numbers the midpoints in its own
/// (edge table) order.
///
/// Works on any triangle mesh (open, non-manifold or not on a sphere).
/// Refuses a radius outside [`super::RADIUS_RANGE`]
/// ([`TessError::BadParameter`]), a triangle index out of range
/// ([`TessError::IndexOutOfRange`]), and a result of more than
/// [`MAX_TRIANGLES`] triangles ([`TessError::TooLarge`]).
///
/// # Equation
///
/// `F' = 4F`, `V' = V + E`, `E' = 2E + 3F`. On a closed mesh, with
/// `E = 3F/2`: `V' = V + 3F/2`.
pub fn split_step(mesh: &TriMesh, radius: f32) -> Result<SplitStep, TessError> {
    check_radius(radius)?;
    check_input(mesh)?;
    let table = EdgeTable::build(mesh.positions.len(), &mesh.triangles);
    let vertex_count = mesh.positions.len() as u32;
    let total = mesh.positions.len() + table.edges.len();
    let mut pushed = Vec::with_capacity(total);
    pushed.extend_from_slice(&mesh.positions);
    let radius64 = f64::from(radius);
    let parallel = parallel::worth_it(mesh.triangles.len(), PARALLEL_TRIANGLES);
    append_midpoints(
        &mut pushed,
        &table.edges,
        radius64,
        parallel,
        |p, _, &[lo, hi]| [at(p, lo) + at(p, hi)],
    );
    let mut flat = Vec::with_capacity(total);
    flat.extend_from_slice(&mesh.positions);
    flat.extend(
        table
            .edges
            .iter()
            .map(|&[lo, hi]| ((at(&mesh.positions, lo) + at(&mesh.positions, hi)) * 0.5).as_vec3()),
    );
    let triangles = split_triangles(&mesh.triangles, &table, vertex_count, parallel);
    let end = pushed.len() as u32;
    Ok(SplitStep {
        split: TriMesh {
            positions: flat,
            triangles: triangles.clone(),
        },
        pushed: TriMesh {
            positions: pushed,
            triangles,
        },
        new_vertices: vertex_count..end,
    })
}

/// `base` split `level` times, pushing at each step (the generator behind
/// [`super::SphereSpec::Split`]; the caller has checked the size and radius).
///
/// The levels before the last two are kept as [`Level`]s (a sixteenth of
/// the output or less). The last two are never stored: each triangle of
/// level `L − 2` is split twice at once and its sixteen grandchildren are
/// written straight into the output, in the order level-by-level splitting
/// gives them (triangle `t`'s children are `4t … 4t + 3`).
///
/// The midpoint of level-`k` edge `e` is vertex `V_k + e`, so each level's
/// new vertices are appended edge by edge: level `k + 1`'s from level
/// `k`'s edge table, and level `L`'s from level `L − 1`'s edges in the
/// order [`Level::next_midpoints`] derives them (both ends of every edge
/// exist by then). No edge is looked up twice, no triangle decides whether
/// it owns an edge, and nothing is zero-filled first.
pub(crate) fn split_sphere(base: Base, level: u32, radius: f32) -> TriMesh {
    let solid = platonic(base, radius);
    if level == 0 {
        return solid;
    }
    let table = EdgeTable::build(solid.positions.len(), &solid.triangles);
    let size = solid.triangles.len() << (2 * level);
    // V = F/2 + 2 at the last level.
    let mut positions = Vec::with_capacity(size / 2 + 2);
    positions.extend_from_slice(&solid.positions);
    let radius = f64::from(radius);
    let mut coarse = Level {
        v: solid.positions.len() as u32,
        edge_count: table.edges.len() as u32,
        triangles: solid.triangles,
        tri_edges: table.tri_edges,
        edges: table.edges,
    };
    coarse.midpoints(&mut positions, radius);
    // Split one level at a time up to L − 2 (or L − 1 when L = 1).
    let fused = level.min(2);
    for _ in fused..level {
        coarse = coarse.next();
        coarse.midpoints(&mut positions, radius);
    }
    let triangles = if fused == 1 {
        coarse.children().into_flattened()
    } else {
        coarse.next_midpoints(&mut positions, radius);
        // Only the count is needed from here on.
        coarse.edges = Vec::new();
        coarse.grandchildren().into_flattened().into_flattened()
    };
    TriMesh {
        positions,
        triangles,
    }
}

/// One level of a split sphere: its triangles with the numbers of their
/// edges, and the ends of each edge.
struct Level {
    /// Vertex count `V`: the midpoint of edge `e` is vertex `V + e`.
    v: u32,
    /// Number of edges `E`.
    edge_count: u32,
    /// Triangles `(a, b, c)`.
    triangles: Vec<[u32; 3]>,
    /// For each triangle the numbers of its edges `ab`, `bc`, `ca`.
    tri_edges: Vec<[u32; 3]>,
    /// The ends of each edge, smaller first.
    edges: Vec<[u32; 2]>,
}

impl Level {
    /// Whether this level's work is split across threads.
    fn parallel(&self) -> bool {
        parallel::worth_it(self.triangles.len(), PARALLEL_TRIANGLES)
    }

    /// Appends the next level's new vertices: the midpoints of this level's
    /// edges.
    fn midpoints(&self, positions: &mut Vec<Vec3>, radius: f64) {
        append_midpoints(
            positions,
            &self.edges,
            radius,
            self.parallel(),
            |p, _, &[lo, hi]| [at(p, lo) + at(p, hi)],
        );
    }

    /// Appends the new vertices two levels on: the midpoints of the next
    /// level's edges, in their number order (see [`children`]): on the halves
    /// `2e` (from the smaller end to the midpoint `m`) and `2e + 1` (from
    /// the larger end) of every edge, then on the three inner edges
    /// `ab–bc`, `bc–ca`, `ca–ab` of every triangle. The next level's
    /// vertices must be in `positions`.
    fn next_midpoints(&self, positions: &mut Vec<Vec3>, radius: f64) {
        let v = self.v;
        let parallel = self.parallel();
        append_midpoints(
            positions,
            &self.edges,
            radius,
            parallel,
            |p, e, &[lo, hi]| {
                let pm = at(p, v + e);
                [at(p, lo) + pm, at(p, hi) + pm]
            },
        );
        append_midpoints(positions, &self.tri_edges, radius, parallel, |p, _, te| {
            let [ab, bc, ca] = te.map(|e| at(p, v + e));
            [ab + bc, bc + ca, ca + ab]
        });
    }

    /// Triangle `t` with its edge numbers and the number of its first inner
    /// edge in the next level.
    #[inline]
    fn triangle(&self, t: usize, tri: [u32; 3], te: [u32; 3]) -> ([u32; 3], [u32; 3], u32) {
        (tri, te, 2 * self.edge_count + 3 * t as u32)
    }

    /// `f` of each triangle (see [`Level::triangle`]), collected in order,
    /// on every thread when the level is large.
    fn map_triangles<T: Send>(
        &self,
        f: impl Fn(usize, [u32; 3], [u32; 3], u32) -> T + Sync,
    ) -> Vec<T> {
        let one = |(t, (&tri, &te)): (usize, (&[u32; 3], &[u32; 3]))| {
            let (tri, te, inner) = self.triangle(t, tri, te);
            f(t, tri, te, inner)
        };
        if self.parallel() {
            self.triangles
                .par_iter()
                .zip(&self.tri_edges)
                .enumerate()
                .with_min_len(1 << 12)
                .map(one)
                .collect()
        } else {
            self.triangles
                .iter()
                .zip(&self.tri_edges)
                .enumerate()
                .map(one)
                .collect()
        }
    }

    /// The next finer level.
    fn next(&self) -> Level {
        let v = self.v;
        let triangles = self.map_triangles(|_, tri, te, inner| children(tri, te, v, inner).0);
        let tri_edges = self.map_triangles(|_, tri, te, inner| children(tri, te, v, inner).1);
        // Its edges in number order, as in `next_midpoints`: two halves per
        // edge, then three inner edges per triangle.
        let halves = |(&[lo, hi], m): (&[u32; 2], u32)| [[lo, m], [hi, m]];
        let sorted = |x: u32, y: u32| [x.min(y), x.max(y)];
        let inner = |te: &[u32; 3]| {
            let [ab, bc, ca] = te.map(|e| v + e);
            [sorted(ab, bc), sorted(bc, ca), sorted(ca, ab)]
        };
        let mut edges = Vec::with_capacity(2 * self.edges.len() + 3 * self.triangles.len());
        if self.parallel() {
            type Halves = Vec<[[u32; 2]; 2]>;
            type Inner = Vec<[[u32; 2]; 3]>;
            let (a, b): (Halves, Inner) = rayon::join(
                || {
                    self.edges
                        .par_iter()
                        .enumerate()
                        .with_min_len(1 << 12)
                        .map(|(e, ends)| halves((ends, v + e as u32)))
                        .collect()
                },
                || {
                    self.tri_edges
                        .par_iter()
                        .with_min_len(1 << 12)
                        .map(inner)
                        .collect()
                },
            );
            edges.extend(a.into_iter().flatten());
            edges.extend(b.into_iter().flatten());
        } else {
            edges.extend(self.edges.iter().zip(v..).flat_map(halves));
            edges.extend(self.tri_edges.iter().flat_map(inner));
        }
        Level {
            v: v + self.edge_count,
            edge_count: edges.len() as u32,
            triangles: triangles.into_flattened(),
            tri_edges: tri_edges.into_flattened(),
            edges,
        }
    }

    /// The next level's triangles, four per triangle.
    fn children(&self) -> Vec<[[u32; 3]; 4]> {
        let v = self.v;
        self.map_triangles(|_, tri, te, inner| children(tri, te, v, inner).0)
    }

    /// The triangles two levels on, sixteen per triangle.
    fn grandchildren(&self) -> Vec<[[[u32; 3]; 4]; 4]> {
        let v = self.v;
        let e = self.edge_count;
        // The next level's vertex count and first inner edge (2E' = 4E + 6F).
        let v1 = v + e;
        let inner1 = 2 * (2 * e + 3 * self.triangles.len() as u32);
        self.map_triangles(|t, tri, te, inner| {
            let (kids, kid_edges) = children(tri, te, v, inner);
            // Child j is triangle 4t + j of the next level.
            let mut grandchildren = [[[0u32; 3]; 4]; 4];
            let inner = (inner1 + 12 * t as u32..).step_by(3);
            for (out, ((kid, kid_edge), inner)) in grandchildren
                .iter_mut()
                .zip(kids.into_iter().zip(kid_edges).zip(inner))
            {
                *out = children(kid, kid_edge, v1, inner).0;
            }
            grandchildren
        })
    }
}

/// Triangles of a level from which its split runs on every thread. The
/// split writes far more than it computes, so two threads gain little: the
/// level-8 icosphere's last two splits (from 81,920 triangles) 1.2–1.3×;
/// from 20,480 (level 7's) they were slower than one thread (0.91–0.95×),
/// so those stay serial (`scripts/bench`).
const PARALLEL_TRIANGLES: usize = 1 << 16;

/// Items per part of a parallel [`append_midpoints`] (a multiple of
/// [`Midpoints::BATCH`]).
const MIDPOINT_CHUNK: usize = 1 << 12;

/// Appends the `K` midpoints of each item, made from the sums
/// `sums(positions, index, item)` of their ends, in item order. In
/// parallel, the new part is sized first and each thread fills its own
/// slice; every midpoint is the same bits either way (see [`Midpoints`]).
fn append_midpoints<T: Sync, const K: usize>(
    positions: &mut Vec<Vec3>,
    items: &[T],
    radius: f64,
    parallel: bool,
    sums: impl Fn(&[Vec3], u32, &T) -> [DVec3; K] + Sync,
) {
    if !parallel {
        let mut midpoints = Midpoints::new(radius);
        for (i, item) in (0u32..).zip(items) {
            for sum in sums(positions, i, item) {
                midpoints.push(positions, sum);
            }
        }
        midpoints.flush(positions);
        return;
    }
    let old = positions.len();
    positions.resize(old + K * items.len(), Vec3::ZERO);
    let (known, new) = positions.split_at_mut(old);
    let known = &*known;
    new.par_chunks_mut(K * MIDPOINT_CHUNK)
        .zip(items.par_chunks(MIDPOINT_CHUNK))
        .enumerate()
        .for_each(|(k, (out, items))| {
            let mut sink = Slots(out.iter_mut());
            let mut midpoints = Midpoints::new(radius);
            let first = (k * MIDPOINT_CHUNK) as u32;
            for (i, item) in (first..).zip(items) {
                for sum in sums(known, i, item) {
                    midpoints.push(&mut sink, sum);
                }
            }
            midpoints.flush(&mut sink);
        });
}

/// A slice filled in order through [`Extend`] (the parallel parts of
/// [`append_midpoints`]; each is given exactly as many points as it holds).
struct Slots<'a>(std::slice::IterMut<'a, Vec3>);

impl Extend<Vec3> for Slots<'_> {
    fn extend<I: IntoIterator<Item = Vec3>>(&mut self, points: I) {
        // Points first: a zip stops at the first `None`, and only the
        // points run out (the slots are as many as the points asked for).
        for (p, slot) in points.into_iter().zip(&mut self.0) {
            *slot = p;
        }
    }
}

/// Midpoints of edges pushed onto the sphere, appended to a position array
/// in the order they are asked for.
///
/// Each is `radius · s/|s|` with `s = p + q` (or `s/2` where `s` is zero or
/// not finite), in `f64`, rounded to `f32` once. The sums are collected in
/// [`Self::BATCH`]-long columns and the lengths, scales and products are
/// taken a column at a time, where the compiler runs neighbouring square
/// roots and divisions in one SIMD instruction. Each lane does the same
/// IEEE operations as one midpoint at a time in `DVec3` (`p.length()`,
/// `p * (radius / length)`), so the bits are the same.
struct Midpoints {
    radius: f64,
    len: usize,
    x: [f64; Self::BATCH],
    y: [f64; Self::BATCH],
    z: [f64; Self::BATCH],
}

impl Midpoints {
    const BATCH: usize = 64;

    fn new(radius: f64) -> Midpoints {
        Midpoints {
            radius,
            len: 0,
            x: [0.0; Self::BATCH],
            y: [0.0; Self::BATCH],
            z: [0.0; Self::BATCH],
        }
    }

    /// Asks for the midpoint whose ends sum to `sum` (`p + q` in `f64`);
    /// it is appended to `positions` by this call or a later one (at the
    /// latest by [`Self::flush`]), in the order asked.
    #[inline]
    fn push(&mut self, positions: &mut impl Extend<Vec3>, sum: DVec3) {
        let i = self.len % Self::BATCH;
        if let (Some(x), Some(y), Some(z)) =
            (self.x.get_mut(i), self.y.get_mut(i), self.z.get_mut(i))
        {
            (*x, *y, *z) = (sum.x, sum.y, sum.z);
        }
        self.len = i + 1;
        if self.len == Self::BATCH {
            self.flush(positions);
        }
    }

    /// Appends every midpoint asked for so far.
    fn flush(&mut self, positions: &mut impl Extend<Vec3>) {
        let r = self.radius;
        let [mut ox, mut oy, mut oz] = [[0f32; Self::BATCH]; 3];
        // The whole column, whatever its fill: fixed-length loops vectorise.
        let lanes = self.x.iter().zip(&self.y).zip(&self.z);
        let outs = ox.iter_mut().zip(oy.iter_mut()).zip(oz.iter_mut());
        for (((ox, oy), oz), ((&x, &y), &z)) in outs.zip(lanes) {
            let length = ((x * x) + (y * y) + (z * z)).sqrt();
            let scale = if length > 0.0 && length.is_finite() {
                r / length
            } else {
                0.5
            };
            (*ox, *oy, *oz) = ((x * scale) as f32, (y * scale) as f32, (z * scale) as f32);
        }
        positions.extend(
            ox.iter()
                .zip(&oy)
                .zip(&oz)
                .take(self.len)
                .map(|((&x, &y), &z)| Vec3::new(x, y, z)),
        );
        self.len = 0;
    }
}

/// The position of vertex `i` in `f64` (the caller knows it exists; zero
/// otherwise).
#[inline]
fn at(positions: &[Vec3], i: u32) -> DVec3 {
    positions
        .get(i as usize)
        .copied()
        .unwrap_or(Vec3::ZERO)
        .as_dvec3()
}

/// The four children of triangle `tri = (a, b, c)` whose edges `ab`, `bc`,
/// `ca` are numbered `te` (midpoint of edge `e`: vertex `vertex_count + e`),
/// and the children's edge numbers in the finer level's table: old edge `e`
/// becomes its halves `2e` (at its smaller end) and `2e + 1`; the three inner
/// edges are `inner + k`, `k` = 0 for `ab–bc`, 1 for `bc–ca`, 2 for `ca–ab`.
#[inline]
fn children(
    tri: [u32; 3],
    te: [u32; 3],
    vertex_count: u32,
    inner: u32,
) -> ([[u32; 3]; 4], [[u32; 3]; 4]) {
    let [a, b, c] = tri;
    let [eab, ebc, eca] = te;
    let (ab, bc, ca) = (vertex_count + eab, vertex_count + ebc, vertex_count + eca);
    let (i0, i1, i2) = (inner, inner + 1, inner + 2);
    // The half of edge `e` (from `x` to `y`) that touches `x`.
    let half = |e: u32, x: u32, y: u32| 2 * e + u32::from(x > y);
    (
        [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]],
        [
            [half(eab, a, b), i2, half(eca, a, c)],
            [half(eab, b, a), half(ebc, b, c), i0],
            [i1, half(ebc, c, b), half(eca, c, a)],
            [i0, i1, i2],
        ],
    )
}

/// Refuses meshes [`split_step`] cannot split.
fn check_input(mesh: &TriMesh) -> Result<(), TessError> {
    let vertex_count = mesh.positions.len();
    let face_count = mesh.triangles.len() as u64;
    let triangles = face_count.saturating_mul(4);
    // Upper bound on the new vertex count: one per half-edge.
    let vertices = (vertex_count as u64).saturating_add(face_count.saturating_mul(3));
    if triangles > MAX_TRIANGLES {
        return Err(TessError::TooLarge {
            triangles,
            bytes_needed: triangles
                .saturating_add(vertex_count as u64 + face_count * 3 / 2)
                .saturating_mul(BYTES_PER_ELEMENT),
        });
    }
    if vertices > u64::from(u32::MAX) {
        return Err(TessError::BadParameter {
            parameter: "mesh",
            message: format!(
                "has {vertex_count} vertices, too many to number the split mesh's vertices with \
                 32-bit indices"
            ),
        });
    }
    for (triangle, corners) in mesh.triangles.iter().enumerate() {
        if let Some(&index) = corners.iter().find(|&&i| i as usize >= vertex_count) {
            return Err(TessError::IndexOutOfRange {
                triangle,
                index,
                vertex_count,
            });
        }
    }
    Ok(())
}

/// Numbered edges of a triangle mesh.
struct EdgeTable {
    /// Ends of each edge, smaller index first.
    edges: Vec<[u32; 2]>,
    /// For each triangle `(a, b, c)`, the numbers of its edges `ab`, `bc`,
    /// `ca`.
    tri_edges: Vec<[u32; 3]>,
}

impl EdgeTable {
    /// Numbers the edges of any triangle mesh in the order of their ends
    /// (smaller end first, then larger end). The caller has checked that
    /// every index is below `vertex_count`.
    ///
    /// A counting pass and a prefix sum give each vertex `v` a bucket in one
    /// flat array, with room for every half-edge whose smaller end is `v`.
    /// The half-edges are scattered into their buckets as
    /// `larger end << 32 | half-edge number`; then each bucket (a handful of
    /// entries) is sorted, so the half-edges of one edge are neighbours, a
    /// number given to each distinct larger end, and written back to every
    /// half-edge.
    fn build(vertex_count: usize, triangles: &[[u32; 3]]) -> EdgeTable {
        // Each half-edge as (smaller end, larger end).
        let ends =
            |&[a, b, c]: &[u32; 3]| [(a, b), (b, c), (c, a)].map(|(x, y)| (x.min(y), x.max(y)));
        let mut start = vec![0u32; vertex_count + 1];
        for tri in triangles {
            for (lo, _) in ends(tri) {
                if let Some(count) = start.get_mut(lo as usize + 1) {
                    *count += 1;
                }
            }
        }
        let mut sum = 0u32;
        for s in &mut start {
            sum += *s;
            *s = sum;
        }
        let mut fill = start.clone();
        let mut slots = vec![0u64; sum as usize];
        for (half_edge, (lo, hi)) in (0u32..).zip(triangles.iter().flat_map(ends)) {
            if let Some(at) = fill.get_mut(lo as usize)
                && let Some(slot) = slots.get_mut(*at as usize)
            {
                *slot = (u64::from(hi) << 32) | u64::from(half_edge);
                *at += 1;
            }
        }
        drop(fill);

        // A closed mesh has exactly 3F/2 edges; others may grow the list.
        let mut edges: Vec<[u32; 2]> = Vec::with_capacity(triangles.len() * 3 / 2);
        let mut tri_edges = vec![[0u32; 3]; triangles.len()];
        for (lo, range) in (0u32..).zip(start.windows(2)) {
            let &[from, to] = range else {
                continue;
            };
            let Some(bucket) = slots.get_mut(from as usize..to as usize) else {
                continue;
            };
            // By larger end (then half-edge): repeats become neighbours.
            bucket.sort_unstable();
            let mut previous = None;
            for &slot in bucket.iter() {
                let hi = (slot >> 32) as u32;
                if previous != Some(hi) {
                    edges.push([lo, hi]);
                    previous = Some(hi);
                }
                let h = (slot as u32) as usize;
                if let Some(e) = tri_edges.get_mut(h / 3).and_then(|te| te.get_mut(h % 3)) {
                    *e = (edges.len() - 1) as u32;
                }
            }
        }
        EdgeTable { edges, tri_edges }
    }
}

/// The 1-to-4 split of `triangles`, whose midpoints are vertex
/// `vertex_count + e` for edge `e` of `table`.
fn split_triangles(
    triangles: &[[u32; 3]],
    table: &EdgeTable,
    vertex_count: u32,
    parallel: bool,
) -> Vec<[u32; 3]> {
    let four = |(&tri, &te): (&[u32; 3], &[u32; 3])| children(tri, te, vertex_count, 0).0;
    let out: Vec<[[u32; 3]; 4]> = if parallel {
        triangles
            .par_iter()
            .zip(&table.tri_edges)
            .map(four)
            .collect()
    } else {
        triangles.iter().zip(&table.tri_edges).map(four).collect()
    };
    out.into_flattened()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `radius · direction / |direction|`, or `fallback` when the direction
    /// is zero (or not finite): one midpoint at a time.
    fn push_to_sphere(direction: DVec3, fallback: DVec3, radius: f64) -> Vec3 {
        let length = direction.length();
        if length > 0.0 && length.is_finite() {
            (direction * (radius / length)).as_vec3()
        } else {
            fallback.as_vec3()
        }
    }

    /// The generator as it was before positions were made in edge order:
    /// each triangle makes the midpoints of the edges it runs along from
    /// their smaller end, written by vertex number into a zero-filled array.
    /// Kept to pin the output bit for bit.
    fn previous_split_sphere(base: Base, level: u32, radius: f32) -> TriMesh {
        let solid = platonic(base, radius);
        if level == 0 {
            return solid;
        }
        let r = f64::from(radius);
        let table = EdgeTable::build(solid.positions.len(), &solid.triangles);
        let mut f = solid.triangles.len();
        let size = f << (2 * level);
        let mut positions = vec![Vec3::ZERO; size / 2 + 2];
        positions[..solid.positions.len()].copy_from_slice(&solid.positions);
        let mut buf = vec![[0u32; 3]; size];
        for (t, (tri, te)) in solid.triangles.iter().zip(&table.tri_edges).enumerate() {
            buf[size - 2 * f + 2 * t] = *tri;
            buf[size - 2 * f + 2 * t + 1] = *te;
        }
        let mut v = solid.positions.len() as u32;
        let mut edges = table.edges.len() as u32;
        for step in 0..level {
            let last = step + 1 == level;
            let src = size - 2 * f;
            let dst = if last { 0 } else { size - 8 * f };
            for t in 0..f {
                let tri = buf[src + 2 * t];
                let te = buf[src + 2 * t + 1];
                for k in 0..3 {
                    let (x, y) = (tri[k], tri[(k + 1) % 3]);
                    if x < y {
                        let sum =
                            positions[x as usize].as_dvec3() + positions[y as usize].as_dvec3();
                        positions[(v + te[k]) as usize] = push_to_sphere(sum, sum * 0.5, r);
                    }
                }
                let inner = 2 * edges + 3 * t as u32;
                let (kids, kid_edges) = children(tri, te, v, inner);
                if last {
                    buf[4 * t..4 * t + 4].copy_from_slice(&kids);
                } else {
                    let at = dst + 8 * t;
                    for (j, (kid, kid_edge)) in kids.iter().zip(&kid_edges).enumerate() {
                        buf[at + 2 * j] = *kid;
                        buf[at + 2 * j + 1] = *kid_edge;
                    }
                }
            }
            v += edges;
            edges = 2 * edges + 3 * f as u32;
            f *= 4;
        }
        TriMesh {
            positions,
            triangles: buf,
        }
    }

    /// [`split_step`]'s two halves made one midpoint at a time.
    fn previous_split_step(mesh: &TriMesh, radius: f32) -> SplitStep {
        let r = f64::from(radius);
        let table = EdgeTable::build(mesh.positions.len(), &mesh.triangles);
        let (mut pushed, mut flat) = (mesh.positions.clone(), mesh.positions.clone());
        for &[lo, hi] in &table.edges {
            let sum =
                mesh.positions[lo as usize].as_dvec3() + mesh.positions[hi as usize].as_dvec3();
            pushed.push(push_to_sphere(sum, sum * 0.5, r));
            flat.push((sum * 0.5).as_vec3());
        }
        let triangles =
            split_triangles(&mesh.triangles, &table, mesh.positions.len() as u32, false);
        let new_vertices = mesh.positions.len() as u32..pushed.len() as u32;
        SplitStep {
            split: TriMesh {
                positions: flat,
                triangles: triangles.clone(),
            },
            pushed: TriMesh {
                positions: pushed,
                triangles,
            },
            new_vertices,
        }
    }

    /// Positions compared by their bits (`assert_eq!` on floats would take
    /// −0 for +0).
    fn bits(mesh: &TriMesh) -> (Vec<[u32; 3]>, &[[u32; 3]]) {
        let positions = mesh
            .positions
            .iter()
            .map(|p| p.to_array().map(f32::to_bits))
            .collect();
        (positions, &mesh.triangles)
    }

    #[test]
    fn parallel_splits_give_the_serial_bits() {
        let pool = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
        };
        for base in Base::ALL {
            let faces = platonic(base, 1.0).triangles.len();
            // The first level whose last two splits (made together from
            // level L − 2) run in parallel, and one before it.
            let parallel = (2..12)
                .find(|&l| faces << (2 * (l - 2)) >= PARALLEL_TRIANGLES)
                .unwrap();
            for level in [parallel - 1, parallel] {
                let serial = crate::parallel::serially(|| split_sphere(base, level, 1.25));
                for threads in [2, 3] {
                    let par = pool(threads).install(|| split_sphere(base, level, 1.25));
                    assert!(
                        bits(&serial) == bits(&par),
                        "{base:?} level {level}, {threads} threads"
                    );
                }
            }
        }
        let mesh = split_sphere(Base::Octahedron, 7, 1.0);
        assert!(mesh.triangles.len() >= PARALLEL_TRIANGLES);
        let serial = crate::parallel::serially(|| split_step(&mesh, 1.0).unwrap());
        let par = pool(2).install(|| split_step(&mesh, 1.0).unwrap());
        assert!(bits(&serial.pushed) == bits(&par.pushed));
        assert!(bits(&serial.split) == bits(&par.split));
    }

    #[test]
    fn generator_output_is_pinned_bit_for_bit() {
        for base in Base::ALL {
            for level in 0..=6 {
                for radius in [1.0, 1.25, 3e5] {
                    let new = split_sphere(base, level, radius);
                    let old = previous_split_sphere(base, level, radius);
                    assert!(
                        bits(&new) == bits(&old),
                        "{base:?} level {level} radius {radius}"
                    );
                }
            }
        }
    }

    #[test]
    fn split_step_output_is_pinned_bit_for_bit() {
        let mut meshes = vec![
            // Open, with a degenerate triangle and a midpoint at the centre.
            TriMesh {
                positions: vec![
                    Vec3::X,
                    -Vec3::X,
                    Vec3::Y,
                    Vec3::Z,
                    Vec3::new(0.3, -2.0, 0.1),
                ],
                triangles: vec![[0, 2, 3], [0, 0, 1], [1, 3, 2], [4, 2, 0], [4, 4, 4]],
            },
            super::super::uv::uv_sphere(5, 7, 2.0),
        ];
        for base in Base::ALL {
            meshes.push(split_sphere(base, 2, 1.5));
        }
        for mesh in &meshes {
            for radius in [1.0, 1.5, 7e-6] {
                let new = split_step(mesh, radius).unwrap();
                let old = previous_split_step(mesh, radius);
                assert_eq!(new.new_vertices, old.new_vertices);
                assert!(
                    bits(&new.pushed) == bits(&old.pushed),
                    "pushed, radius {radius}"
                );
                assert!(
                    bits(&new.split) == bits(&old.split),
                    "split, radius {radius}"
                );
            }
        }
    }

    /// The split sphere built the plain way, one level after another with
    /// separate arrays and an explicit edge list per level.
    fn reference_split_sphere(base: Base, level: u32, radius: f32) -> TriMesh {
        let r = f64::from(radius);
        let mut mesh = platonic(base, radius);
        let mut table = EdgeTable::build(mesh.positions.len(), &mesh.triangles);
        for _ in 0..level {
            let v = mesh.positions.len() as u32;
            for &[lo, hi] in &table.edges {
                let sum =
                    mesh.positions[lo as usize].as_dvec3() + mesh.positions[hi as usize].as_dvec3();
                mesh.positions.push(push_to_sphere(sum, sum * 0.5, r));
            }
            let mut edges = Vec::new();
            for (e, &[lo, hi]) in table.edges.iter().enumerate() {
                let m = v + e as u32;
                edges.extend_from_slice(&[[lo, m], [hi, m]]);
            }
            let (mut triangles, mut tri_edges) = (Vec::new(), Vec::new());
            let old_edges = table.edges.len() as u32;
            for (t, (&tri, &te)) in mesh.triangles.iter().zip(&table.tri_edges).enumerate() {
                let (kids, kid_edges) = children(tri, te, v, 2 * old_edges + 3 * t as u32);
                let [ab, bc, ca] = kids[3];
                edges.extend_from_slice(&[
                    [ab.min(bc), ab.max(bc)],
                    [bc.min(ca), bc.max(ca)],
                    [ca.min(ab), ca.max(ab)],
                ]);
                triangles.extend_from_slice(&kids);
                tri_edges.extend_from_slice(&kid_edges);
            }
            mesh.triangles = triangles;
            table = EdgeTable { edges, tri_edges };
        }
        mesh
    }

    #[test]
    fn in_place_levels_equal_the_plain_construction() {
        for base in Base::ALL {
            for level in 0..=6 {
                let fast = split_sphere(base, level, 1.25);
                let plain = reference_split_sphere(base, level, 1.25);
                assert_eq!(fast, plain, "{base:?} level {level}");
                // The derived tables number every edge once.
                let table = EdgeTable::build(plain.positions.len(), &plain.triangles);
                assert_eq!(table.edges.len() * 2, plain.triangles.len() * 3);
            }
        }
    }

    #[test]
    fn split_of_a_single_triangle_keeps_winding_and_numbers_midpoints() {
        let mesh = TriMesh {
            positions: vec![Vec3::X, Vec3::Y, Vec3::Z],
            triangles: vec![[0, 1, 2]],
        };
        let step = split_step(&mesh, 1.0).unwrap();
        assert_eq!(step.new_vertices, 3..6);
        // Edges by their ends: 0–1 → 3, 0–2 → 4, 1–2 → 5.
        assert_eq!(
            step.split.triangles,
            vec![[0, 3, 4], [3, 1, 5], [4, 5, 2], [3, 5, 4]]
        );
        assert_eq!(step.split.positions[3], Vec3::new(0.5, 0.5, 0.0));
        let h = std::f32::consts::FRAC_1_SQRT_2;
        assert!((step.pushed.positions[3] - Vec3::new(h, h, 0.0)).length() < 1e-7);
        assert_eq!(step.split.positions[..3], mesh.positions[..]);
        assert_eq!(step.pushed.positions[..3], mesh.positions[..]);
    }

    #[test]
    fn bad_inputs_are_refused_without_panicking() {
        let mesh = TriMesh {
            positions: vec![Vec3::X, Vec3::Y],
            triangles: vec![[0, 1, 2]],
        };
        assert_eq!(
            split_step(&mesh, 1.0),
            Err(TessError::IndexOutOfRange {
                triangle: 0,
                index: 2,
                vertex_count: 2
            })
        );
        for r in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            assert!(matches!(
                split_step(&TriMesh::default(), r),
                Err(TessError::BadParameter { .. })
            ));
        }
        // Empty and degenerate meshes split without trouble.
        let empty = split_step(&TriMesh::default(), 1.0).unwrap();
        assert_eq!(empty.new_vertices, 0..0);
        let degenerate = TriMesh {
            positions: vec![Vec3::X, -Vec3::X],
            triangles: vec![[0, 0, 1], [1, 1, 1]],
        };
        let step = split_step(&degenerate, 2.0).unwrap();
        assert_eq!(step.pushed.triangles.len(), 8);
        // The midpoint of X and −X is the centre; it stays there.
        assert!(step.pushed.positions.contains(&Vec3::ZERO));
        assert!(step.pushed.positions.iter().all(|p| p.is_finite()));
    }

    #[test]
    fn open_meshes_grow_past_the_closed_capacity() {
        // Two separate triangles: 6 edges, more than 3F/2 = 3.
        let mesh = TriMesh {
            positions: vec![Vec3::X, Vec3::Y, Vec3::Z, -Vec3::X, -Vec3::Y, -Vec3::Z],
            triangles: vec![[0, 1, 2], [3, 5, 4]],
        };
        let step = split_step(&mesh, 1.0).unwrap();
        assert_eq!(step.new_vertices, 6..12);
        assert_eq!(step.pushed.triangles.len(), 8);
    }

    #[test]
    fn a_vertex_with_a_huge_fan_is_not_slow() {
        // A UV sphere with 3 rings and 200 000 segments: each pole has
        // 200 000 edges with itself as the smaller end.
        let mesh = super::super::uv::uv_sphere(3, 200_000, 1.0);
        let step = split_step(&mesh, 1.0).unwrap();
        assert_eq!(step.new_vertices.len(), 3 * 200_000 * 2 / 2);
        let m = super::super::metrics(&step.pushed, 1.0);
        assert!(m.closed_manifold);
        assert_eq!(m.euler, 2);
    }

    #[test]
    fn too_large_results_are_refused() {
        let mesh = TriMesh {
            positions: vec![Vec3::X, Vec3::Y, Vec3::Z],
            triangles: vec![[0, 1, 2]; 5_000_001],
        };
        assert!(matches!(
            split_step(&mesh, 1.0),
            Err(TessError::TooLarge {
                triangles: 20_000_004,
                ..
            })
        ));
    }
}
