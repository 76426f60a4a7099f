//! Wavefront OBJ import: positions and polygon faces, quads and n-gons kept.
//!
//! Only `v` (position) and `f` (face) lines matter for the mesh. Before the
//! text is handed to `tobj`, it is reduced to exactly those: each `v` keeps
//! its three coordinates (checked to be finite numbers here, so the message
//! can name the line), each face corner keeps only its vertex number
//! (`7/2/5` → `7`). Texture coordinates, normals, groups and materials are
//! dropped — so no material file is ever opened, and `tobj` never sees the
//! index forms it handles less carefully.

use glam::Vec3;

use super::{ImportReason, MAX_COORDINATE};
use crate::mesh::{MAX_ELEMENTS, Mesh};

pub(super) fn import(bytes: &[u8]) -> Result<Mesh, ImportReason> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        ImportReason::Obj(format!(
            "it is not plain text (invalid UTF-8 at byte {})",
            e.valid_up_to()
        ))
    })?;
    let Cleaned {
        text: cleaned,
        has_elements,
    } = clean(text)?;
    let options = tobj::LoadOptions {
        single_index: false,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _materials) = tobj::load_obj_buf(&mut cleaned.as_bytes(), &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| ImportReason::Obj(explain(e).to_owned()))?;

    let mut positions = Vec::new();
    let mut sizes = Vec::new();
    let mut indices = Vec::new();
    for model in models {
        let mesh = model.mesh;
        let base = positions.len() as u32;
        let (xyz, _) = mesh.positions.as_chunks::<3>();
        positions.extend(xyz.iter().map(|&[x, y, z]| Vec3::new(x, y, z)));
        if mesh.face_arities.is_empty() {
            // tobj leaves the arities empty when every face is a triangle.
            sizes.extend(std::iter::repeat_n(3, mesh.indices.len() / 3));
        } else {
            sizes.extend_from_slice(&mesh.face_arities);
        }
        indices.extend(mesh.indices.iter().map(|&i| base.saturating_add(i)));
    }
    if sizes.is_empty() {
        // Faces of fewer than three corners are lines too.
        return Err(if has_elements {
            ImportReason::NoTriangles
        } else {
            ImportReason::NoFaces
        });
    }
    Ok(Mesh::from_flat(positions, &sizes, indices)?)
}

/// The text reduced to `v` and `f` lines, and whether it had any face, line
/// or point element at all.
struct Cleaned {
    text: String,
    has_elements: bool,
}

/// Keeps only `v x y z` and `f a b c …` (vertex numbers only). Refuses
/// coordinates that are not finite or beyond [`MAX_COORDINATE`].
fn clean(text: &str) -> Result<Cleaned, ImportReason> {
    let mut out = String::with_capacity(text.len() / 2);
    let mut vertices = 0usize;
    let mut has_elements = false;
    for (n, line) in text.lines().enumerate() {
        let line_no = n + 1;
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                vertices += 1;
                if vertices > MAX_ELEMENTS {
                    return Err(ImportReason::TooLarge {
                        what: "the number of vertices".into(),
                        count: vertices as u64,
                        limit: MAX_ELEMENTS as u64,
                    });
                }
                out.push('v');
                for _ in 0..3 {
                    let Some(word) = words.next() else {
                        return Err(ImportReason::Obj(format!(
                            "line {line_no}: a vertex needs three numbers (v x y z)"
                        )));
                    };
                    let value: f32 = word.parse().map_err(|_| {
                        ImportReason::Obj(format!("line {line_no}: {word:?} is not a number"))
                    })?;
                    if !value.is_finite() {
                        return Err(ImportReason::Obj(format!(
                            "line {line_no}: vertex {vertices} has a coordinate that is not a \
                             finite number (NaN or infinity)"
                        )));
                    }
                    if value.abs() > MAX_COORDINATE {
                        return Err(ImportReason::Obj(format!(
                            "line {line_no}: vertex {vertices} has the coordinate {word}, beyond \
                             the limit of ±{MAX_COORDINATE:e}"
                        )));
                    }
                    out.push(' ');
                    out.push_str(word);
                }
                out.push('\n');
            }
            Some("l" | "p") => has_elements = true,
            Some("f") => {
                has_elements = true;
                out.push('f');
                for word in words {
                    let vertex = match word.split_once('/') {
                        Some((vertex, _)) => vertex,
                        None => word,
                    };
                    if vertex.is_empty() {
                        return Err(ImportReason::Obj(format!(
                            "line {line_no}: the face corner {word:?} has no vertex number"
                        )));
                    }
                    out.push(' ');
                    out.push_str(vertex);
                }
                out.push('\n');
            }
            _ => {}
        }
    }
    Ok(Cleaned {
        text: out,
        has_elements,
    })
}

