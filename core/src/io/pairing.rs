//! Pairing triangles back into quads.
//!
//! glTF files written by other tools hold only triangles, even when the model
//! was built from quads: each quad was split along one of its diagonals.
//! [`pair_triangles`] undoes that split where it can, so quad-based
//! algorithms (subdivision) can work on such files.
//!
//! # The rule
//!
//! 1. **Candidates.** Two triangles are a candidate pair when they share an
//!    edge that
//!    * is used by exactly these two faces of the whole mesh (faces of any
//!      size count, so an edge a quad also uses, or a non-manifold edge with
//!      three or more faces, is never paired across),
//!    * runs in opposite directions in the two (`a → b` in one, `b → a` in
//!      the other: consistently oriented), and
//!    * the two corners opposite it are different vertices, so the quad has
//!      four distinct corners.
//! 2. **The quad.** The corners of the lower-numbered triangle are kept in
//!    their order, and the far corner `d` of the other triangle is inserted
//!    between the ends of the shared edge: `(x₀, x₁, x₂)` sharing `x₁ → x₂`
//!    with `(x₂, x₁, d)` becomes `(x₀, x₁, d, x₂)`. The quad keeps the
//!    triangles' counter-clockwise orientation, and the shared edge is its
//!    diagonal.
//! 3. **Rejected pairs.** A candidate is dropped when its quad is
//!    * degenerate: an edge of zero length, or a triangle whose doubled area
//!      is at most [`DEGENERATE_AREA_RATIO`] times its longest edge squared,
//!    * strongly non-planar: the angle between the two triangles' normals
//!      (the dihedral angle, 0 for a flat quad) is above
//!      [`MAX_DIHEDRAL_DEGREES`] (40°),
//!    * non-convex or nearly so: a corner that turns the wrong way around
//!      the quad's normal (the sum of the two triangle normals), or a corner
//!      angle of [`MAX_CORNER_DEGREES`] (175°) or more.
//! 4. **Quality.** Each remaining candidate is scored (lower is better)
//!
//!    `score = Σᵢ |θᵢ − 90°| + φ`   (in radians),
//!
//!    with `θᵢ` the quad's four corner angles and `φ` the dihedral angle: a
//!    flat rectangle scores 0, a flat 45°/135° parallelogram scores π.
//! 5. **Greedy choice.** Candidates are taken best first, sorted by score,
//!    then by the lower and then the higher face index (so the result is
//!    deterministic); a candidate is taken when neither triangle is in a
//!    pair yet. The quad takes the place of the lower-numbered triangle in
//!    the face list; the other triangle's place closes up. All other faces
//!    keep their order and corners.
//!
//! A quad mesh triangulated along either diagonal of each quad comes back
//! as exactly its quads when every true pair scores better than every wrong
//! one: a wrong pair joins two triangles across an edge of the original
//! quads, which gives a sharp fold, a 180° corner or a skewed quad, while a
//! true pair gives back the original, near-rectangular and flat quad.
//!
//! Quads far from rectangles cannot always be told apart from the wrong
//! pairs by their shape alone: a 60°/120° rhombus split along its short
//! diagonal is two equilateral triangles, and any two neighbouring
//! triangles of that tiling make the same rhombus. Such meshes (for example
//! the sectors around a vertex of valence 3, or of valence 6 and more, in
//! [`crate::shapes::extraordinary_patch`]) come back with some wrong quads
//! and some triangles left over.
//!
//! Because the greedy pass looks at every candidate, no two triangles that
//! are left unpaired could have been paired: running the pairing again on
//! its own output makes no more quads.
//!
//! Cost: `O(n log n)` in the number of face corners (one sort of the edges,
//! one of the candidates).

use glam::DVec3;

use crate::mesh::Mesh;

/// Largest angle between the two triangles' normals, in degrees, for their
/// pair to become a quad.
pub const MAX_DIHEDRAL_DEGREES: f64 = 40.0;

/// Corner angles of the quad must be smaller than this, in degrees; larger
/// ones mean the quad is (nearly) a triangle or not convex.
pub const MAX_CORNER_DEGREES: f64 = 175.0;

