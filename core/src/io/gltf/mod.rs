//! glTF 2.0 import (JSON and binary) and GLB export.
//!
//! The file is parsed into the `gltf` crate's JSON model only; buffers are
//! resolved here (GLB binary chunk, `data:` URIs, files inside the model's
//! folder) and every accessor is bounds-checked before it is read. The
//! crate's own validation and importer are not used: the validation indexes
//! arrays with unchecked indices (a bad file could crash the app) and refuses
//! files that merely lack the optional-in-practice `min`/`max`, and the
//! importer follows any URI.
//!
//! * [`container`] — the GLB container and the JSON text: magic, version,
//!   chunk sizes, the glTF version and required extensions.
//! * [`buffers`] — buffer data (GLB binary chunk, `data:` URIs, files in the
//!   model's own folder only) and bounds-checked accessors.
//! * [`scene`] — the node tree of the scene that is shown: what it places,
//!   measured before anything is built, and where.
//! * [`primitives`] — triangles, strips and fans read into the merged mesh,
//!   polygons rebuilt from gfxlab's face sizes.
//! * [`export`] — GLB and glTF writing.

mod buffers;
mod container;
mod export;
mod primitives;
mod scene;

use std::path::Path;

use self::buffers::Buffers;
use self::container::{check_root, parse_glb, parse_root};
use self::primitives::{Builder, Where, add_primitive};
use self::scene::Scene;
use super::ImportReason;
use crate::mesh::Mesh;

pub use self::export::{write_glb, write_gltf};

/// Key in a primitive's `extras` listing the polygon sizes that the
/// triangles were fanned from.
const FACE_SIZES_KEY: &str = "gfxlab_face_sizes";

