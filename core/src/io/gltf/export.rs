//! GLB and glTF writing: one document (one node, one mesh, one primitive),
//! written with its buffer as the binary chunk of a GLB or embedded as a
//! `data:` URI in a text glTF.

use base64::Engine as _;
use serde::Serialize;

use crate::mesh::Mesh;

#[derive(Serialize)]
struct GlbRoot {
    asset: GlbAsset,
    scene: u32,
    scenes: [GlbScene; 1],
    nodes: [GlbNode; 1],
    meshes: [GlbMesh; 1],
    buffers: [GlbBuffer; 1],
    #[serde(rename = "bufferViews")]
    buffer_views: [GlbView; 2],
    accessors: [GlbAccessor; 2],
}

#[derive(Serialize)]
struct GlbAsset {
    version: &'static str,
    generator: &'static str,
}

#[derive(Serialize)]
struct GlbScene {
    nodes: [u32; 1],
}

#[derive(Serialize)]
struct GlbNode {
    mesh: u32,
}

#[derive(Serialize)]
struct GlbMesh {
    primitives: [GlbPrimitive; 1],
}

#[derive(Serialize)]
struct GlbPrimitive {
    attributes: GlbAttributes,
    indices: u32,
    mode: u32,
    extras: GlbExtras,
}

#[derive(Serialize)]
struct GlbAttributes {
    #[serde(rename = "POSITION")]
    position: u32,
}

#[derive(Serialize)]
struct GlbExtras {
    gfxlab_face_sizes: Vec<u32>,
}

#[derive(Serialize)]
struct GlbBuffer {
    #[serde(rename = "byteLength")]
    byte_length: usize,
    /// Only in a text glTF: the buffer as a `data:` URI.
    #[serde(skip_serializing_if = "Option::is_none")]
    uri: Option<String>,
}

#[derive(Serialize)]
struct GlbView {
    buffer: u32,
    #[serde(rename = "byteOffset")]
    byte_offset: usize,
    #[serde(rename = "byteLength")]
    byte_length: usize,
    target: u32,
}

