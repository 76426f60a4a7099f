//! Inputs found by the fuzz targets in `fuzz/` (and the import bug they were
//! written to catch), fed to the real API exactly as they failed. Each test
//! says which target found it and what was wrong.

use std::path::Path;
use std::time::{Duration, Instant};

use gfxlab_core::io::{ImportReason, load_mesh_file};
use gfxlab_core::mesh::MAX_ELEMENTS;
use gfxlab_core::ray_sphere::{RaySphereQuery, cross_section_basis};
use glam::DVec3;

/// Found by the `ray` target: an eye, direction, centre and radius of
/// subnormal size. `cross_section_basis` worked with `E − C` as given, and
/// the products of subnormal numbers kept too few bits for the second
/// vector to come out perpendicular to the first (`u·v ≈ 4·10⁻⁹`, not an
/// orthonormal basis as documented). Fixed by measuring `E − C` in units of
/// the scene's size first.
#[test]
fn ray_cross_section_basis_of_a_subnormal_scene_is_orthonormal() {
    let query = RaySphereQuery {
        eye: DVec3::new(0.0, 0.0, 0.0),
        direction: DVec3::new(2.121_995_790_5e-314, 1.103_437_811_3e-312, 0.0),
        centre: DVec3::new(0.0, 1.052_708_849_4e-314, 0.0),
        radius: 6.27e-322,
    };
    let (u, v) = cross_section_basis(&query).expect("a valid query");
    assert!((u.length() - 1.0).abs() < 1e-15, "{u}");
    assert!((v.length() - 1.0).abs() < 1e-15, "{v}");
    assert!(u.dot(v).abs() < 1e-15, "u·v = {}", u.dot(v));
    // The eye lies in the plane through C spanned by u and v.
    let f = (query.eye - query.centre) / 1e-314;
    assert!(f.dot(u.cross(v)).abs() < 1e-12);
    assert!(f.dot(v) > 0.0);
}

/// What the `gltf` target was set up to catch: a 3.9 kB file whose 19
/// nodes each use their child twice, so the scene places 2^18 instances of
/// a 192-vertex mesh. Import built every instance (over 50 million
/// vertices, gigabytes, seconds) before comparing the total with the limit.
/// Now the node tree is measured from the accessors' counts first.
#[test]
fn gltf_shared_children_are_refused_before_building() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data/bad/node_tree_expands_past_limit.gltf");
    let start = Instant::now();
    let e = load_mesh_file(&path).expect_err("over the vertex limit");
    let elapsed = start.elapsed();
    assert_eq!(
        e.reason,
        ImportReason::TooLarge {
            what: "the number of vertices of the 262144 mesh instances its nodes place".into(),
            count: 192 << 18,
            limit: MAX_ELEMENTS as u64,
        }
    );
    assert!(
        e.to_string()
            .ends_with("is 50331648, more than the limit of 50000000"),
        "{e}"
    );
    // Nothing was built: milliseconds, not seconds.
    assert!(elapsed < Duration::from_secs(2), "took {elapsed:?}");
}
