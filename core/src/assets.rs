//! The built-in meshes shipped inside the app.
//!
//! The files in the workspace's `assets/` folder are GLB files written by
//! [`crate::io::write_glb`] from [`generate_all`]; they are embedded in the
//! binary with `include_bytes!`. Regenerate them with
//! `cargo run -p gfxlab-core --example gen_assets`; a unit test fails when
//! the committed files no longer match the generators.

use crate::io::{ImportError, load_mesh_bytes};
use crate::mesh::Mesh;
use crate::shapes;

/// One built-in mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Asset {
    /// Stable identifier, also the file name without `.glb`.
    pub id: &'static str,
    /// Short title for menus.
    pub title: &'static str,
    /// One or two sentences on what the mesh is good for.
    pub description: &'static str,
    /// The GLB file.
    pub bytes: &'static [u8],
}

/// The glTF meshes in the workspace's `assets/` folder, embedded.
pub const ASSETS: &[Asset] = &[
    Asset {
        id: "cube",
        title: "Cube (8 valence-3 vertices)",
        description: "Six quads, side 2. Every corner has valence 3, so subdivision rounds \
                      it into a sphere-like shape with eight extraordinary points.",
        bytes: include_bytes!("../../assets/cube.glb"),
    },
    Asset {
        id: "torus",
        title: "Torus (all vertices valence 4)",
        description: "24 × 12 quads. A regular quad mesh of genus 1: every vertex has \
                      valence 4 and the Euler characteristic is 0.",
        bytes: include_bytes!("../../assets/torus.glb"),
    },
    Asset {
        id: "grid",
        title: "Open grid 8 × 8 (with boundary)",
        description: "A gently domed square of 8 × 8 quads with a boundary: shows how \
                      border edges and corner vertices are treated. Euler characteristic 1.",
        bytes: include_bytes!("../../assets/grid.glb"),
    },
    Asset {
        id: "patch_v3",
        title: "Patch around a valence-3 vertex",
        description: "Three 4 × 4 quad sectors around one centre vertex of valence 3; all \
                      other interior vertices are regular (valence 4).",
        bytes: include_bytes!("../../assets/patch_v3.glb"),
    },
    Asset {
        id: "patch_v5",
        title: "Patch around a valence-5 vertex",
        description: "Five 4 × 4 quad sectors around one centre vertex of valence 5; all \
                      other interior vertices are regular (valence 4).",
        bytes: include_bytes!("../../assets/patch_v5.glb"),
    },
    Asset {
        id: "patch_v6",
        title: "Patch around a valence-6 vertex",
        description: "Six 4 × 4 quad sectors around one centre vertex of valence 6; all \
                      other interior vertices are regular (valence 4).",
        bytes: include_bytes!("../../assets/patch_v6.glb"),
    },
    Asset {
        id: "icosa_quads",
        title: "Quad sphere (12 valence-5, 20 valence-3 vertices)",
        description: "An icosahedron with every triangle split into three quads, on the \
                      unit sphere: many extraordinary vertices on a closed surface.",
        bytes: include_bytes!("../../assets/icosa_quads.glb"),
    },
];

/// The built-in asset with this id.
pub fn asset(id: &str) -> Option<&'static Asset> {
    ASSETS.iter().find(|a| a.id == id)
}

impl Asset {
    /// The file name, `<id>.glb`.
    pub fn file_name(&self) -> String {
        format!("{}.glb", self.id)
    }

    /// Imports the embedded file.
    pub fn load(&self) -> Result<Mesh, ImportError> {
        load_mesh_bytes(&self.file_name(), self.bytes, None)
    }
}

/// The meshes the asset files are generated from, as (file name, mesh), in
/// the order of [`ASSETS`]. Used by the `gen_assets` example and by the test
/// that checks the committed files are current.
#[expect(
    clippy::expect_used,
    reason = "the generators' parameters are fixed and valid"
)]
pub fn generate_all() -> Vec<(&'static str, Mesh)> {
    let valid = "fixed parameters within the generator's ranges";
    vec![
        ("cube.glb", shapes::cube()),
        ("torus.glb", shapes::torus(24, 12, 1.0, 0.4).expect(valid)),
        ("grid.glb", shapes::grid(8, 8).expect(valid)),
        (
            "patch_v3.glb",
            shapes::extraordinary_patch(3, 4).expect(valid),
        ),
        (
            "patch_v5.glb",
            shapes::extraordinary_patch(5, 4).expect(valid),
        ),
        (
            "patch_v6.glb",
            shapes::extraordinary_patch(6, 4).expect(valid),
        ),
        ("icosa_quads.glb", shapes::icosahedron_quads()),
    ]
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::io::write_glb;
    use crate::stats::MeshStats;

    #[test]
    fn committed_files_are_current() {
        let generated = generate_all();
        assert_eq!(generated.len(), ASSETS.len());
        for ((file, mesh), asset) in generated.iter().zip(ASSETS) {
            assert_eq!(*file, asset.file_name());
            assert!(
                write_glb(mesh) == asset.bytes,
                "assets/{file} is out of date: run `cargo run -p gfxlab-core --example \
                 gen_assets` and commit the files in assets/"
            );
        }
    }

    #[test]
    fn every_asset_loads_as_generated() {
        for ((file, mesh), asset) in generate_all().iter().zip(ASSETS) {
            let loaded = asset.load().unwrap_or_else(|e| panic!("{file}: {e}"));
            assert_eq!(&loaded, mesh, "{file}");
            let s = MeshStats::of(&loaded);
            assert_eq!(s.triangles + s.ngons, 0, "{file}: all quads");
            // Other programs can read the files: the gltf crate's strict
            // validation accepts them.
            assert!(::gltf::Gltf::from_slice(asset.bytes).is_ok(), "{file}");
        }
    }

    #[test]
    fn asset_lookup_and_topology() {
        assert_eq!(
            asset("cube").map(|a| a.title),
            Some("Cube (8 valence-3 vertices)")
        );
        assert!(asset("nope").is_none());
        let mut ids: Vec<_> = ASSETS.iter().map(|a| a.id).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), ASSETS.len(), "ids are unique");
        let stats = |id: &str| MeshStats::of(&asset(id).unwrap().load().unwrap());
        assert_eq!(
            stats("cube").valence_histogram,
            [(3, 8)].into_iter().collect()
        );
        assert_eq!(stats("torus").euler_characteristic, 0);
        assert_eq!(stats("torus").vertices, 24 * 12);
        assert_eq!(stats("grid").boundary_edges, 32);
        for (id, k) in [("patch_v3", 3usize), ("patch_v5", 5), ("patch_v6", 6)] {
            let s = stats(id);
            assert_eq!(s.vertices, 1 + k * 4 * 5, "{id}");
            assert_eq!(s.euler_characteristic, 1, "{id}");
        }
        assert_eq!(stats("icosa_quads").euler_characteristic, 2);
    }
}