#[derive(Serialize)]
struct GlbAccessor {
    #[serde(rename = "bufferView")]
    buffer_view: u32,
    #[serde(rename = "componentType")]
    component_type: u32,
    count: usize,
    #[serde(rename = "type")]
    kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    min: Option<[f32; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    max: Option<[f32; 3]>,
}

/// The glTF document of `mesh` (see [`write_glb`]) and its one buffer.
fn document(mesh: &Mesh) -> (GlbRoot, Vec<u8>) {
    let sizes: Vec<u32> = mesh.face_sizes().collect();
    let mut bin = Vec::new();
    for p in mesh.positions() {
        for c in p.to_array() {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let positions_len = bin.len();
    let mut corner_count = 0;
    for t in mesh.fan_triangles() {
        for i in t.corners {
            bin.extend_from_slice(&i.to_le_bytes());
        }
        corner_count += 3;
    }
    let bounds = mesh.bounding_box();
    let root = GlbRoot {
        asset: GlbAsset {
            version: "2.0",
            generator: "gfxlab",
        },
        scene: 0,
        scenes: [GlbScene { nodes: [0] }],
        nodes: [GlbNode { mesh: 0 }],
        meshes: [GlbMesh {
            primitives: [GlbPrimitive {
                attributes: GlbAttributes { position: 0 },
                indices: 1,
                mode: 4,
                extras: GlbExtras {
                    gfxlab_face_sizes: sizes,
                },
            }],
        }],
        buffers: [GlbBuffer {
            byte_length: bin.len(),
            uri: None,
        }],
        buffer_views: [
            GlbView {
                buffer: 0,
                byte_offset: 0,
                byte_length: positions_len,
                target: 34962, // ARRAY_BUFFER
            },
            GlbView {
                buffer: 0,
                byte_offset: positions_len,
                byte_length: bin.len() - positions_len,
                target: 34963, // ELEMENT_ARRAY_BUFFER
            },
        ],
        accessors: [
            GlbAccessor {
                buffer_view: 0,
                component_type: 5126, // FLOAT
                count: mesh.vertex_count(),
                kind: "VEC3",
                min: Some(bounds.min.to_array()),
                max: Some(bounds.max.to_array()),
            },
            GlbAccessor {
                buffer_view: 1,
                component_type: 5125, // UNSIGNED_INT
                count: corner_count,
                kind: "SCALAR",
                min: None,
                max: None,
            },
        ],
    };
    (root, bin)
}

/// Writes the mesh as binary glTF (GLB).
///
/// One node, one mesh, one TRIANGLES primitive: every n-gon becomes the fan
/// of `n − 2` triangles of [`Mesh::fan_triangles`], indices are 32-bit, and
/// the positions accessor carries `min`/`max` as the specification requires.
/// The primitive's `extras` hold `{"gfxlab_face_sizes": [4, 4, 3, …]}` so
/// that gfxlab gets the exact polygons back on import; other programs just
/// see triangles. No normals are written (viewers compute them).
///
/// The output is deterministic: the same mesh always gives the same bytes.
#[expect(
    clippy::expect_used,
    reason = "serialising the document cannot fail, and a mesh's GLB is far below 4 GiB"
)]
pub fn write_glb(mesh: &Mesh) -> Vec<u8> {
    let (root, mut bin) = document(mesh);
    let mut json = serde_json::to_vec(&root)
        .expect("structs of numbers, strings and arrays always serialise to JSON");
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    // At most MAX_ELEMENTS positions of 12 bytes, fewer than 3 · MAX_ELEMENTS
    // fan corners of 4 bytes and as many face sizes: well under 4 GiB, so the
    // total fits in the header's u32, and so do the chunk lengths below it.
    let total = u32::try_from(total).expect("a mesh's GLB is smaller than 4 GiB");
    let mut out = Vec::with_capacity(total as usize);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&total.to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

/// Write a text glTF (`.gltf`) of the mesh: the same document as
/// [`write_glb`], with the binary buffer embedded as a base64 `data:` URI so
/// the file stands alone.
#[expect(clippy::expect_used, reason = "serialising the document cannot fail")]
pub fn write_gltf(mesh: &Mesh) -> String {
    let (mut root, bin) = document(mesh);
    let [buffer] = &mut root.buffers;
    let encoded = base64::engine::general_purpose::STANDARD.encode(&bin);
    buffer.uri = Some(format!("data:application/octet-stream;base64,{encoded}"));
    serde_json::to_string_pretty(&root)
        .expect("structs of numbers, strings and arrays always serialise to JSON")
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::io::load_mesh_bytes;
    use crate::shapes;
    use crate::stats::MeshStats;
    use glam::Vec3;

    #[test]
    fn round_trip_keeps_quads_exactly() {
        for mesh in [
            shapes::cube(),
            shapes::torus(6, 4, 1.0, 0.3).unwrap(),
            shapes::extraordinary_patch(5, 3).unwrap(),
            shapes::icosahedron_quads(),
        ] {
            let glb = write_glb(&mesh);
            let back = load_mesh_bytes("round.glb", &glb, None).unwrap();
            assert_eq!(back, mesh);
        }
        let cube = load_mesh_bytes("cube.glb", &write_glb(&shapes::cube()), None).unwrap();
        let s = MeshStats::of(&cube);
        assert_eq!((s.faces, s.quads, s.triangles), (6, 6, 0));
    }

    #[test]
    fn round_trip_mixed_polygons() {
        let mesh = Mesh::new(
            vec![
                Vec3::ZERO,
                Vec3::X,
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::Y,
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(2.5, 1.0, 0.0),
                Vec3::new(2.0, 2.0, 0.0),
            ],
            vec![vec![0, 1, 2, 3], vec![1, 4, 2], vec![4, 5, 6, 2, 1]],
        )
        .unwrap();
        let back = load_mesh_bytes("mixed.glb", &write_glb(&mesh), None).unwrap();
        assert_eq!(back, mesh);
    }

    #[test]
    fn written_glb_is_valid_for_the_gltf_crate() {
        // The gltf crate's own (strict) validation accepts our files.
        let glb = write_glb(&shapes::cube());
        let gltf = ::gltf::Gltf::from_slice(&glb).unwrap();
        let mesh = gltf.meshes().next().unwrap();
        let prim = mesh.primitives().next().unwrap();
        assert_eq!(prim.mode(), ::gltf::mesh::Mode::Triangles);
        assert_eq!(prim.indices().unwrap().count(), 36);
        let bb = prim.bounding_box();
        assert_eq!((bb.min, bb.max), ([-1.0; 3], [1.0; 3]));
        assert_eq!(glb.len() % 4, 0);
        assert_eq!(write_glb(&shapes::cube()), glb, "deterministic");
    }

    #[test]
    fn text_gltf_round_trips_the_polygons() {
        let cube = shapes::cube();
        let text = write_gltf(&cube);
        assert!(text.contains("data:application/octet-stream;base64,"));
        let back = load_mesh_bytes("cube.gltf", text.as_bytes(), None).unwrap();
        assert_eq!(back, cube);
    }

    #[test]
    fn text_gltf_is_the_glb_document_with_its_buffer_embedded() {
        let mesh = shapes::extraordinary_patch(5, 2).unwrap();
        let glb = write_glb(&mesh);
        let chunk = |offset: usize| {
            let len = u32::from_le_bytes(glb[offset..offset + 4].try_into().unwrap()) as usize;
            (&glb[offset + 8..offset + 8 + len], offset + 8 + len)
        };
        let (json, next) = chunk(12);
        let (bin, end) = chunk(next);
        assert_eq!(end, glb.len());
        let mut text: serde_json::Value = serde_json::from_str(&write_gltf(&mesh)).unwrap();
        let uri = text["buffers"][0]
            .as_object_mut()
            .unwrap()
            .remove("uri")
            .unwrap();
        let glb_json: serde_json::Value = serde_json::from_slice(json).unwrap();
        assert_eq!(text, glb_json);
        assert!(glb_json["buffers"][0].get("uri").is_none());
        let encoded = uri
            .as_str()
            .unwrap()
            .strip_prefix("data:application/octet-stream;base64,")
            .unwrap();
        let decoded = base64::engine::general_purpose::STANDARD
            .decode(encoded)
            .unwrap();
        assert_eq!(decoded, bin);
        assert_eq!(write_gltf(&mesh), write_gltf(&mesh), "deterministic");
    }

    #[test]
    fn the_empty_mesh_is_written_as_a_file_without_faces() {
        // Mesh::default is the only mesh without faces; its files are
        // complete documents that import refuses with a clear reason.
        let empty = Mesh::default();
        for (name, bytes) in [
            ("empty.glb", write_glb(&empty)),
            ("empty.gltf", write_gltf(&empty).into_bytes()),
        ] {
            assert_eq!(
                load_mesh_bytes(name, &bytes, None).unwrap_err().reason,
                crate::io::ImportReason::NoFaces,
                "{name}"
            );
        }
    }
}
