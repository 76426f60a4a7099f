//! The polygon mesh: positions plus faces of any size (triangles, quads,
//! n-gons), stored compactly and always valid.
//!
//! A [`Mesh`] can only be built through [`Mesh::new`] or [`Mesh::from_flat`],
//! which check every input, so code that receives a `Mesh` can rely on:
//!
//! * every position is finite,
//! * every face has at least three corners,
//! * every corner refers to an existing vertex,
//! * there is at least one face (except for [`Mesh::default`], the empty mesh).
//!
//! Faces are counter-clockwise when seen from the front (right-handed, Y up).

use glam::{Mat4, Vec3};
use serde::{Deserialize, Serialize};

/// Largest number of positions, and largest number of face corners (indices),
/// a mesh may have. Files asking for more are refused before anything is
/// allocated for them.
pub const MAX_ELEMENTS: usize = 50_000_000;

/// Why a mesh could not be built. Messages are written for students.
#[derive(Debug, thiserror::Error, Clone, PartialEq, Eq)]
pub enum MeshError {
    /// A position has a NaN or infinite coordinate.
    #[error("vertex {vertex} has a coordinate that is not a finite number (NaN or infinity)")]
    NonFinitePosition {
        /// Index of the offending vertex.
        vertex: usize,
    },
    /// A face has fewer than three corners.
    #[error("face {face} has only {len} corner(s), but a face needs at least 3")]
    FaceTooSmall {
        /// Index of the offending face.
        face: usize,
        /// Its number of corners.
        len: usize,
    },
    /// A face refers to a vertex that does not exist.
    #[error(
        "face {face} refers to vertex {index}, but the mesh has only {vertex_count} vertices \
         (numbered from 0)"
    )]
    IndexOutOfRange {
        /// Index of the offending face.
        face: usize,
        /// The vertex index it uses.
        index: u32,
        /// How many vertices the mesh has.
        vertex_count: usize,
    },
    /// There are no faces at all.
    #[error("the mesh has no faces")]
    NoFaces,
    /// More positions or face corners than [`MAX_ELEMENTS`].
    #[error(
        "the mesh is too large: it has {} {what}, more than the limit of {limit}",
        crate::units::count(*count)
    )]
    TooLarge {
        /// What was counted ("positions", "face corners", "faces").
        what: &'static str,
        /// How many there are or would be (`u64::MAX` when the count
        /// saturated, see [`crate::units::count`]).
        count: u64,
        /// The limit.
        limit: usize,
    },
    /// The face sizes given to [`Mesh::from_flat`] do not add up to the
    /// number of indices.
    #[error("the face sizes add up to {expected} corners, but {actual} vertex indices were given")]
    FaceSizesMismatch {
        /// Sum of the face sizes.
        expected: u64,
        /// Number of indices given.
        actual: usize,
    },
    /// A shape generator was given a parameter it cannot use.
    #[error("{parameter} {message}")]
    InvalidParameter {
        /// Name of the parameter.
        parameter: &'static str,
        /// What is wrong with it, e.g. "must be at least 3 (got 2)".
        message: String,
    },
}

/// A polygon mesh with faces of any size.
///
/// Faces are stored as one flat list of corner indices (`face_indices`) and
/// the position where each face starts in it (`face_starts`, one entry more
/// than there are faces, starting at 0).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Mesh {
    positions: Vec<Vec3>,
    face_starts: Vec<u32>,
    face_indices: Vec<u32>,
}

/// One triangle of a face's fan triangulation, see [`Mesh::fan_triangles`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FanTriangle {
    /// The three vertex indices, counter-clockwise like the face.
    pub corners: [u32; 3],
    /// Index of the face this triangle belongs to.
    pub face: u32,
    /// Bit `k` (k = 0, 1, 2) is set when the triangle edge from corner `k` to
    /// corner `(k + 1) % 3` is an edge of the original polygon, not an
    /// internal diagonal of the fan.
    pub edge_mask: u8,
}

/// An axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Aabb {
    /// Smallest coordinates.
    pub min: Vec3,
    /// Largest coordinates.
    pub max: Vec3,
}