/// Imports glTF JSON (`is_glb == false`) or binary glTF.
///
/// The scene's node tree is walked and measured once before anything is
/// read from the buffers ([`Scene::walk`]): a small file whose nodes share
/// children over and over is refused with the figure it would need, before
/// any vertex array is built ([`Scene::instances`]).
pub(super) fn import(
    bytes: &[u8],
    is_glb: bool,
    base_dir: Option<&Path>,
) -> Result<(Mesh, Vec<String>), ImportReason> {
    let (json_bytes, bin) = if is_glb {
        parse_glb(bytes)?
    } else {
        (bytes, None)
    };
    let (root, skipped) = parse_root(json_bytes)?;
    check_root(&root)?;
    if root.meshes.is_empty() {
        return Err(ImportReason::NoMeshes);
    }
    let instances = Scene::walk(&root)?.instances()?;
    if instances.is_empty() {
        return Err(ImportReason::EmptyScene);
    }
    let mut buffers = Buffers::new(&root, bin, base_dir);
    let mut out = Builder::default();
    for instance in instances {
        for (primitive_index, primitive) in instance.mesh.primitives.iter().enumerate() {
            let at = Where {
                mesh: instance.index,
                primitive: primitive_index,
            };
            add_primitive(&root, &mut buffers, primitive, at, instance.world, &mut out)?;
        }
    }
    if out.sizes.is_empty() {
        return Err(if out.triangle_primitives > 0 {
            ImportReason::NoFaces
        } else {
            ImportReason::NoTriangles
        });
    }
    Ok((
        Mesh::from_flat(out.positions, &out.sizes, out.indices)?,
        skipped,
    ))
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
pub(super) mod tests {
    use super::*;
    use crate::io::{ImportError, load_mesh_bytes};
    use crate::mesh::tests::assert_vec_close;
    use crate::stats::MeshStats;
    use base64::Engine as _;
    use glam::Vec3;

    pub(super) fn reason(result: Result<Mesh, ImportError>) -> ImportReason {
        match result {
            Ok(m) => panic!(
                "expected an error, got a mesh with {} faces",
                m.face_count()
            ),
            Err(e) => e.reason,
        }
    }

    pub(super) fn b64(bytes: &[u8]) -> String {
        base64::engine::general_purpose::STANDARD.encode(bytes)
    }

    pub(super) fn f32s(values: &[f32]) -> Vec<u8> {
        values.iter().flat_map(|v| v.to_le_bytes()).collect()
    }

    pub(super) fn u16s(values: &[u16]) -> Vec<u8> {
        values.iter().flat_map(|v| v.to_le_bytes()).collect()
    }

    /// A foreign glTF: a unit square as two u16-indexed triangles plus a
    /// third triangle, positions then indices in one `data:` buffer.
    pub(super) struct Foreign {
        pub(super) positions: Vec<f32>,
        pub(super) indices: Vec<u16>,
        pub(super) position_count: Option<usize>,
        pub(super) mode: u32,
        pub(super) uri: Option<String>,
        pub(super) with_positions: bool,
        pub(super) node: &'static str,
    }

    impl Default for Foreign {
        fn default() -> Self {
            Foreign {
                positions: vec![
                    0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 2.0, 0.0, 0.0,
                ],
                indices: vec![0, 1, 2, 0, 2, 3, 1, 4, 2],
                position_count: None,
                mode: 4,
                uri: None,
                with_positions: true,
                node: r#"{"mesh": 0}"#,
            }
        }
    }

    impl Foreign {
        pub(super) fn buffer(&self) -> Vec<u8> {
            let mut data = f32s(&self.positions);
            data.extend(u16s(&self.indices));
            while !data.len().is_multiple_of(4) {
                data.push(0);
            }
            data
        }

        pub(super) fn json(&self) -> String {
            let data = self.buffer();
            let pos_len = self.positions.len() * 4;
            let idx_len = self.indices.len() * 2;
            let uri = self
                .uri
                .clone()
                .unwrap_or_else(|| format!("data:application/octet-stream;base64,{}", b64(&data)));
            let uri = serde_json::to_string(&uri).unwrap();
            let count = self.position_count.unwrap_or(self.positions.len() / 3);
            let attributes = if self.with_positions {
                r#"{"POSITION": 0}"#
            } else {
                "{}"
            };
            format!(
                r#"{{
  "asset": {{"version": "2.0", "generator": "hand-written test"}},
  "scene": 0,
  "scenes": [{{"nodes": [0]}}],
  "nodes": [{node}],
  "meshes": [{{"primitives": [{{"attributes": {attributes}, "indices": 1, "mode": {mode}}}]}}],
  "buffers": [{{"byteLength": {len}, "uri": {uri}}}],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": {pos_len}}},
    {{"buffer": 0, "byteOffset": {pos_len}, "byteLength": {idx_len}}}
  ],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": {count}, "type": "VEC3",
      "min": [0, 0, 0], "max": [2, 1, 0]}},
    {{"bufferView": 1, "componentType": 5123, "count": {icount}, "type": "SCALAR"}}
  ]
}}"#,
                node = self.node,
                mode = self.mode,
                len = data.len(),
                icount = self.indices.len(),
            )
        }

        pub(super) fn load(&self) -> Result<Mesh, ImportError> {
            load_mesh_bytes("foreign.gltf", self.json().as_bytes(), None)
        }
    }

    /// A glTF file with what the app does not use, malformed or using what
    /// the specification makes optional: an animation channel whose target
    /// has no `node` (glTF 2.0 §5.5.2: when undefined, an extension may say
    /// what is animated), a material that is not an object, a camera
    /// without its type, a node pointing at a missing skin. It opens, and
    /// says what was left out; without the leaving out the `gltf` crate's
    /// model refused it ("missing field `node`").
    #[test]
    fn what_the_app_does_not_use_never_fails_a_file() {
        let cube = crate::shapes::cube();
        let mut json: serde_json::Value =
            serde_json::from_str(&crate::io::write_gltf(&cube)).unwrap();
        json["animations"] = serde_json::json!([{
            "channels": [{"sampler": 0, "target": {"path": "translation"}}],
            "samplers": [{"input": 0, "output": 0}],
        }]);
        json["materials"] = serde_json::json!(["not an object", {"name": 3}]);
        json["cameras"] = serde_json::json!([{}]);
        json["nodes"][0]["skin"] = serde_json::json!(7);
        json["meshes"][0]["primitives"][0]["material"] = serde_json::json!("red");
        let text = serde_json::to_vec(&json).unwrap();
        let imported = crate::io::load_mesh_bytes_noting("animated.gltf", &text, None).unwrap();
        assert_eq!(imported.mesh.face_count(), cube.face_count());
        assert_eq!(imported.skipped, ["1 animation", "1 camera", "2 materials"]);
        assert_eq!(
            imported.skipped_note("animated.gltf").as_deref(),
            Some(
                "animated.gltf: left out what gfxlab does not use: 1 animation, 1 camera, 2 \
                 materials"
            )
        );
        // The same file straight into the crate's model is refused.
        let refused = serde_json::from_slice::<::gltf::json::Root>(&text).unwrap_err();
        assert!(
            refused.to_string().contains("missing field `node`"),
            "{refused}"
        );
        // A file of its own: nothing left out.
        let own = crate::io::write_gltf(&cube);
        let imported =
            crate::io::load_mesh_bytes_noting("cube.gltf", own.as_bytes(), None).unwrap();
        assert!(imported.skipped.is_empty() && imported.skipped_note("cube.gltf").is_none());
    }

    #[test]
    fn foreign_triangles_import() {
        let m = Foreign::default().load().unwrap();
        let s = MeshStats::of(&m);
        assert_eq!((s.vertices, s.faces, s.triangles, s.quads), (5, 3, 3, 0));
        assert_eq!((s.edges, s.boundary_edges), (7, 5));
        assert_eq!(m.face(2), Some(&[1, 4, 2][..]));
        assert_vec_close(m.face_normals()[0], Vec3::Z, 1e-6);
        // "mode" left out means TRIANGLES.
        let json = Foreign::default().json().replace(r#", "mode": 4"#, "");
        assert!(!json.contains("mode"));
        let same = load_mesh_bytes("foreign.gltf", json.as_bytes(), None).unwrap();
        assert_eq!(same, m);
    }

    #[test]
    fn files_without_anything_to_show_say_so() {
        let none = br#"{"asset": {"version": "2.0"}}"#;
        let e = load_mesh_bytes("none.gltf", none, None).unwrap_err();
        assert_eq!(e.reason, ImportReason::NoMeshes);
        assert_eq!(e.to_string(), "cannot open none.gltf: it has no meshes");
        // Meshes, but the scene places none of them.
        let json = Foreign::default()
            .json()
            .replace(r#""nodes": [{"mesh": 0}]"#, r#""nodes": [{}]"#);
        assert_eq!(
            reason(load_mesh_bytes("e.gltf", json.as_bytes(), None)),
            ImportReason::EmptyScene
        );
        // A triangle primitive with no triangles.
        let json = Foreign::default().json().replace(
            r#""count": 9, "type": "SCALAR""#,
            r#""count": 0, "type": "SCALAR""#,
        );
        assert!(json.contains(r#""count": 0"#));
        assert_eq!(
            reason(load_mesh_bytes("f.gltf", json.as_bytes(), None)),
            ImportReason::NoFaces
        );
        // No scene, and every node is some node's child: a loop, not an
        // empty file.
        let json = Foreign::default()
            .json()
            .replace(r#""scene": 0,"#, "")
            .replace(r#""scenes": [{"nodes": [0]}],"#, "")
            .replace(
                r#""nodes": [{"mesh": 0}]"#,
                r#""nodes": [{"mesh": 0, "children": [1]}, {"children": [0]}]"#,
            );
        assert!(!json.contains("scene"));
        assert!(matches!(
            reason(load_mesh_bytes("l.gltf", json.as_bytes(), None)),
            ImportReason::Invalid(msg) if msg.contains("loop")
        ));
    }

    #[test]
    fn sparse_and_dangling_references() {
        let json = Foreign::default().json().replace(
            r#""count": 5, "type": "VEC3","#,
            r#""count": 5, "type": "VEC3", "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 0}},"#,
        );
        assert!(matches!(
            reason(load_mesh_bytes("s.gltf", json.as_bytes(), None)),
            ImportReason::Unsupported(msg) if msg.contains("sparse")
        ));
        // Out-of-range references must give errors, not crashes.
        for (from, to) in [
            (r#"{"POSITION": 0}"#, r#"{"POSITION": 99}"#),
            (r#""indices": 1"#, r#""indices": 42"#),
            (r#""bufferView": 1,"#, r#""bufferView": 9,"#),
            (r#""scene": 0"#, r#""scene": 3"#),
            (r#""nodes": [0]"#, r#""nodes": [5]"#),
            (r#""nodes": [{"mesh": 0}]"#, r#""nodes": [{"mesh": 8}]"#),
        ] {
            let json = Foreign::default().json().replace(from, to);
            assert!(json.contains(to));
            assert!(
                matches!(
                    reason(load_mesh_bytes("d.gltf", json.as_bytes(), None)),
                    ImportReason::Invalid(_)
                ),
                "{to}"
            );
        }
    }
}
