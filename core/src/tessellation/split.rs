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
//! [`split_step`] allocates each output array once, at its final size;
//! [`super::generate`] allocates only its output, once, and builds every
//! level inside it.

use std::ops::Range;

use glam::{DVec3, Vec3};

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
    let r = f64::from(radius);
    let table = EdgeTable::build(mesh.positions.len(), &mesh.triangles);
    let vertex_count = mesh.positions.len() as u32;
    let total = mesh.positions.len() + table.edges.len();
    let mut pushed = Vec::with_capacity(total);
    pushed.extend_from_slice(&mesh.positions);
    let mut flat = Vec::with_capacity(total);
    flat.extend_from_slice(&mesh.positions);
    for &[lo, hi] in &table.edges {
        let sum = mesh.positions[lo as usize].as_dvec3() + mesh.positions[hi as usize].as_dvec3();
        let middle = sum * 0.5;
        pushed.push(push_to_sphere(sum, middle, r));
        flat.push(middle.as_vec3());
    }
    let triangles = split_triangles(&mesh.triangles, &table, vertex_count);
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
/// All levels are built inside the final triangle array, so nothing but the
/// output is allocated (the positions at their final size, the triangles at
/// theirs). Level `k`'s triangles and their edge numbers are stored
/// interleaved in the last `2F_k` entries; each step reads them from the
/// front and writes the finer level's `8F_k` entries to end where the array
/// ends (the last step writes plain triangles from the start). Writing runs
/// ahead four times as fast as reading but starts `6F_k` entries earlier,
/// so it never reaches an entry not yet read:
/// `S − 8F + 8(t + 1) ≤ S − 2F + 2(t + 1)` for every `t < F`.
///
/// The midpoint of edge `e` is vertex `V_k + e`, written once, by the
/// triangle that runs along the edge from its smaller end (every edge of
/// these closed, consistently oriented meshes has exactly one).
pub(crate) fn split_sphere(base: Base, level: u32, radius: f32) -> TriMesh {
    let solid = platonic(base, radius);
    if level == 0 {
        return solid;
    }
    let r = f64::from(radius);
    let table = EdgeTable::build(solid.positions.len(), &solid.triangles);
    let mut f = solid.triangles.len();
    let size = f << (2 * level);
    // V = F/2 + 2 at the last level.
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
                    let sum = positions[x as usize].as_dvec3() + positions[y as usize].as_dvec3();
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
        let mut start = vec![0u32; vertex_count + 1];
        for &[a, b, c] in triangles {
            start[a.min(b) as usize + 1] += 1;
            start[b.min(c) as usize + 1] += 1;
            start[c.min(a) as usize + 1] += 1;
        }
        let mut sum = 0u32;
        for s in &mut start {
            sum += *s;
            *s = sum;
        }
        let mut fill = start[..vertex_count].to_vec();
        let mut slots = vec![0u64; sum as usize];
        let mut half_edge = 0u32;
        for &[a, b, c] in triangles {
            for (x, y) in [(a, b), (b, c), (c, a)] {
                let (lo, hi) = (x.min(y), x.max(y));
                let at = &mut fill[lo as usize];
                slots[*at as usize] = (u64::from(hi) << 32) | u64::from(half_edge);
                *at += 1;
                half_edge += 1;
            }
        }
        drop(fill);

        // A closed mesh has exactly 3F/2 edges; others may grow the list.
        let mut edges: Vec<[u32; 2]> = Vec::with_capacity(triangles.len() * 3 / 2);
        let mut tri_edges = vec![[0u32; 3]; triangles.len()];
        for (lo, range) in start.windows(2).enumerate() {
            let bucket = &mut slots[range[0] as usize..range[1] as usize];
            // By larger end (then half-edge): repeats become neighbours.
            bucket.sort_unstable();
            let mut previous = None;
            for &slot in bucket.iter() {
                let hi = (slot >> 32) as u32;
                if previous != Some(hi) {
                    edges.push([lo as u32, hi]);
                    previous = Some(hi);
                }
                let h = (slot as u32) as usize;
                tri_edges[h / 3][h % 3] = (edges.len() - 1) as u32;
            }
        }
        EdgeTable { edges, tri_edges }
    }
}

/// The 1-to-4 split of `triangles`, whose midpoints are vertex
/// `vertex_count + e` for edge `e` of `table`.
fn split_triangles(triangles: &[[u32; 3]], table: &EdgeTable, vertex_count: u32) -> Vec<[u32; 3]> {
    let mut out = Vec::with_capacity(triangles.len() * 4);
    for (&tri, &te) in triangles.iter().zip(&table.tri_edges) {
        out.extend_from_slice(&children(tri, te, vertex_count, 0).0);
    }
    out
}

/// `radius · direction / |direction|`, or `fallback` when the direction is
/// zero (or not finite).
#[inline]
fn push_to_sphere(direction: DVec3, fallback: DVec3, radius: f64) -> Vec3 {
    let length = direction.length();
    if length > 0.0 && length.is_finite() {
        (direction * (radius / length)).as_vec3()
    } else {
        fallback.as_vec3()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
            for level in 0..=5 {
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