impl Aabb {
    /// Centre of the box.
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// Extent of the box along each axis.
    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }

    /// Half the diagonal: the radius of a sphere around [`Aabb::center`] that
    /// contains the box.
    pub fn radius(&self) -> f32 {
        self.size().length() * 0.5
    }

    /// The smallest box containing all `points`; `None` when there are none.
    pub fn from_points(points: &[Vec3]) -> Option<Aabb> {
        let (first, rest) = points.split_first()?;
        let (min, max) = rest
            .iter()
            .fold((*first, *first), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        Some(Aabb { min, max })
    }
}

/// The edges of one face as (from, to) pairs, closing the loop.
pub(crate) fn face_edges(face: &[u32]) -> impl Iterator<Item = (u32, u32)> + '_ {
    let next = face.iter().cycle().skip(1);
    face.iter().copied().zip(next.copied())
}

/// Twice the vector area of a polygon (Newell's method): its direction is
/// the face normal, its length twice the area.
///
/// # Equation
///
/// `N = Σᵢ (pᵢ − p₀) × (pᵢ₊₁ − p₀)`, indices taken modulo the corner count.
/// Subtracting `p₀` does not change the sum but keeps the numbers small.
///
/// `face` is a face of a [`Mesh`] with these `positions`.
#[expect(
    clippy::indexing_slicing,
    reason = "a mesh's corners are below its vertex count (checked when it is built)"
)]
fn newell(positions: &[Vec3], face: &[u32]) -> Vec3 {
    let at = |i: u32| positions[i as usize];
    let Some(&first) = face.first() else {
        return Vec3::ZERO; // No corners, no area (a mesh's faces have three or more).
    };
    let origin = at(first);
    face_edges(face).fold(Vec3::ZERO, |sum, (a, b)| {
        sum + (at(a) - origin).cross(at(b) - origin)
    })
}

impl Mesh {
    /// Builds a mesh from positions and a list of faces (each a list of vertex
    /// indices, counter-clockwise seen from the front).
    ///
    /// Checks, in this order: at most [`MAX_ELEMENTS`] faces, positions and
    /// face corners ([`MeshError::TooLarge`]); every position finite
    /// ([`MeshError::NonFinitePosition`]); at least one face
    /// ([`MeshError::NoFaces`]); then face by face: at least three corners
    /// ([`MeshError::FaceTooSmall`]) and every index smaller than the number
    /// of positions ([`MeshError::IndexOutOfRange`]). The first problem
    /// found is reported.
    pub fn new(positions: Vec<Vec3>, faces: Vec<Vec<u32>>) -> Result<Mesh, MeshError> {
        check_size("faces", faces.len())?;
        // Cannot overflow: the corners are in memory, four bytes each.
        let corners = faces.iter().map(Vec::len).sum();
        check_size("face corners", corners)?;
        let mut face_starts = Vec::with_capacity(faces.len() + 1);
        let mut face_indices = Vec::with_capacity(corners);
        face_starts.push(0);
        for face in faces {
            face_indices.extend_from_slice(&face);
            face_starts.push(face_indices.len() as u32);
        }
        Mesh::from_parts(positions, face_starts, face_indices)
    }

    /// Builds a mesh from flat arrays: face `i` has `face_sizes[i]` corners,
    /// taken one after the other from `indices`.
    ///
    /// Same checks as [`Mesh::new`], plus [`MeshError::FaceSizesMismatch`]
    /// when the sizes do not add up to `indices.len()`.
    pub fn from_flat(
        positions: Vec<Vec3>,
        face_sizes: &[u32],
        indices: Vec<u32>,
    ) -> Result<Mesh, MeshError> {
        check_size("faces", face_sizes.len())?;
        check_size("face corners", indices.len())?;
        let expected: u64 = face_sizes.iter().map(|&n| u64::from(n)).sum();
        if expected != indices.len() as u64 {
            return Err(MeshError::FaceSizesMismatch {
                expected,
                actual: indices.len(),
            });
        }
        let mut face_starts = Vec::with_capacity(face_sizes.len() + 1);
        let mut start = 0u32;
        face_starts.push(start);
        for &n in face_sizes {
            // Cannot overflow: the sum equals indices.len() <= MAX_ELEMENTS.
            start += n;
            face_starts.push(start);
        }
        Mesh::from_parts(positions, face_starts, indices)
    }