/// A triangle is degenerate when twice its area is at most this fraction of
/// its longest edge squared, that is when its height over the longest edge
/// is at most a millionth of that edge, or when that edge has length zero.
pub const DEGENERATE_AREA_RATIO: f64 = 1e-6;

/// Result of pairing.
#[derive(Debug, Clone)]
pub struct Paired {
    /// The mesh with every chosen pair merged into one quad; positions are
    /// unchanged.
    pub mesh: Mesh,
    /// How many quads were made, each from two triangles.
    pub quads_made: usize,
    /// How many triangles of the input are still triangles.
    pub unpaired_triangles: usize,
}

/// One directed edge of a face, keyed by its undirected vertex pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct EdgeUse {
    /// `min << 32 | max` of the two vertex indices.
    key: u64,
    /// The face using the edge (faces are at most
    /// [`crate::mesh::MAX_ELEMENTS`], so they fit in `u32`).
    face: u32,
    /// The corner of the face where the edge starts.
    corner: u32,
    /// Whether the edge runs from the smaller vertex index to the larger.
    forward: bool,
}

/// A pair of triangles that may become a quad.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    /// See the module documentation; lower is better.
    score: f64,
    /// The lower face index.
    first: u32,
    /// The higher face index.
    second: u32,
    /// The merged quad, in the first triangle's vertex order.
    quad: [u32; 4],
}

/// Merges pairs of triangles that share an edge into quads, best pairs first,
/// following the rule in the module documentation. Faces that are not
/// triangles are kept as they are, and so is every triangle that is not
/// paired. Never fails: a mesh without any pair comes back unchanged.
#[expect(
    clippy::indexing_slicing,
    clippy::expect_used,
    reason = "candidates pair faces of this mesh (numbered below face_count), and its faces \
              with the quads made of their corners form a valid mesh again"
)]
pub fn pair_triangles(mesh: &Mesh) -> Paired {
    let triangle_count = mesh.face_sizes().filter(|&n| n == 3).count();
    let mut candidates = candidates(mesh);
    if candidates.is_empty() {
        return Paired {
            mesh: mesh.clone(),
            quads_made: 0,
            unpaired_triangles: triangle_count,
        };
    }
    // (first, second) is unique per candidate (two triangles sharing two
    // edges have the same far corner and are refused), so the order is total.
    candidates.sort_unstable_by(|a, b| {
        a.score
            .total_cmp(&b.score)
            .then(a.first.cmp(&b.first))
            .then(a.second.cmp(&b.second))
    });

    let face_count = mesh.face_count();
    let mut taken = vec![false; face_count];
    let mut quad_at: Vec<Option<[u32; 4]>> = vec![None; face_count];
    let mut quads_made = 0;
    for candidate in candidates {
        let first = candidate.first as usize;
        let second = candidate.second as usize;
        if taken[first] || taken[second] {
            continue;
        }
        taken[first] = true;
        taken[second] = true;
        quad_at[first] = Some(candidate.quad);
        quads_made += 1;
    }

    let mut sizes = Vec::with_capacity(face_count - quads_made);
    let mut indices = Vec::with_capacity(mesh.corner_count() - 2 * quads_made);
    for ((face, &taken), quad) in mesh.faces().zip(&taken).zip(&quad_at) {
        match quad {
            Some(quad) => {
                sizes.push(4);
                indices.extend_from_slice(quad);
            }
            // The second triangle of a pair: it lives on in the quad.
            None if taken => {}
            None => {
                sizes.push(face.len() as u32);
                indices.extend_from_slice(face);
            }
        }
    }
    let paired = Mesh::from_flat(mesh.positions().to_vec(), &sizes, indices)
        .expect("the faces are the input's, or quads of its corners");
    Paired {
        mesh: paired,
        quads_made,
        unpaired_triangles: triangle_count - 2 * quads_made,
    }
}

