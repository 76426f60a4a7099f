//! Counting what a mesh is made of: vertices, edges, faces, boundary and
//! non-manifold edges, the Euler characteristic and vertex valences.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::mesh::{Aabb, Mesh, face_edges};

/// Summary numbers of a [`Mesh`], as shown in the app's statistics panel.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeshStats {
    /// Number of vertices (positions), including isolated ones.
    pub vertices: usize,
    /// Number of distinct undirected edges.
    pub edges: usize,
    /// Number of faces.
    pub faces: usize,
    /// Faces with 3 corners.
    pub triangles: usize,
    /// Faces with 4 corners.
    pub quads: usize,
    /// Faces with 5 or more corners.
    pub ngons: usize,
    /// Edges used by exactly one face (the mesh is open there).
    pub boundary_edges: usize,
    /// Edges used by three or more faces (not a surface there).
    pub non_manifold_edges: usize,
    /// Vertices that no face uses.
    pub isolated_vertices: usize,
    /// `V − E + F`.
    pub euler_characteristic: i64,
    /// Bounding box of all positions.
    pub bounding_box: Aabb,
    /// Valence (number of distinct edge neighbours) → number of vertices with
    /// that valence. Isolated vertices count as valence 0. A `BTreeMap` so the
    /// JSON output is ordered.
    pub valence_histogram: BTreeMap<usize, usize>,
}

