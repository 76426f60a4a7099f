//! Triangle primitives read into the merged mesh: triangles, strips and
//! fans, with the polygons a gfxlab file was fanned from rebuilt from the
//! face sizes in its `extras`, placed by their instance's world transform.

use ::gltf::json::{
    self, Root,
    mesh::{Mode, Semantic},
    validation::Checked,
};
use glam::{Mat4, Vec3};

use super::FACE_SIZES_KEY;
use super::buffers::{Buffers, read_indices, read_positions};
use crate::io::{ImportReason, MAX_COORDINATE};
use crate::mesh::MAX_ELEMENTS;

#[derive(Clone, Copy)]
pub(super) struct Where {
    pub(super) mesh: usize,
    pub(super) primitive: usize,
}

/// The merged mesh being built.
#[derive(Default)]
pub(super) struct Builder {
    pub(super) positions: Vec<Vec3>,
    pub(super) sizes: Vec<u32>,
    pub(super) indices: Vec<u32>,
    /// Primitives drawn as triangles, strips or fans that were read.
    pub(super) triangle_primitives: usize,
}

pub(super) fn add_primitive(
    root: &Root,
    buffers: &mut Buffers<'_>,
    primitive: &json::mesh::Primitive,
    at: Where,
    world: Mat4,
    out: &mut Builder,
) -> Result<(), ImportReason> {
    let Checked::Valid(mode) = primitive.mode else {
        return Err(ImportReason::Invalid(format!(
            "mesh {}, primitive {} has an unknown drawing mode",
            at.mesh, at.primitive
        )));
    };
    let kind = match mode {
        Mode::Triangles => Triangles::List,
        Mode::TriangleStrip => Triangles::Strip,
        Mode::TriangleFan => Triangles::Fan,
        Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip => return Ok(()),
    };
    out.triangle_primitives += 1;
    let positions_index = primitive
        .attributes
        .get(&Checked::Valid(Semantic::Positions))
        .ok_or(ImportReason::MissingPositions {
            mesh: at.mesh,
            primitive: at.primitive,
        })?
        .value();
    let local = read_positions(root, buffers, positions_index)?;
    let non_finite = |vertex| ImportReason::NonFinite {
        mesh: at.mesh,
        primitive: at.primitive,
        vertex,
    };
    if let Some(vertex) = local.iter().position(|p| !p.is_finite()) {
        return Err(non_finite(vertex));
    }
    let corners = match primitive.indices {
        Some(i) => read_indices(root, buffers, i.value())?,
        None => (0..local.len() as u32).collect(),
    };
    if let Some(&index) = corners.iter().find(|&&i| i as usize >= local.len()) {
        return Err(ImportReason::IndexOutOfRange {
            mesh: at.mesh,
            primitive: at.primitive,
            index: u64::from(index),
            vertex_count: local.len(),
        });
    }
    let triangles = assemble_triangles(kind, &corners, at)?;
    // A mirroring transform turns counter-clockwise faces clockwise; reverse
    // them so the front stays the front (as the glTF specification asks).
    let mirror = world.determinant() < 0.0;
    let (sizes, indices) = faces(kind, &primitive.extras, &triangles, mirror);

    let total_positions = out.positions.len() + local.len();
    let total_corners = out.indices.len() + indices.len();
    for (what, count) in [
        ("the number of vertices", total_positions),
        ("the number of face corners", total_corners),
    ] {
        if count > MAX_ELEMENTS {
            return Err(ImportReason::TooLarge {
                what: what.into(),
                count: count as u64,
                limit: MAX_ELEMENTS as u64,
            });
        }
    }
    let base = out.positions.len() as u32;
    for (vertex, p) in local.into_iter().enumerate() {
        let q = world.transform_point3(p);
        if !q.is_finite() {
            return Err(non_finite(vertex));
        }
        if let Some(&value) = q.to_array().iter().find(|c| c.abs() > MAX_COORDINATE) {
            return Err(ImportReason::CoordinateTooLarge {
                mesh: at.mesh,
                primitive: at.primitive,
                vertex,
                value,
            });
        }
        out.positions.push(q);
    }
    // In range of u32: base + i < total_positions <= MAX_ELEMENTS.
    out.indices.extend(indices.into_iter().map(|i| base + i));
    out.sizes.extend(sizes);
    Ok(())
}