fn explain(e: tobj::LoadError) -> &'static str {
    use tobj::LoadError as E;
    match e {
        E::PositionParseError => "a vertex line (v) does not hold three numbers",
        E::FaceParseError => "a face line (f) holds something that is not a vertex number",
        E::InvalidPolygon => "a face has too few corners",
        E::FaceVertexOutOfBounds => "a face refers to a vertex number that does not exist",
        E::ReadError => "the text could not be read",
        _ => "the file could not be understood",
    }
}

/// Write a Wavefront OBJ of the mesh: `v` lines, then one `f` line per
/// polygon (quads and n-gons kept), 1-based indices.
pub fn write_obj(mesh: &Mesh) -> String {
    use std::fmt::Write as _;
    let mut out = String::from("# written by gfxlab\n");
    for p in mesh.positions() {
        let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
    }
    for face in mesh.faces() {
        out.push('f');
        for i in face {
            let _ = write!(out, " {}", i + 1);
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::io::load_mesh_bytes;
    use crate::stats::MeshStats;

    const CUBE: &str = "\
# a cube of quads, with the extras many exporters write
mtllib cube.mtl
o Cube
v -1 -1 -1
v  1 -1 -1
v  1  1 -1
v -1  1 -1
v -1 -1  1
v  1 -1  1
v  1  1  1
v -1  1  1
vt 0 0
vn 0 0 1
usemtl Material
s off
f 5/1/1 6/1/1 7/1/1 8/1/1
f 2 1 4 3
g side
f 1 5 8 4
f 6 2 3 7
f 8 7 3 4
f 1//1 2//1 6//1 5//1
";

    fn reason(bytes: &[u8]) -> ImportReason {
        match load_mesh_bytes("test.obj", bytes, None) {
            Ok(m) => panic!("expected an error, got {} faces", m.face_count()),
            Err(e) => e.reason,
        }
    }

    #[test]
    fn cube_quads_are_kept() {
        let m = load_mesh_bytes("cube.obj", CUBE.as_bytes(), None).unwrap();
        let s = MeshStats::of(&m);
        assert_eq!((s.vertices, s.edges, s.faces), (8, 12, 6));
        assert_eq!((s.quads, s.triangles), (6, 0));
        assert_eq!(s.euler_characteristic, 2);
        assert_eq!(s.boundary_edges, 0, "groups must not split the surface");
        // Faces point outwards.
        for (face, n) in m.faces().zip(m.face_normals()) {
            let c: Vec3 = face.iter().map(|&i| m.positions()[i as usize]).sum();
            assert!(n.dot(c) > 0.0, "{face:?}");
        }
    }

    #[test]
    fn triangles_ngons_and_negative_indices() {
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 2 0\n\
                    f 1 2 3\nf -6 -4 -3\nf 2 5 6 3 -3\n";
        let m = load_mesh_bytes("t.obj", text.as_bytes(), None).unwrap();
        let s = MeshStats::of(&m);
        assert_eq!((s.triangles, s.quads, s.ngons), (2, 0, 1));
        assert_eq!(s.vertices, 6);
        // All triangles: tobj reports no arities.
        let tri = load_mesh_bytes("t.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", None).unwrap();
        assert_eq!(tri.face_count(), 1);
    }

    #[test]
    fn errors() {
        assert_eq!(
            reason(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"),
            ImportReason::Obj("a face refers to a vertex number that does not exist".into())
        );
        assert_eq!(
            reason(b"v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"),
            ImportReason::Obj(
                "line 2: vertex 2 has a coordinate that is not a finite number (NaN or infinity)"
                    .into()
            )
        );
        assert_eq!(
            reason(b"v 0 0\n"),
            ImportReason::Obj("line 1: a vertex needs three numbers (v x y z)".into())
        );
        assert_eq!(
            reason(b"v 0 zero 0\n"),
            ImportReason::Obj("line 1: \"zero\" is not a number".into())
        );
        assert_eq!(
            reason(b"v 0 0 0\nv 1 0 0\nl 1 2\np 1\n"),
            ImportReason::NoTriangles
        );
        assert_eq!(
            reason(b"v 0 0 0\nv 1 0 0\nf 1 2\n"),
            ImportReason::NoTriangles
        );
        assert!(matches!(
            reason(b"v 0 0 0\nf 1 x 1\n"),
            ImportReason::Obj(_)
        ));
        assert_eq!(
            reason(b"v 0 0 0\nf /1 1 1\n"),
            ImportReason::Obj("line 2: the face corner \"/1\" has no vertex number".into())
        );
        // Texture and normal numbers after the vertex number are dropped.
        let slashes = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/4/2 2//7 3/\n";
        let plain = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        assert_eq!(
            load_mesh_bytes("s.obj", slashes, None).unwrap(),
            load_mesh_bytes("p.obj", plain, None).unwrap()
        );
        assert!(matches!(reason(b"\xff\xfe binary"), ImportReason::Obj(_)));
        // Garbage must give an error, never a crash.
        for garbage in [
            &b"f 0 0 0\n"[..],
            b"f 99999999999999999999 1 2\n",
            b"v 1 2 3\nf -9223372036854775808 1 1\n",
            b"f\n",
            b"v 0 0 0\nf 1 1 1 1 1\n",
            b"o\ng\nv\n",
        ] {
            let _ = load_mesh_bytes("g.obj", garbage, None);
        }
        let e =
            load_mesh_bytes("a.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "cannot open a.obj: the OBJ text is broken: a face refers to a vertex number that \
             does not exist"
        );
    }

    #[test]
    fn vertices_without_faces() {
        assert_eq!(
            reason(b"v 0 0 0\nv 1 0 0\nv 0 1 0\n"),
            ImportReason::NoFaces
        );
        let e = load_mesh_bytes("v.obj", b"v 0 0 0\n# no faces\n", None).unwrap_err();
        assert_eq!(e.to_string(), "cannot open v.obj: it has no faces");
        // Lines and points are still called what they are.
        assert_eq!(
            reason(b"v 0 0 0\nv 1 0 0\nl 1 2\n"),
            ImportReason::NoTriangles
        );
    }

    #[test]
    fn coordinates_beyond_the_bound_are_refused() {
        // At the bound: accepted, and the box size stays finite.
        let m = load_mesh_bytes(
            "big.obj",
            b"v -1e18 0 0\nv 1e18 0 0\nv 0 1e18 0\nf 1 2 3\n",
            None,
        )
        .unwrap();
        assert_eq!(m.bounding_box().size(), Vec3::new(2e18, 1e18, 0.0));
        // Finite in f32, but the box size would overflow to infinity.
        assert_eq!(
            reason(b"v -3e38 0 0\nv 3e38 0 0\nv 0 1 0\nf 1 2 3\n"),
            ImportReason::Obj(
                "line 1: vertex 1 has the coordinate -3e38, beyond the limit of ±1e18".into()
            )
        );
        assert!(matches!(
            reason(b"v 0 0 0\nv 1 0 0\nv 0 0 1.5e18\nf 1 2 3\n"),
            ImportReason::Obj(msg) if msg.starts_with("line 3: vertex 3 has the coordinate 1.5e18")
        ));
    }

    #[test]
    fn written_obj_reads_back_identically() {
        let mesh = crate::shapes::icosahedron_quads();
        let text = write_obj(&mesh);
        let back = crate::io::load_mesh_bytes("ico.obj", text.as_bytes(), None).unwrap();
        // Import numbers vertices in the order faces use them, so compare the
        // polygons by their corner positions.
        let polygons = |m: &Mesh| {
            let mut faces: Vec<Vec<[u32; 3]>> = m
                .faces()
                .map(|f| {
                    f.iter()
                        .map(|&i| m.positions()[i as usize].to_array().map(f32::to_bits))
                        .collect()
                })
                .collect();
            faces.sort();
            faces
        };
        assert_eq!(back.vertex_count(), mesh.vertex_count());
        assert_eq!(polygons(&back), polygons(&mesh));
    }
}