    /// Validates and assembles the internal arrays. `face_starts` must be
    /// non-decreasing, start at 0 and end at `face_indices.len()`.
    fn from_parts(
        positions: Vec<Vec3>,
        face_starts: Vec<u32>,
        face_indices: Vec<u32>,
    ) -> Result<Mesh, MeshError> {
        check_size("positions", positions.len())?;
        check_size("face corners", face_indices.len())?;
        if let Some(vertex) = positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NonFinitePosition { vertex });
        }
        let mesh = Mesh {
            positions,
            face_starts,
            face_indices,
        };
        if mesh.face_count() == 0 {
            return Err(MeshError::NoFaces);
        }
        let vertex_count = mesh.positions.len();
        for (face, corners) in mesh.faces().enumerate() {
            if corners.len() < 3 {
                return Err(MeshError::FaceTooSmall {
                    face,
                    len: corners.len(),
                });
            }
            if let Some(&index) = corners.iter().find(|&&i| i as usize >= vertex_count) {
                return Err(MeshError::IndexOutOfRange {
                    face,
                    index,
                    vertex_count,
                });
            }
        }
        Ok(mesh)
    }

    /// The vertex positions.
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// Number of vertices (positions), including any not used by a face.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of faces.
    pub fn face_count(&self) -> usize {
        self.face_starts.len().saturating_sub(1)
    }

    /// Total number of face corners (the sum of all face sizes).
    pub fn corner_count(&self) -> usize {
        self.face_indices.len()
    }

    /// The vertex indices of face `i`, or `None` if there is no such face.
    pub fn face(&self, i: usize) -> Option<&[u32]> {
        let start = *self.face_starts.get(i)? as usize;
        let end = *self.face_starts.get(i + 1)? as usize;
        self.face_indices.get(start..end)
    }

    /// All faces in order, each as its vertex indices.
    #[expect(
        clippy::expect_used,
        reason = "face_starts rises from 0 to face_indices.len() (see Mesh::from_parts)"
    )]
    pub fn faces(&self) -> impl ExactSizeIterator<Item = &[u32]> + '_ {
        self.face_ranges().map(move |(start, end)| {
            self.face_indices
                .get(start as usize..end as usize)
                .expect("each face's corners lie in face_indices")
        })
    }

    /// The number of corners of every face, in order.
    pub fn face_sizes(&self) -> impl ExactSizeIterator<Item = u32> + '_ {
        self.face_ranges().map(|(start, end)| end - start)
    }

    /// Where each face starts and ends in `face_indices`.
    fn face_ranges(&self) -> impl ExactSizeIterator<Item = (u32, u32)> + '_ {
        let starts = self.face_starts.iter().copied();
        starts.clone().zip(starts.skip(1))
    }

    /// Unit normal of every face by Newell's method; the zero vector for a
    /// degenerate face (zero area).
    ///
    /// Newell's method sums cross products around the polygon, so it gives a
    /// sensible average normal even for quads and n-gons that are not flat.
    pub fn face_normals(&self) -> Vec<Vec3> {
        self.faces()
            .map(|f| newell(&self.positions, f).normalize_or_zero())
            .collect()
    }

    /// Area-weighted unit vertex normals: each face adds its normal times its
    /// area to each of its corners. Zero for vertices no face uses (and for
    /// vertices whose faces cancel out).
    #[expect(
        clippy::indexing_slicing,
        reason = "a mesh's corners are below its vertex count (checked when it is built)"
    )]
    pub fn vertex_normals(&self) -> Vec<Vec3> {
        let mut sums = vec![Vec3::ZERO; self.positions.len()];
        for face in self.faces() {
            let weighted = newell(&self.positions, face);
            for &v in face {
                sums[v as usize] += weighted;
            }
        }
        sums.into_iter().map(Vec3::normalize_or_zero).collect()
    }

    /// The bounding box of all positions. For the empty [`Mesh::default`] it
    /// is the single point at the origin.
    pub fn bounding_box(&self) -> Aabb {
        // Only the empty mesh has no positions: every other has a face.
        Aabb::from_points(&self.positions).unwrap_or(Aabb {
            min: Vec3::ZERO,
            max: Vec3::ZERO,
        })
    }

    /// Fan triangulation of every face: face `(v₀, v₁, …, vₙ₋₁)` becomes the
    /// triangles `(v₀, vᵢ, vᵢ₊₁)` for `i = 1 … n−2`, in face order.
    ///
    /// Each triangle records its face and which of its edges are edges of the
    /// polygon (see [`FanTriangle::edge_mask`]), so a wireframe can draw quads
    /// as quads.
    ///
    /// # Equation
    ///
    /// Number of triangles `T = Σ_faces (n − 2)`.
    pub fn fan_triangles(&self) -> Vec<FanTriangle> {
        let count: usize = self
            .face_sizes()
            .map(|n| n.saturating_sub(2) as usize)
            .sum();
        let mut out = Vec::with_capacity(count);
        for (face, corners) in self.faces().enumerate() {
            let Some((&v0, rest)) = corners.split_first() else {
                continue;
            };
            let last = rest.len().saturating_sub(1);
            let pairs = rest.iter().copied().zip(rest.iter().copied().skip(1));
            for (i, (a, b)) in pairs.enumerate() {
                let mut edge_mask = 0b010;
                if i == 0 {
                    edge_mask |= 0b001;
                }
                if i + 1 == last {
                    edge_mask |= 0b100;
                }
                out.push(FanTriangle {
                    corners: [v0, a, b],
                    face: face as u32,
                    edge_mask,
                });
            }
        }
        out
    }

    /// The unique undirected edges `[a, b]` with `a < b`, sorted. An "edge"
    /// from a vertex to itself (a repeated corner in a degenerate face) is
    /// left out.
    pub fn edges(&self) -> Vec<[u32; 2]> {
        let mut edges: Vec<[u32; 2]> = self
            .faces()
            .flat_map(face_edges)
            .filter(|(a, b)| a != b)
            .map(|(a, b)| [a.min(b), a.max(b)])
            .collect();
        edges.sort_unstable();
        edges.dedup();
        edges
    }

    /// A copy with `m` applied to every position (as points, so translation
    /// applies). Faces are unchanged.
    ///
    /// The matrix should be finite and invertible; with a matrix holding NaN
    /// or infinity the positions are not finite any more. Use
    /// [`Mesh::try_transformed`] to have that checked.
    #[must_use]
    pub fn transformed(&self, m: Mat4) -> Mesh {
        Mesh {
            positions: self
                .positions
                .iter()
                .map(|&p| m.transform_point3(p))
                .collect(),
            face_starts: self.face_starts.clone(),
            face_indices: self.face_indices.clone(),
        }
    }

    /// Like [`Mesh::transformed`], but fails with
    /// [`MeshError::NonFinitePosition`] if a transformed position is not
    /// finite.
    pub fn try_transformed(&self, m: Mat4) -> Result<Mesh, MeshError> {
        let mesh = self.transformed(m);
        match mesh.positions.iter().position(|p| !p.is_finite()) {
            Some(vertex) => Err(MeshError::NonFinitePosition { vertex }),
            None => Ok(mesh),
        }
    }

    /// The same faces with reversed winding (front and back swapped). Each
    /// face keeps its first corner: `(v₀, v₁, …, vₙ₋₁)` becomes
    /// `(v₀, vₙ₋₁, …, v₁)`.
    #[must_use]
    pub fn flipped(&self) -> Mesh {
        let mut face_indices = Vec::with_capacity(self.face_indices.len());
        for face in self.faces() {
            if let Some((&first, rest)) = face.split_first() {
                face_indices.push(first);
                face_indices.extend(rest.iter().rev());
            }
        }
        Mesh {
            positions: self.positions.clone(),
            face_starts: self.face_starts.clone(),
            face_indices,
        }
    }
}