impl MeshStats {
    /// Computes the statistics of `mesh`.
    ///
    /// An edge used twice by the same face counts as two uses. A face corner
    /// repeated right after itself (a degenerate face) makes no edge.
    ///
    /// # Equation
    ///
    /// Euler characteristic `χ = V − E + F`; for a closed orientable surface
    /// of genus `g`, `χ = 2 − 2g` (sphere 2, torus 0); a disk has `χ = 1`.
    #[expect(
        clippy::indexing_slicing,
        reason = "a mesh's corners are below its vertex count (checked when it is built), and \
                  chunk_by never yields an empty run"
    )]
    pub fn of(mesh: &Mesh) -> MeshStats {
        let mut triangles = 0;
        let mut quads = 0;
        let mut ngons = 0;
        let mut used = vec![false; mesh.vertex_count()];
        let mut uses: Vec<[u32; 2]> = Vec::with_capacity(mesh.corner_count());
        for face in mesh.faces() {
            match face.len() {
                3 => triangles += 1,
                4 => quads += 1,
                n if n > 4 => ngons += 1,
                _ => {}
            }
            for &v in face {
                used[v as usize] = true;
            }
            uses.extend(
                face_edges(face)
                    .filter(|(a, b)| a != b)
                    .map(|(a, b)| [a.min(b), a.max(b)]),
            );
        }
        uses.sort_unstable();

        let mut edges = 0;
        let mut boundary_edges = 0;
        let mut non_manifold_edges = 0;
        let mut valence = vec![0usize; mesh.vertex_count()];
        for run in uses.chunk_by(|a, b| a == b) {
            let [a, b] = run[0];
            edges += 1;
            match run.len() {
                1 => boundary_edges += 1,
                n if n >= 3 => non_manifold_edges += 1,
                _ => {}
            }
            valence[a as usize] += 1;
            valence[b as usize] += 1;
        }

        let mut valence_histogram = BTreeMap::new();
        for v in valence {
            *valence_histogram.entry(v).or_insert(0) += 1;
        }
        let vertices = mesh.vertex_count();
        let faces = mesh.face_count();
        MeshStats {
            vertices,
            edges,
            faces,
            triangles,
            quads,
            ngons,
            boundary_edges,
            non_manifold_edges,
            isolated_vertices: used.iter().filter(|u| !**u).count(),
            euler_characteristic: vertices as i64 - edges as i64 + faces as i64,
            bounding_box: mesh.bounding_box(),
            valence_histogram,
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::shapes;
    use glam::Vec3;

    fn hist(pairs: &[(usize, usize)]) -> BTreeMap<usize, usize> {
        pairs.iter().copied().collect()
    }

    #[test]
    fn cube() {
        let s = MeshStats::of(&shapes::cube());
        assert_eq!(s.vertices, 8);
        assert_eq!(s.edges, 12);
        assert_eq!(s.faces, 6);
        assert_eq!(s.quads, 6);
        assert_eq!(s.triangles, 0);
        assert_eq!(s.ngons, 0);
        assert_eq!(s.boundary_edges, 0);
        assert_eq!(s.non_manifold_edges, 0);
        assert_eq!(s.isolated_vertices, 0);
        assert_eq!(s.euler_characteristic, 2);
        assert_eq!(s.valence_histogram, hist(&[(3, 8)]));
        assert_eq!(s.bounding_box.min, Vec3::splat(-1.0));
        assert_eq!(s.bounding_box.max, Vec3::splat(1.0));
    }

    #[test]
    fn torus() {
        let s = MeshStats::of(&shapes::torus(7, 5, 2.0, 0.5).unwrap());
        assert_eq!((s.vertices, s.edges, s.faces), (35, 70, 35));
        assert_eq!(s.quads, 35);
        assert_eq!(s.euler_characteristic, 0);
        assert_eq!(s.boundary_edges, 0);
        assert_eq!(s.valence_histogram, hist(&[(4, 35)]));
    }

    #[test]
    fn open_grid() {
        let s = MeshStats::of(&shapes::grid(3, 2).unwrap());
        assert_eq!((s.vertices, s.edges, s.faces), (12, 17, 6));
        // Perimeter of a 3×2 grid: 2·(3 + 2) edges.
        assert_eq!(s.boundary_edges, 10);
        assert_eq!(s.non_manifold_edges, 0);
        assert_eq!(s.euler_characteristic, 1);
        // 4 corners of valence 2, 6 other border vertices of valence 3, 2 inner of valence 4.
        assert_eq!(s.valence_histogram, hist(&[(2, 4), (3, 6), (4, 2)]));
    }

    #[test]
    fn tetrahedron() {
        let m = Mesh::new(
            vec![
                Vec3::new(1.0, 1.0, 1.0),
                Vec3::new(1.0, -1.0, -1.0),
                Vec3::new(-1.0, 1.0, -1.0),
                Vec3::new(-1.0, -1.0, 1.0),
            ],
            vec![vec![0, 1, 2], vec![0, 3, 1], vec![0, 2, 3], vec![1, 3, 2]],
        )
        .unwrap();
        let s = MeshStats::of(&m);
        assert_eq!((s.vertices, s.edges, s.faces), (4, 6, 4));
        assert_eq!((s.triangles, s.quads, s.ngons), (4, 0, 0));
        assert_eq!(s.euler_characteristic, 2);
        assert_eq!(s.valence_histogram, hist(&[(3, 4)]));
    }

    #[test]
    fn non_manifold_isolated_and_ngon() {
        // Three triangles sharing edge 0-1, a pentagon, and an unused vertex.
        let m = Mesh::new(
            vec![
                Vec3::ZERO,
                Vec3::X,
                Vec3::Y,
                Vec3::Z,
                Vec3::NEG_Y,
                Vec3::new(3.0, 0.0, 0.0),
                Vec3::new(4.0, 0.0, 0.0),
                Vec3::new(4.0, 1.0, 0.0),
                Vec3::new(3.5, 2.0, 0.0),
                Vec3::new(3.0, 1.0, 0.0),
                Vec3::splat(9.0),
            ],
            vec![
                vec![0, 1, 2],
                vec![1, 0, 3],
                vec![0, 1, 4],
                vec![5, 6, 7, 8, 9],
            ],
        )
        .unwrap();
        let s = MeshStats::of(&m);
        assert_eq!(s.non_manifold_edges, 1);
        assert_eq!(s.boundary_edges, 6 + 5);
        assert_eq!(s.ngons, 1);
        assert_eq!(s.isolated_vertices, 1);
        assert_eq!(s.valence_histogram.get(&0), Some(&1));
        assert_eq!(s.euler_characteristic, 11 - 12 + 4);
    }

    #[test]
    fn serializes_to_ordered_json() {
        let json = serde_json::to_string(&MeshStats::of(&shapes::cube())).unwrap();
        assert!(json.contains("\"valence_histogram\":{\"3\":8}"), "{json}");
        assert!(json.contains("\"euler_characteristic\":2"), "{json}");
    }
}