/// Every candidate pair of the mesh that passes the checks, unsorted.
fn candidates(mesh: &Mesh) -> Vec<Candidate> {
    let mut uses = Vec::with_capacity(mesh.corner_count());
    for (face, corners) in mesh.faces().enumerate() {
        let next = corners.iter().cycle().skip(1);
        for (corner, (&a, &b)) in corners.iter().zip(next).enumerate() {
            if a == b {
                continue;
            }
            uses.push(EdgeUse {
                key: (u64::from(a.min(b)) << 32) | u64::from(a.max(b)),
                face: face as u32,
                corner: corner as u32,
                forward: a < b,
            });
        }
    }
    uses.sort_unstable();
    uses.chunk_by(|a, b| a.key == b.key)
        .filter_map(|group| match *group {
            [one, other] if one.face != other.face && one.forward != other.forward => {
                // Sorted by face within the key, so `one` has the lower face.
                candidate(mesh, one, other)
            }
            _ => None,
        })
        .collect()
}

/// The candidate made by the triangles of `first` and `second` (lower face
/// first) across their shared edge, or `None` if either is not a triangle
/// or the quad is refused.
#[expect(
    clippy::indexing_slicing,
    clippy::expect_used,
    reason = "edge uses name faces of this mesh, and a mesh's corners are below its vertex count"
)]
fn candidate(mesh: &Mesh, first: EdgeUse, second: EdgeUse) -> Option<Candidate> {
    let triangle = |edge: EdgeUse| -> Option<[u32; 3]> {
        let face = mesh
            .face(edge.face as usize)
            .expect("edge uses are made from the mesh's own faces");
        face.try_into().ok()
    };
    let (t1, t2) = (triangle(first)?, triangle(second)?);
    let k = first.corner;
    // In t1 the shared edge is s → e and c is the far corner; in t2 it runs
    // e → s and d is the far corner.
    let [s, e, c] = from_corner(t1, k);
    let [_, _, d] = from_corner(t2, second.corner);
    if d == c || d == s || d == e || c == s || c == e {
        return None;
    }
    let at = |i: u32| mesh.positions()[i as usize].as_dvec3();
    let score = quad_score([at(s), at(d), at(e), at(c)])?;
    // Insert d between s and e, keeping t1's first corner first.
    let quad = match k {
        0 => [s, d, e, c],
        1 => [c, s, d, e],
        _ => [e, c, s, d],
    };
    Some(Candidate {
        score,
        first: first.face,
        second: second.face,
        quad,
    })
}

/// The triangle's corners starting at corner `k` (0, 1 or 2), in order.
fn from_corner([a, b, c]: [u32; 3], k: u32) -> [u32; 3] {
    match k % 3 {
        0 => [a, b, c],
        1 => [b, c, a],
        _ => [c, a, b],
    }
}

/// The score of the quad `[s, d, e, c]` made of the triangles `(s, e, c)`
/// and `(e, s, d)`, or `None` if it is refused (see the module
/// documentation).
fn quad_score(quad: [DVec3; 4]) -> Option<f64> {
    let [s, d, e, c] = quad;
    let n1 = triangle_normal(s, e, c)?;
    let n2 = triangle_normal(e, s, d)?;
    let dihedral = n1.cross(n2).length().atan2(n1.dot(n2));
    // Any NaN makes the score NaN, refused at the end.
    if dihedral > MAX_DIHEDRAL_DEGREES.to_radians() {
        return None;
    }
    let normal = n1 + n2;
    let max_corner = MAX_CORNER_DEGREES.to_radians();
    let mut deviation = 0.0;
    for (prev, here, next) in [(c, s, d), (s, d, e), (d, e, c), (e, c, s)] {
        let out = next - here;
        let back = prev - here;
        let turn = out.cross(back);
        if turn.dot(normal) <= 0.0 {
            return None;
        }
        let angle = turn.length().atan2(out.dot(back));
        if angle >= max_corner {
            return None;
        }
        deviation += (angle - std::f64::consts::FRAC_PI_2).abs();
    }
    let score = deviation + dihedral;
    score.is_finite().then_some(score)
}

