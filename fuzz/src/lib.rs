//! Helpers shared by the fuzz targets: numbers the fuzzer can steer towards
//! interesting values, and the invariants every imported mesh must keep.

use arbitrary::{Arbitrary, Unstructured};
use gfxlab_core::Mesh;
use gfxlab_core::io::{MAX_COORDINATE, MeshFormat, encode_mesh, load_mesh_bytes, pair_triangles};
use gfxlab_core::stats::MeshStats;

/// A number as the fuzzer chooses it: any bit pattern (NaN, infinities,
/// subnormals, `f64::MAX`), a small integer, or a decimal mantissa with an
/// exponent. Raw bits alone would almost never give an everyday value such
/// as 2 or −0.5.
#[derive(Clone, Copy, Debug)]
pub struct Num(pub f64);

impl<'a> Arbitrary<'a> for Num {
    fn arbitrary(u: &mut Unstructured<'a>) -> arbitrary::Result<Num> {
        Ok(Num(match u.int_in_range(0u8..=3)? {
            0 => f64::from_bits(u.arbitrary()?),
            1 => f64::from(u.arbitrary::<i8>()?),
            2 => f64::from(u.arbitrary::<i16>()?) / 256.0,
            _ => {
                let mantissa = f64::from(u.arbitrary::<i16>()?);
                let exponent = i32::from(u.int_in_range(-40i8..=40)?);
                mantissa * 10f64.powi(exponent)
            }
        }))
    }
}

impl Num {
    /// The value rounded to `f32`.
    pub fn f32(self) -> f32 {
        self.0 as f32
    }
}

/// Meshes with more face corners than this are only checked, not written
/// out and read back.
const LARGE: usize = 100_000;

/// Checks what the importers promise about every mesh they return, and that
/// the mesh survives what the app does with it next (statistics, pairing,
/// writing it out and reading it back).
pub fn check_imported(mesh: &Mesh) {
    assert!(mesh.face_count() >= 1, "an imported mesh has faces");
    for p in mesh.positions() {
        assert!(p.is_finite(), "position {p} is not finite");
        assert!(
            p.abs().max_element() <= MAX_COORDINATE,
            "position {p} is beyond the import bound {MAX_COORDINATE}"
        );
    }
    let size = mesh.bounding_box().size();
    assert!(size.is_finite(), "bounding box size {size} overflowed");
    let mut corners = 0usize;
    for face in mesh.faces() {
        assert!(face.len() >= 3, "face with {} corners", face.len());
        for &i in face {
            assert!((i as usize) < mesh.vertex_count(), "index {i} out of range");
        }
        corners += face.len();
    }
    assert_eq!(corners, mesh.corner_count());
    let stats = MeshStats::of(mesh);
    assert_eq!(stats.faces, mesh.face_count());
    assert_eq!(stats.vertices, mesh.vertex_count());
    for n in mesh.face_normals().into_iter().chain(mesh.vertex_normals()) {
        assert!(n.is_finite(), "normal {n} is not finite");
    }
    let fans: usize = mesh.faces().map(|f| f.len() - 2).sum();
    assert_eq!(mesh.fan_triangles().len(), fans);
    if mesh.corner_count() > LARGE {
        // A file that instances a mesh many times: writing it out twice
        // would take the fuzzer's time (and memory) for nothing new.
        return;
    }

    // Every format gfxlab writes reads back as the same mesh.
    for format in [MeshFormat::Glb, MeshFormat::Obj] {
        let name = format!("again.{}", format.extension());
        let bytes = encode_mesh(mesh, format);
        let back = load_mesh_bytes(&name, &bytes, None)
            .unwrap_or_else(|e| panic!("a written {name} does not read back: {e}"));
        if format == MeshFormat::Glb {
            assert_eq!(&back, mesh, "GLB round trip changed the mesh");
        } else {
            same_polygons(&back, mesh);
        }
    }

    // Pairing (done before subdividing a file's triangles) keeps positions
    // and makes no more quads when run again on its own output.
    let triangles = mesh.face_sizes().filter(|&n| n == 3).count();
    let paired = pair_triangles(mesh);
    assert_eq!(paired.mesh.positions(), mesh.positions());
    assert_eq!(
        paired.quads_made * 2 + paired.unpaired_triangles,
        triangles,
        "pairing lost triangles"
    );
    assert_eq!(
        paired.mesh.face_count() + paired.quads_made,
        mesh.face_count()
    );
    assert_eq!(pair_triangles(&paired.mesh).quads_made, 0);
}

/// The same polygons in the same order, compared by their corner positions
/// (OBJ import may number the vertices differently).
fn same_polygons(a: &Mesh, b: &Mesh) {
    assert_eq!(a.face_count(), b.face_count(), "face count changed");
    for (fa, fb) in a.faces().zip(b.faces()) {
        assert_eq!(fa.len(), fb.len(), "face size changed");
        for (&i, &j) in fa.iter().zip(fb) {
            let (pa, pb) = (a.positions()[i as usize], b.positions()[j as usize]);
            assert_eq!(
                pa.to_array().map(f32::to_bits),
                pb.to_array().map(f32::to_bits),
                "corner moved"
            );
        }
    }
}