/// Each corner with the one after it.
fn pairs(corners: &[u32]) -> impl Iterator<Item = (u32, u32)> + '_ {
    corners.iter().copied().zip(corners.iter().copied().skip(1))
}

/// How a primitive's corners make triangles.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Triangles {
    /// `TRIANGLES`: every three corners.
    List,
    /// `TRIANGLE_STRIP`.
    Strip,
    /// `TRIANGLE_FAN`.
    Fan,
}

/// Triangles of a `TRIANGLES`, `TRIANGLE_STRIP` or `TRIANGLE_FAN` primitive, all
/// counter-clockwise. Degenerate strip and fan triangles (which join strips)
/// are dropped.
fn assemble_triangles(
    kind: Triangles,
    corners: &[u32],
    at: Where,
) -> Result<Vec<[u32; 3]>, ImportReason> {
    let degenerate = |[a, b, c]: [u32; 3]| a == b || b == c || a == c;
    Ok(match kind {
        Triangles::List => {
            let (triangles, rest) = corners.as_chunks::<3>();
            if !rest.is_empty() {
                return Err(ImportReason::Invalid(format!(
                    "mesh {}, primitive {} has {} corner indices, which is not a multiple of 3",
                    at.mesh,
                    at.primitive,
                    corners.len()
                )));
            }
            triangles.to_vec()
        }
        Triangles::Strip => pairs(corners)
            .zip(corners.iter().copied().skip(2))
            .enumerate()
            .map(|(i, ((a, b), c))| if i % 2 == 0 { [a, b, c] } else { [a, c, b] })
            .filter(|t| !degenerate(*t))
            .collect(),
        Triangles::Fan => match corners.split_first() {
            Some((&first, rest)) => pairs(rest)
                .map(|(b, c)| [first, b, c])
                .filter(|t| !degenerate(*t))
                .collect(),
            None => Vec::new(),
        },
    })
}

/// The faces of a primitive in its own vertex numbering, as face sizes and
/// corners: the polygons its face sizes describe where they fit its
/// triangles ([`rebuild_polygons`]), otherwise the triangles themselves
/// (a file from another program, or sizes that do not fit). With `reverse`
/// every face is wound the other way.
fn faces(
    kind: Triangles,
    extras: &json::Extras,
    triangles: &[[u32; 3]],
    reverse: bool,
) -> (Vec<u32>, Vec<u32>) {
    if kind == Triangles::List
        && let Some(polygons) = rebuild_polygons(extras, triangles, reverse)
    {
        return polygons;
    }
    let mut indices = Vec::with_capacity(3 * triangles.len());
    for &[a, b, c] in triangles {
        push_face(&mut indices, a, &[b, c], reverse);
    }
    (vec![3; triangles.len()], indices)
}

/// Appends the face `first, rest…`, or with `reverse` the same face wound
/// the other way: `first`, then `rest` backwards.
fn push_face(out: &mut Vec<u32>, first: u32, rest: &[u32], reverse: bool) {
    out.push(first);
    if reverse {
        out.extend(rest.iter().rev());
    } else {
        out.extend_from_slice(rest);
    }
}