/// The unit normal of the counter-clockwise triangle `(a, b, c)`, or `None`
/// if it is degenerate.
fn triangle_normal(a: DVec3, b: DVec3, c: DVec3) -> Option<DVec3> {
    let doubled_area = (b - a).cross(c - a);
    let longest_squared = (b - a)
        .length_squared()
        .max((c - b).length_squared())
        .max((a - c).length_squared());
    let area = doubled_area.length();
    let sound = longest_squared > 0.0
        && longest_squared.is_finite()
        && area.is_finite()
        && area > DEGENERATE_AREA_RATIO * longest_squared;
    sound.then(|| doubled_area / area)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::indexing_slicing)]
mod tests {
    use glam::Vec3;
    use proptest::prelude::*;

    use super::*;
    use crate::shapes;

    /// The faces of `mesh`, each rotated to start at its smallest index, sorted.
    fn canonical_faces(mesh: &Mesh) -> Vec<Vec<u32>> {
        let mut faces: Vec<Vec<u32>> = mesh
            .faces()
            .map(|f| {
                let start = f
                    .iter()
                    .enumerate()
                    .min_by_key(|&(_, v)| *v)
                    .map_or(0, |(i, _)| i);
                let mut f = f.to_vec();
                f.rotate_left(start);
                f
            })
            .collect();
        faces.sort();
        faces
    }

    /// Splits every quad of `mesh` into two triangles, along the diagonal
    /// from corner 0 to corner 2 when `along_02(face)`, else along 1–3.
    fn triangulate(mesh: &Mesh, along_02: impl Fn(usize) -> bool) -> Mesh {
        let mut faces = Vec::new();
        for (i, f) in mesh.faces().enumerate() {
            let [a, b, c, d] = <[u32; 4]>::try_from(f).unwrap();
            if along_02(i) {
                faces.push(vec![a, b, c]);
                faces.push(vec![a, c, d]);
            } else {
                faces.push(vec![a, b, d]);
                faces.push(vec![b, c, d]);
            }
        }
        Mesh::new(mesh.positions().to_vec(), faces).unwrap()
    }

    /// A small hash, for a diagonal choice that looks random.
    fn scrambled(i: usize) -> bool {
        (i.wrapping_mul(2_654_435_761) >> 7).is_multiple_of(2)
    }