fn check_size(what: &'static str, count: usize) -> Result<(), MeshError> {
    if count > MAX_ELEMENTS {
        Err(MeshError::TooLarge {
            what,
            count: count as u64,
            limit: MAX_ELEMENTS,
        })
    } else {
        Ok(())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
pub(crate) mod tests {
    use super::*;

    /// Asserts that two vectors are equal within `eps`, printing both and the
    /// difference otherwise.
    #[track_caller]
    pub(crate) fn assert_vec_close(actual: Vec3, expected: Vec3, eps: f32) {
        let diff = actual - expected;
        assert!(
            diff.abs().max_element() <= eps,
            "expected {expected:?}, got {actual:?} (difference {diff:?}, tolerance {eps})"
        );
    }

    /// Asserts that two numbers are equal within `eps`.
    #[track_caller]
    pub(crate) fn assert_close(actual: f32, expected: f32, eps: f32) {
        let diff = actual - expected;
        assert!(
            diff.abs() <= eps,
            "expected {expected}, got {actual} (difference {diff}, tolerance {eps})"
        );
    }

    fn unit_square_and_triangle() -> Mesh {
        Mesh::new(
            vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(5.0, 5.0, 5.0), // isolated
            ],
            vec![vec![0, 1, 2, 3], vec![1, 4, 2]],
        )
        .unwrap()
    }

    #[test]
    fn new_accepts_valid_mesh_and_exposes_faces() {
        let m = unit_square_and_triangle();
        assert_eq!(m.vertex_count(), 6);
        assert_eq!(m.face_count(), 2);
        assert_eq!(m.corner_count(), 7);
        assert_eq!(m.face(0), Some(&[0, 1, 2, 3][..]));
        assert_eq!(m.face(1), Some(&[1, 4, 2][..]));
        assert_eq!(m.face(2), None);
        let faces: Vec<&[u32]> = m.faces().collect();
        assert_eq!(faces, vec![&[0, 1, 2, 3][..], &[1, 4, 2][..]]);
        assert_eq!(m.faces().len(), 2);
        assert_eq!(m.face_sizes().collect::<Vec<_>>(), vec![4, 3]);
    }

    #[test]
    fn from_flat_matches_new() {
        let a = unit_square_and_triangle();
        let b =
            Mesh::from_flat(a.positions().to_vec(), &[4, 3], vec![0, 1, 2, 3, 1, 4, 2]).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn validation_errors() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        assert_eq!(Mesh::new(p.clone(), vec![]), Err(MeshError::NoFaces));
        assert_eq!(
            Mesh::new(p.clone(), vec![vec![0, 1]]),
            Err(MeshError::FaceTooSmall { face: 0, len: 2 })
        );
        assert_eq!(
            Mesh::new(p.clone(), vec![vec![0, 1, 2], vec![0, 1, 3]]),
            Err(MeshError::IndexOutOfRange {
                face: 1,
                index: 3,
                vertex_count: 3
            })
        );
        assert_eq!(
            Mesh::new(
                vec![Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0), Vec3::Y],
                vec![vec![0, 1, 2]]
            ),
            Err(MeshError::NonFinitePosition { vertex: 1 })
        );
        assert_eq!(
            Mesh::new(
                vec![Vec3::ZERO, Vec3::X, Vec3::splat(f32::INFINITY)],
                vec![vec![0, 1, 2]]
            ),
            Err(MeshError::NonFinitePosition { vertex: 2 })
        );
        assert_eq!(
            Mesh::from_flat(p.clone(), &[3, 3], vec![0, 1, 2]),
            Err(MeshError::FaceSizesMismatch {
                expected: 6,
                actual: 3
            })
        );
        assert_eq!(
            Mesh::from_flat(p, &[0, 3], vec![0, 1, 2]),
            Err(MeshError::FaceTooSmall { face: 0, len: 0 })
        );
    }

    #[test]
    fn too_large_is_refused() {
        assert_eq!(check_size("positions", MAX_ELEMENTS), Ok(()));
        assert_eq!(
            check_size("positions", MAX_ELEMENTS + 1),
            Err(MeshError::TooLarge {
                what: "positions",
                count: MAX_ELEMENTS as u64 + 1,
                limit: MAX_ELEMENTS
            })
        );
        assert_eq!(
            MeshError::TooLarge {
                what: "positions",
                count: 7,
                limit: 5
            }
            .to_string(),
            "the mesh is too large: it has 7 positions, more than the limit of 5"
        );
    }

    #[test]
    fn error_messages_are_plain_words() {
        assert_eq!(
            MeshError::NonFinitePosition { vertex: 12 }.to_string(),
            "vertex 12 has a coordinate that is not a finite number (NaN or infinity)"
        );
        assert_eq!(
            MeshError::FaceTooSmall { face: 3, len: 2 }.to_string(),
            "face 3 has only 2 corner(s), but a face needs at least 3"
        );
    }

    #[test]
    fn face_normals_newell() {
        let m = unit_square_and_triangle();
        let n = m.face_normals();
        assert_eq!(n.len(), 2);
        assert_vec_close(n[0], Vec3::Z, 1e-6);
        assert_vec_close(n[1], Vec3::Z, 1e-6);
        // Degenerate face: all corners on a line.
        let d = Mesh::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0],
            vec![vec![0, 1, 2]],
        )
        .unwrap();
        assert_eq!(d.face_normals(), vec![Vec3::ZERO]);
        assert_eq!(d.vertex_normals(), vec![Vec3::ZERO; 3]);
    }

    #[test]
    fn vertex_normals_are_area_weighted() {
        // Two triangles sharing vertex 0: a big one facing +Z, a small one facing +X.
        let m = Mesh::new(
            vec![
                Vec3::ZERO,
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(0.0, 2.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(0.0, 0.0, 1.0),
            ],
            vec![vec![0, 1, 2], vec![0, 3, 4]],
        )
        .unwrap();
        let n = m.vertex_normals();
        // Areas 2 and 0.5: the weighted sum is (0.5, 0, 2).
        assert_vec_close(n[0], Vec3::new(0.5, 0.0, 2.0).normalize(), 1e-6);
        assert_vec_close(n[1], Vec3::Z, 1e-6);
        assert_vec_close(n[3], Vec3::X, 1e-6);
        let with_isolated = unit_square_and_triangle();
        assert_eq!(with_isolated.vertex_normals()[5], Vec3::ZERO);
    }

    #[test]
    fn bounding_box() {
        let b = unit_square_and_triangle().bounding_box();
        assert_eq!(b.min, Vec3::ZERO);
        assert_eq!(b.max, Vec3::splat(5.0));
        assert_eq!(b.center(), Vec3::splat(2.5));
        assert_eq!(b.size(), Vec3::splat(5.0));
        assert_close(b.radius(), 5.0 * 3f32.sqrt() / 2.0, 1e-6);
        assert_eq!(Aabb::from_points(&[]), None);
        assert_eq!(
            Mesh::default().bounding_box(),
            Aabb {
                min: Vec3::ZERO,
                max: Vec3::ZERO
            }
        );
    }

    #[test]
    fn fan_triangles_mark_polygon_edges() {
        let m = Mesh::new(
            vec![
                Vec3::ZERO,
                Vec3::X,
                Vec3::ONE,
                Vec3::Y,
                Vec3::Z,
                Vec3::NEG_X,
            ],
            vec![vec![0, 1, 2], vec![0, 1, 2, 3], vec![0, 1, 2, 3, 4]],
        )
        .unwrap();
        let t = m.fan_triangles();
        let expect = [
            ([0, 1, 2], 0, 0b111),
            ([0, 1, 2], 1, 0b011),
            ([0, 2, 3], 1, 0b110),
            ([0, 1, 2], 2, 0b011),
            ([0, 2, 3], 2, 0b010),
            ([0, 3, 4], 2, 0b110),
        ];
        assert_eq!(t.len(), expect.len());
        for (tri, (corners, face, mask)) in t.iter().zip(expect) {
            assert_eq!(
                *tri,
                FanTriangle {
                    corners,
                    face,
                    edge_mask: mask
                }
            );
        }
    }

    #[test]
    fn edges_unique_sorted() {
        let m = unit_square_and_triangle();
        assert_eq!(
            m.edges(),
            vec![[0, 1], [0, 3], [1, 2], [1, 4], [2, 3], [2, 4]]
        );
        // Repeated corners do not make self-edges.
        let d = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![vec![0, 0, 1, 2]]).unwrap();
        assert_eq!(d.edges(), vec![[0, 1], [0, 2], [1, 2]]);
    }

    #[test]
    fn transformed_and_flipped() {
        let m = unit_square_and_triangle();
        let t = m.transformed(Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0)));
        assert_eq!(t.positions()[0], Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(t.face(0), m.face(0));
        assert!(
            m.try_transformed(Mat4::from_scale(Vec3::splat(f32::NAN)))
                .is_err()
        );
        let f = m.flipped();
        assert_eq!(f.face(0), Some(&[0, 3, 2, 1][..]));
        assert_vec_close(f.face_normals()[0], Vec3::NEG_Z, 1e-6);
    }

    #[test]
    fn default_mesh_is_empty_and_harmless() {
        let m = Mesh::default();
        assert_eq!(m.face_count(), 0);
        assert_eq!(m.faces().len(), 0);
        assert!(m.fan_triangles().is_empty());
        assert!(m.edges().is_empty());
        assert_eq!(m.face(0), None);
    }
}