/// Rebuilds the polygons a gfxlab file was fanned from, using the face sizes
/// in the primitive's `extras`. `None` (keep the triangles) unless the sizes
/// fit the triangles exactly: `Σ (n − 2)` triangles, and each polygon's
/// triangles form a fan `(v₀, vᵢ, vᵢ₊₁)` around its first vertex. With
/// `reverse` every polygon is wound the other way.
fn rebuild_polygons(
    extras: &json::Extras,
    triangles: &[[u32; 3]],
    reverse: bool,
) -> Option<(Vec<u32>, Vec<u32>)> {
    let value: serde_json::Value = serde_json::from_str(extras.as_ref()?.get()).ok()?;
    let sizes = value.get(FACE_SIZES_KEY)?.as_array()?;
    let mut fan_count = 0u64;
    let mut parsed = Vec::with_capacity(sizes.len());
    for size in sizes {
        let n = u32::try_from(size.as_u64()?).ok().filter(|&n| n >= 3)?;
        fan_count += u64::from(n - 2);
        parsed.push(n);
    }
    if fan_count != triangles.len() as u64 {
        return None;
    }
    let mut indices = Vec::with_capacity(triangles.len() + 2 * parsed.len());
    let mut tris = triangles.iter();
    let mut rest = Vec::new();
    for &n in &parsed {
        let &[first, second, mut last] = tris.next()?;
        rest.clear();
        rest.extend([second, last]);
        for _ in 3..n {
            let &[a, b, c] = tris.next()?;
            if a != first || b != last {
                return None;
            }
            rest.push(c);
            last = c;
        }
        push_face(&mut indices, first, &rest, reverse);
    }
    Some((parsed, indices))
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::super::tests::Foreign;
    use super::*;
    use crate::io::{load_mesh_bytes, write_glb};
    use crate::mesh::tests::assert_vec_close;
    use crate::shapes;
    use crate::stats::MeshStats;

    #[test]
    fn inconsistent_face_sizes_keep_triangles() {
        let mut glb = write_glb(&shapes::cube());
        // Replace the first face size 4 by 5 (same length, sum no longer fits).
        let key = b"\"gfxlab_face_sizes\":[4";
        let at = glb.windows(key.len()).position(|w| w == key).unwrap();
        glb[at + key.len() - 1] = b'5';
        let m = load_mesh_bytes("cube.glb", &glb, None).unwrap();
        assert_eq!(m.face_count(), 12);
        assert_eq!(MeshStats::of(&m).triangles, 12);
    }

    #[test]
    fn rebuild_checks_fans() {
        let extras = Some(
            serde_json::value::RawValue::from_string(r#"{"gfxlab_face_sizes":[4]}"#.into())
                .unwrap(),
        );
        assert_eq!(
            rebuild_polygons(&extras, &[[0, 1, 2], [0, 2, 3]], false),
            Some((vec![4], vec![0, 1, 2, 3]))
        );
        // Reversed: the first corner stays first.
        assert_eq!(
            rebuild_polygons(&extras, &[[0, 1, 2], [0, 2, 3]], true),
            Some((vec![4], vec![0, 3, 2, 1]))
        );
        // Not a fan around vertex 0.
        assert_eq!(
            rebuild_polygons(&extras, &[[0, 1, 2], [1, 2, 3]], false),
            None
        );
        // Fan that skips a vertex.
        assert_eq!(
            rebuild_polygons(&extras, &[[0, 1, 2], [0, 3, 4]], false),
            None
        );
        assert_eq!(rebuild_polygons(&extras, &[[0, 1, 2]], false), None);
        assert_eq!(rebuild_polygons(&None, &[[0, 1, 2]], false), None);
    }

    #[test]
    fn strips_and_fans() {
        let strip = Foreign {
            indices: vec![0, 1, 3, 2],
            mode: 5,
            ..Foreign::default()
        }
        .load()
        .unwrap();
        assert_eq!(strip.face_count(), 2);
        for n in strip.face_normals() {
            assert_vec_close(n, Vec3::Z, 1e-6);
        }
        let fan = Foreign {
            indices: vec![0, 1, 2, 3],
            mode: 6,
            ..Foreign::default()
        }
        .load()
        .unwrap();
        assert_eq!(fan.face_count(), 2);
        assert_eq!(fan.face(1), Some(&[0, 2, 3][..]));
    }

    #[test]
    fn index_out_of_range() {
        let e = Foreign {
            indices: vec![0, 1, 7],
            ..Foreign::default()
        }
        .load()
        .unwrap_err();
        assert_eq!(
            e.reason,
            ImportReason::IndexOutOfRange {
                mesh: 0,
                primitive: 0,
                index: 7,
                vertex_count: 5
            }
        );
        assert_eq!(
            e.to_string(),
            "cannot open foreign.gltf: mesh 0, primitive 0 refers to vertex 7, but it has only 5 \
             vertices"
        );
    }

    #[test]
    fn nan_coordinate() {
        let mut positions = Foreign::default().positions;
        positions[7] = f32::NAN;
        let e = Foreign {
            positions,
            ..Foreign::default()
        }
        .load()
        .unwrap_err();
        assert_eq!(
            e.reason,
            ImportReason::NonFinite {
                mesh: 0,
                primitive: 0,
                vertex: 2
            }
        );
        assert!(
            e.to_string()
                .contains("not a finite number (NaN or infinity)")
        );
    }

    #[test]
    fn points_only() {
        for mode in [0, 1, 2, 3] {
            let e = Foreign {
                mode,
                ..Foreign::default()
            }
            .load()
            .unwrap_err();
            assert_eq!(e.reason, ImportReason::NoTriangles);
            assert_eq!(
                e.to_string(),
                "cannot open foreign.gltf: it contains only points or lines, no triangles"
            );
        }
    }

    #[test]
    fn coordinates_beyond_the_bound_are_refused() {
        // Within the bound after the transform: fine.
        let m = Foreign {
            node: r#"{"mesh": 0, "scale": [5e17, 5e17, 5e17]}"#,
            ..Foreign::default()
        }
        .load()
        .unwrap();
        assert_eq!(m.bounding_box().size(), Vec3::new(1e18, 5e17, 0.0));
        // The node's scale takes vertex 4 (2, 0, 0) to 2e18.
        let e = Foreign {
            node: r#"{"mesh": 0, "scale": [1e18, 1e18, 1e18]}"#,
            ..Foreign::default()
        }
        .load()
        .unwrap_err();
        assert_eq!(
            e.reason,
            ImportReason::CoordinateTooLarge {
                mesh: 0,
                primitive: 0,
                vertex: 4,
                value: 2e18
            }
        );
        assert!(
            e.to_string()
                .ends_with("has the coordinate 2e18, beyond the limit of ±1e18"),
            "{e}"
        );
        // A finite coordinate near f32::MAX, whose box size would overflow.
        let mut positions = Foreign::default().positions;
        positions[3] = 3e38;
        positions[0] = -3e38;
        let e = Foreign {
            positions,
            ..Foreign::default()
        }
        .load()
        .unwrap_err();
        assert!(
            matches!(e.reason, ImportReason::CoordinateTooLarge { vertex: 0, .. }),
            "{e}"
        );
    }

    #[test]
    fn no_positions() {
        let e = Foreign {
            with_positions: false,
            ..Foreign::default()
        }
        .load()
        .unwrap_err();
        assert_eq!(
            e.reason,
            ImportReason::MissingPositions {
                mesh: 0,
                primitive: 0
            }
        );
    }

    #[test]
    fn a_mirrored_gfxlab_file_keeps_its_polygons_facing_out() {
        // The cube placed by a node that mirrors X: the same six quads,
        // each wound the other way so that it still faces out.
        let cube = shapes::cube();
        let text = crate::io::write_gltf(&cube);
        let mirrored = text.replacen(r#""mesh": 0"#, r#""mesh": 0, "scale": [-1, 1, 1]"#, 1);
        assert_ne!(mirrored, text);
        let m = load_mesh_bytes("mirrored.gltf", mirrored.as_bytes(), None).unwrap();
        let expected = cube
            .transformed(glam::Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)))
            .flipped();
        assert_eq!(m, expected);
        assert_eq!(MeshStats::of(&m).quads, 6);
        for (face, normal) in m.faces().zip(m.face_normals()) {
            let centre: Vec3 = face.iter().map(|&i| m.positions()[i as usize]).sum();
            assert!(normal.dot(centre) > 0.0, "{face:?} faces in");
        }
    }
}