    /// A named choice of diagonal per face, see [`triangulate`].
    type Pattern = (&'static str, fn(usize) -> bool);

    /// Triangulates `quads` along several diagonal patterns and checks that
    /// pairing gives back exactly the same quads.
    #[track_caller]
    fn round_trip(quads: &Mesh, what: &str) {
        let expected = canonical_faces(quads);
        let patterns: [Pattern; 4] = [
            ("0-2", |_| true),
            ("1-3", |_| false),
            ("alternating", |i| i.is_multiple_of(2)),
            ("scrambled", scrambled),
        ];
        for (name, along_02) in patterns {
            let triangles = triangulate(quads, along_02);
            let paired = pair_triangles(&triangles);
            assert_eq!(paired.quads_made, quads.face_count(), "{what}, {name}");
            assert_eq!(paired.unpaired_triangles, 0, "{what}, {name}");
            assert_eq!(canonical_faces(&paired.mesh), expected, "{what}, {name}");
            assert_eq!(paired.mesh.positions(), quads.positions(), "{what}, {name}");
        }
    }

    #[test]
    fn triangulated_quad_meshes_pair_back_exactly() {
        round_trip(&shapes::cube(), "cube");
        for (n, m) in [(1, 1), (1, 5), (3, 2), (8, 8), (16, 5)] {
            round_trip(&shapes::grid(n, m).unwrap(), &format!("grid({n}, {m})"));
        }
        for (big, small, r1, r2) in [
            (3, 3, 1.0, 0.4),
            (7, 5, 2.0, 0.5),
            (24, 12, 1.0, 0.4),
            (48, 24, 1.0, 0.4),
        ] {
            let torus = shapes::torus(big, small, r1, r2).unwrap();
            round_trip(&torus, &format!("torus({big}, {small}, {r1}, {r2})"));
        }
    }

    #[test]
    fn other_generated_quad_meshes_pair_back_exactly() {
        round_trip(&shapes::icosahedron_quads(), "icosahedron_quads");
        // Valence 3 and 6 or more are not recoverable: their sectors are
        // rhombi far from rectangles (see the module documentation).
        for (valence, rings) in [(4, 3), (5, 1), (5, 3)] {
            let patch = shapes::extraordinary_patch(valence, rings).unwrap();
            round_trip(&patch, &format!("extraordinary_patch({valence}, {rings})"));
        }
    }

    #[test]
    fn from_corner_rotates_the_triangle() {
        assert_eq!(from_corner([7, 8, 9], 0), [7, 8, 9]);
        assert_eq!(from_corner([7, 8, 9], 1), [8, 9, 7]);
        assert_eq!(from_corner([7, 8, 9], 2), [9, 7, 8]);
    }

    #[test]
    fn quad_keeps_first_triangle_order() {
        // The quad (0, 1, 2, 3) split along 0–2 and along 1–3.
        let square = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        for (faces, expected) in [
            (vec![vec![0, 1, 2], vec![0, 2, 3]], [0, 1, 2, 3]),
            (vec![vec![0, 2, 3], vec![0, 1, 2]], [0, 1, 2, 3]),
            (vec![vec![2, 3, 0], vec![1, 2, 0]], [2, 3, 0, 1]),
            (vec![vec![0, 1, 3], vec![1, 2, 3]], [0, 1, 2, 3]),
            (vec![vec![3, 0, 1], vec![2, 3, 1]], [3, 0, 1, 2]),
        ] {
            let mesh = Mesh::new(square.clone(), faces.clone()).unwrap();
            let paired = pair_triangles(&mesh);
            assert_eq!(paired.quads_made, 1, "{faces:?}");
            assert_eq!(paired.mesh.face_count(), 1, "{faces:?}");
            assert_eq!(paired.mesh.face(0), Some(&expected[..]), "{faces:?}");
        }
    }

    /// The convex polyhedron on `corners` whose faces are the triangles with
    /// all three sides of length `side`, oriented outwards.
    fn regular_polyhedron(corners: &[Vec3], side: f32) -> Mesh {
        let n = corners.len() as u32;
        let is_side = |a: u32, b: u32| {
            ((corners[a as usize] - corners[b as usize]).length() - side).abs() < 1e-4
        };
        let mut faces = Vec::new();
        for a in 0..n {
            for b in a + 1..n {
                for c in b + 1..n {
                    if is_side(a, b) && is_side(b, c) && is_side(c, a) {
                        let [pa, pb, pc] = [a, b, c].map(|i| corners[i as usize]);
                        let outwards = (pb - pa).cross(pc - pa).dot(pa + pb + pc) > 0.0;
                        faces.push(if outwards {
                            vec![a, b, c]
                        } else {
                            vec![a, c, b]
                        });
                    }
                }
            }
        }
        Mesh::new(corners.to_vec(), faces).unwrap()
    }

    #[test]
    fn no_pairs_across_sharp_edges_of_platonic_solids() {
        let tetrahedron = regular_polyhedron(
            &[
                Vec3::new(1.0, 1.0, 1.0),
                Vec3::new(1.0, -1.0, -1.0),
                Vec3::new(-1.0, 1.0, -1.0),
                Vec3::new(-1.0, -1.0, 1.0),
            ],
            8f32.sqrt(),
        );
        let octahedron = regular_polyhedron(
            &[
                Vec3::X,
                Vec3::NEG_X,
                Vec3::Y,
                Vec3::NEG_Y,
                Vec3::Z,
                Vec3::NEG_Z,
            ],
            2f32.sqrt(),
        );
        let phi = f32::midpoint(1.0, 5f32.sqrt());
        let mut ico = Vec::new();
        for s in [-1.0, 1.0] {
            for t in [-phi, phi] {
                ico.extend([
                    Vec3::new(0.0, s, t),
                    Vec3::new(s, t, 0.0),
                    Vec3::new(t, 0.0, s),
                ]);
            }
        }
        let icosahedron = regular_polyhedron(&ico, 2.0);
        // Angles between neighbouring face normals: 109.5° (tetrahedron),
        // 70.5° (octahedron), 41.8° (icosahedron), all above 40°.
        for (mesh, faces, what) in [
            (tetrahedron, 4, "tetrahedron"),
            (octahedron, 8, "octahedron"),
            (icosahedron, 20, "icosahedron"),
        ] {
            assert_eq!(mesh.face_count(), faces, "{what}");
            assert_eq!(mesh.edges().len(), faces * 3 / 2, "{what} is closed");
            let paired = pair_triangles(&mesh);
            assert_eq!(paired.quads_made, 0, "{what}");
            assert_eq!(paired.unpaired_triangles, faces, "{what}");
            assert_eq!(paired.mesh, mesh, "{what}");
        }
    }

    #[test]
    fn folds_flat_enough_are_paired_sharper_ones_are_not() {
        // Two right triangles on the unit square, the second one folded up
        // about the diagonal by `angle` degrees.
        for (angle, pairs) in [(0.0f32, 1), (30.0, 1), (39.0, 1), (41.0, 0), (90.0, 0)] {
            let (sin, cos) = angle.to_radians().sin_cos();
            // Fold about the diagonal from (1, 0, 0) to (0, 1, 0).
            let axis = Vec3::new(-1.0, 1.0, 0.0).normalize();
            let mid = Vec3::new(0.5, 0.5, 0.0);
            let corner = Vec3::new(1.0, 1.0, 0.0) - mid;
            let folded = mid + corner * cos + axis.cross(corner) * sin;
            let mesh = Mesh::new(
                vec![Vec3::ZERO, Vec3::X, folded, Vec3::Y],
                vec![vec![0, 1, 3], vec![1, 2, 3]],
            )
            .unwrap();
            let paired = pair_triangles(&mesh);
            assert_eq!(paired.quads_made, pairs, "fold {angle}°");
            assert_eq!(paired.unpaired_triangles, 2 - 2 * pairs, "fold {angle}°");
        }
    }

    /// A zig-zag strip: bottom corners 0, 2, 4, … at (i, 0), top corners 1,
    /// 3, … at (i, 1).
    fn strip(triangles: Vec<Vec<u32>>) -> Mesh {
        let positions = (0..8)
            .map(|i| Vec3::new((i / 2) as f32, (i % 2) as f32, 0.0))
            .collect();
        Mesh::new(positions, triangles).unwrap()
    }

    #[test]
    fn odd_strip_leaves_one_triangle() {
        // The squares (0, 2, 3, 1) and (2, 4, 5, 3), each split along a
        // diagonal, then half of the next square.
        let mesh = strip(vec![
            vec![0, 2, 3],
            vec![0, 3, 1],
            vec![2, 4, 3],
            vec![4, 5, 3],
            vec![4, 6, 5],
        ]);
        let paired = pair_triangles(&mesh);
        assert_eq!(paired.quads_made, 2);
        assert_eq!(paired.unpaired_triangles, 1);
        assert_eq!(paired.mesh.face_count(), 3);
        assert_eq!(paired.mesh.face(0), Some(&[0, 2, 3, 1][..]));
        assert_eq!(paired.mesh.face(1), Some(&[2, 4, 5, 3][..]));
        assert_eq!(paired.mesh.face(2), Some(&[4, 6, 5][..]));
    }

    #[test]
    fn three_triangles_pair_the_square_not_the_parallelogram() {
        // The middle triangle (1, 2, 3) can make the square (0, 2, 3, 1)
        // with (0, 2, 1) or the 45°/135° parallelogram (1, 2, 4, 3) with
        // (3, 2, 4). The square wins whatever the face order.
        let triangles = [vec![0, 2, 1], vec![1, 2, 3], vec![3, 2, 4]];
        for order in [[0, 1, 2], [2, 1, 0], [1, 2, 0]] {
            let mesh = strip(order.iter().map(|&i| triangles[i].clone()).collect());
            let paired = pair_triangles(&mesh);
            assert_eq!(paired.quads_made, 1, "{order:?}");
            assert_eq!(paired.unpaired_triangles, 1, "{order:?}");
            let faces = canonical_faces(&paired.mesh);
            assert_eq!(faces, vec![vec![0, 2, 3, 1], vec![2, 4, 3]], "{order:?}");
        }
        // Alone, the parallelogram is paired.
        let mesh = strip(vec![triangles[1].clone(), triangles[2].clone()]);
        let paired = pair_triangles(&mesh);
        assert_eq!(paired.mesh.face(0), Some(&[1, 2, 4, 3][..]));
    }

    #[test]
    fn existing_quads_and_ngons_are_kept() {
        // A quad, a triangulated quad next to it, a lone triangle sharing an
        // edge with the first quad, and a pentagon.
        let mut positions: Vec<Vec3> = (0..8)
            .map(|i| Vec3::new((i / 2) as f32, (i % 2) as f32, 0.0))
            .collect();
        positions.extend([Vec3::new(0.5, -1.0, 0.0), Vec3::new(10.0, 0.0, 0.0)]);
        let faces = vec![
            vec![0, 2, 3, 1],
            vec![2, 4, 5],
            vec![2, 5, 3],
            vec![0, 8, 2],
            vec![4, 6, 7, 5, 9],
        ];
        let mesh = Mesh::new(positions, faces).unwrap();
        let paired = pair_triangles(&mesh);
        assert_eq!(paired.quads_made, 1);
        assert_eq!(paired.unpaired_triangles, 1);
        let out: Vec<&[u32]> = paired.mesh.faces().collect();
        assert_eq!(
            out,
            vec![
                &[0, 2, 3, 1][..],
                &[2, 4, 5, 3][..],
                &[0, 8, 2][..],
                &[4, 6, 7, 5, 9][..],
            ]
        );
    }

    #[test]
    fn non_manifold_edge_is_not_paired_across() {
        // Two flat triangles on the edge 0–1 would pair; a third one on the
        // same edge makes it non-manifold.
        let positions = vec![
            Vec3::ZERO,
            Vec3::Y,
            Vec3::new(1.0, 0.5, 0.0),
            Vec3::new(-1.0, 0.5, 0.0),
            Vec3::new(-1.0, 0.5, 0.2),
        ];
        let two = Mesh::new(positions.clone(), vec![vec![0, 2, 1], vec![1, 3, 0]]).unwrap();
        assert_eq!(pair_triangles(&two).quads_made, 1);
        let three =
            Mesh::new(positions, vec![vec![0, 2, 1], vec![1, 3, 0], vec![1, 4, 0]]).unwrap();
        let paired = pair_triangles(&three);
        assert_eq!(paired.quads_made, 0);
        assert_eq!(paired.unpaired_triangles, 3);
        assert_eq!(paired.mesh, three);
    }

    #[test]
    fn inconsistent_and_degenerate_pairs_are_refused() {
        let square = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let refused = [
            // The shared edge 0–2 runs the same way in both (one is flipped).
            vec![vec![0, 1, 2], vec![0, 2, 3].into_iter().rev().collect()],
            // The same triangle twice, once each way round.
            vec![vec![0, 1, 2], vec![0, 2, 1]],
            // A repeated corner.
            vec![vec![0, 1, 1], vec![1, 0, 3]],
        ];
        for faces in refused {
            let mesh = Mesh::new(square.clone(), faces.clone()).unwrap();
            let paired = pair_triangles(&mesh);
            assert_eq!(paired.quads_made, 0, "{faces:?}");
            assert_eq!(paired.unpaired_triangles, 2, "{faces:?}");
        }
        // Collinear corners (a 180° quad corner) and coincident points.
        let line = vec![Vec3::ZERO, Vec3::X, Vec3::new(2.0, 0.0, 0.0), Vec3::Y];
        let mesh = Mesh::new(line, vec![vec![0, 1, 3], vec![1, 2, 3]]).unwrap();
        assert_eq!(pair_triangles(&mesh).quads_made, 0);
        let doubled = vec![Vec3::ZERO, Vec3::X, Vec3::X, Vec3::Y];
        let mesh = Mesh::new(doubled, vec![vec![0, 1, 3], vec![1, 2, 3]]).unwrap();
        assert_eq!(pair_triangles(&mesh).quads_made, 0);
        // A dart (non-convex): the shared edge lies outside the quad.
        let dart = vec![
            Vec3::ZERO,
            Vec3::new(2.0, 1.0, 0.0),
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::new(1.0, 2.0, 0.0),
        ];
        let mesh = Mesh::new(dart, vec![vec![0, 1, 2], vec![2, 3, 0]]).unwrap();
        assert_eq!(pair_triangles(&mesh).quads_made, 0);
    }

    #[test]
    fn empty_mesh_stays_empty() {
        let paired = pair_triangles(&Mesh::default());
        assert_eq!(paired.mesh, Mesh::default());
        assert_eq!((paired.quads_made, paired.unpaired_triangles), (0, 0));
    }

    /// Whether `triangle` is `face` itself, or `face` with one corner taken
    /// out, up to rotation.
    fn lives_on_in(triangle: &[u32], face: &[u32]) -> bool {
        let rotations_of = |f: &[u32]| -> Vec<Vec<u32>> {
            (0..f.len())
                .map(|r| {
                    let mut f = f.to_vec();
                    f.rotate_left(r);
                    f
                })
                .collect()
        };
        match face.len() {
            3 => face == triangle,
            4 => (0..4).any(|skip| {
                let rest: Vec<u32> = face
                    .iter()
                    .enumerate()
                    .filter(|&(i, _)| i != skip)
                    .map(|(_, &v)| v)
                    .collect();
                rotations_of(&rest).iter().any(|r| r == triangle)
            }),
            _ => false,
        }
    }

    fn soup() -> impl Strategy<Value = Mesh> {
        (3u32..8).prop_flat_map(|vertices| {
            let coordinate = -2i8..=2;
            let position = (coordinate.clone(), coordinate.clone(), coordinate)
                .prop_map(|(x, y, z)| Vec3::new(f32::from(x), f32::from(y), f32::from(z)));
            let triangle = prop::array::uniform3(0..vertices);
            (
                prop::collection::vec(position, vertices as usize),
                prop::collection::vec(triangle, 1..16),
            )
                .prop_map(|(positions, triangles)| {
                    Mesh::new(positions, triangles.into_iter().map(Vec::from).collect()).unwrap()
                })
        })
    }

    proptest! {
        #[test]
        fn random_soups_keep_every_triangle(mesh in soup()) {
            let paired = pair_triangles(&mesh);
            let out = &paired.mesh;
            let triangles = mesh.face_count();
            prop_assert_eq!(out.face_count(), paired.quads_made + paired.unpaired_triangles);
            prop_assert_eq!(triangles, 2 * paired.quads_made + paired.unpaired_triangles);
            prop_assert_eq!(out.corner_count(), mesh.corner_count() - 2 * paired.quads_made);
            prop_assert_eq!(out.positions(), mesh.positions());
            prop_assert_eq!(out.face_sizes().filter(|&n| n == 4).count(), paired.quads_made);
            for quad in out.faces().filter(|f| f.len() == 4) {
                let mut corners = quad.to_vec();
                corners.sort_unstable();
                corners.dedup();
                prop_assert_eq!(corners.len(), 4, "quad {:?}", quad);
            }
            for triangle in mesh.faces() {
                prop_assert!(
                    out.faces().any(|f| lives_on_in(triangle, f)),
                    "triangle {:?} lost in {:?}", triangle, out
                );
            }
            // Deterministic, and nothing more to pair in the result.
            prop_assert_eq!(&pair_triangles(&mesh).mesh, out);
            prop_assert_eq!(pair_triangles(out).quads_made, 0);
        }

        #[test]
        fn random_quad_splits_pair_back(
            n in 1u32..6,
            m in 1u32..6,
            seed in any::<u64>(),
        ) {
            let quads = shapes::grid(n, m).unwrap();
            let choose = |i: usize| (seed >> (i % 64)) & 1 == 0;
            let paired = pair_triangles(&triangulate(&quads, choose));
            prop_assert_eq!(paired.unpaired_triangles, 0);
            prop_assert_eq!(canonical_faces(&paired.mesh), canonical_faces(&quads));
        }
    }
}
