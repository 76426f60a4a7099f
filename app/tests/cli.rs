//! The command line, run as a user would run it.

use std::path::{Path, PathBuf};

use image::GenericImageView as _;

mod common;
use common::{asset_path, data_path, gfxlab, temp_path};

#[test]
fn info_json_reports_the_cube_exactly() {
    let output = gfxlab()
        .args(["info", "--json"])
        .arg(asset_path("cube.glb"))
        .output()
        .expect("run gfxlab");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).expect("valid JSON");
    assert_eq!(json["vertices"], 8);
    assert_eq!(json["edges"], 12);
    assert_eq!(json["faces"], 6);
    assert_eq!(json["quads"], 6, "gfxlab's own glTF gives back its quads");
    assert_eq!(json["triangles"], 0);
    assert_eq!(json["boundary_edges"], 0);
    assert_eq!(json["euler_characteristic"], 2);
    assert_eq!(json["valence_histogram"]["3"], 8);
    assert_eq!(
        json["bounding_box"]["min"],
        serde_json::json!([-1.0, -1.0, -1.0])
    );
    assert_eq!(
        json["bounding_box"]["max"],
        serde_json::json!([1.0, 1.0, 1.0])
    );
}

#[test]
fn info_table_for_an_obj_keeps_the_quad() {
    let output = gfxlab()
        .arg("info")
        .arg(data_path("quad_pyramid.obj"))
        .output()
        .expect("run gfxlab");
    assert!(output.status.success());
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("triangles           4"), "{text}");
    assert!(text.contains("quads               1"), "{text}");
    assert!(text.contains("euler characteristic  2"), "{text}");
}

#[test]
fn info_on_a_bad_file_exits_2_with_a_message_naming_it() {
    for name in ["truncated.glb", "does-not-exist.glb"] {
        let output = gfxlab()
            .arg("info")
            .arg(data_path(name))
            .output()
            .expect("run gfxlab");
        assert_eq!(output.status.code(), Some(2), "{name}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(name), "{name}: {stderr}");
        assert!(output.stdout.is_empty());
    }
}

#[test]
fn screenshot_writes_a_full_frame_png_without_a_display() {
    let out = temp_path("shot.png");
    let output = gfxlab()
        .args([
            "screenshot",
            "--size",
            "640x400",
            "--asset",
            "torus",
            "--out",
        ])
        .arg(&out)
        .output()
        .expect("run gfxlab");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let image = image::open(&out).expect("a PNG").to_rgba8();
    assert_eq!(image.dimensions(), (640, 400));
    // The middle of the frame is the viewport showing the torus: not one flat colour.
    let centre: Vec<_> = (0..40)
        .flat_map(|dy| (0..40).map(move |dx| (300 + dx, 180 + dy)))
        .map(|(x, y)| *image.get_pixel(x, y))
        .collect();
    let distinct: std::collections::HashSet<_> = centre.iter().collect();
    assert!(
        distinct.len() > 10,
        "the viewport should show shaded geometry, found {} colours",
        distinct.len()
    );
}

#[test]
fn screenshot_with_a_bad_file_exits_2_and_writes_nothing() {
    let out = temp_path("never.png");
    let output = gfxlab()
        .args(["screenshot", "--open"])
        .arg(data_path("truncated.glb"))
        .arg("--out")
        .arg(&out)
        .output()
        .expect("run gfxlab");
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("truncated.glb"));
    assert!(!out.exists());
}

#[test]
fn screenshot_refuses_unknown_topics_and_sizes() {
    let out = temp_path("x.png");
    for args in [
        vec!["screenshot", "--topic", "nope", "--out"],
        vec!["screenshot", "--size", "0x0", "--out"],
        vec!["screenshot", "--asset", "nope", "--out"],
    ] {
        let output = gfxlab().args(&args).arg(&out).output().expect("run gfxlab");
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        assert!(!output.stderr.is_empty());
    }
}

/// Every file in the bad-input corpus, sorted.
fn bad_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/bad");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("tests/data/bad exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    files.sort();
    files
}

#[test]
fn every_bad_file_is_refused_with_exit_2_and_its_name() {
    let files = bad_files();
    assert!(files.len() >= 15, "the corpus shrank: {}", files.len());
    for file in files {
        let name = file
            .file_name()
            .expect("a name")
            .to_string_lossy()
            .into_owned();
        for json in [false, true] {
            let mut command = gfxlab();
            command.arg("info").arg(&file);
            if json {
                command.arg("--json");
            }
            let output = command.output().expect("run gfxlab");
            assert_eq!(output.status.code(), Some(2), "{name}");
            let stderr = String::from_utf8_lossy(&output.stderr);
            assert!(stderr.contains(&name), "{name}: {stderr}");
            assert!(!stderr.contains("panicked"), "{name}: {stderr}");
            assert!(output.stdout.is_empty(), "{name}");
        }
    }
}

/// Run `gfxlab SUBCOMMAND ARGS… --json`; it must succeed and print one JSON object.
fn json_of(subcommand: &str, args: &[&str]) -> serde_json::Value {
    let output = gfxlab()
        .arg(subcommand)
        .args(args)
        .arg("--json")
        .output()
        .expect("run gfxlab");
    assert!(
        output.status.success(),
        "{subcommand} {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).expect("valid JSON")
}

fn ray_json(args: &[&str]) -> serde_json::Value {
    json_of("ray", args)
}

#[test]
fn ray_json_for_an_outside_hit_follows_the_contract() {
    let json = ray_json(&[
        "--eye", "0,0,-5", "--dir", "0,0,1", "--center", "0,0,0", "--radius", "1",
    ]);
    assert_eq!(json["a"], 1.0);
    assert_eq!(json["b"], -10.0);
    assert_eq!(json["c"], 24.0);
    // Stable solver (the default): 4a(r² − l²) with l = 0.
    assert_eq!(json["discriminant"], 4.0);
    assert_eq!(json["roots"], serde_json::json!([4.0, 6.0]));
    assert_eq!(json["case"], "outside");
    assert_eq!(json["tangent"], false);
    assert_eq!(json["hit"]["t"], 4.0);
    assert_eq!(json["hit"]["point"], serde_json::json!([0.0, 0.0, -1.0]));
    assert_eq!(json["hit"]["normal"], serde_json::json!([0.0, 0.0, -1.0]));
}

#[test]
fn ray_json_inside_miss_behind_and_tangent() {
    let inside = ray_json(&[
        "--eye", "0,0,0", "--dir", "0,0,2", "--center", "0,0,0", "--radius", "1", "--solver",
        "textbook",
    ]);
    assert_eq!(inside["case"], "inside");
    assert_eq!(inside["roots"], serde_json::json!([-0.5, 0.5]));
    assert_eq!(
        inside["hit"]["normal"],
        serde_json::json!([0.0, 0.0, -1.0]),
        "inward normal C − P"
    );
    let miss = ray_json(&[
        "--eye", "0,3,-5", "--dir", "0,0,1", "--center", "0,0,0", "--radius", "1",
    ]);
    assert_eq!(miss["case"], "miss");
    assert_eq!(miss["roots"], serde_json::json!([]));
    assert!(miss["hit"].is_null());
    let behind = ray_json(&[
        "--eye", "0,0,5", "--dir", "0,0,1", "--center", "0,0,0", "--radius", "1",
    ]);
    assert_eq!(behind["case"], "behind");
    assert!(behind["hit"].is_null());
    let tangent = ray_json(&[
        "--eye", "0,1,-5", "--dir", "0,0,1", "--center", "0,0,0", "--radius", "1", "--solver",
        "textbook",
    ]);
    assert_eq!(tangent["tangent"], true);
    assert_eq!(tangent["discriminant"], 0.0);
    assert_eq!(tangent["case"], "outside");
}

#[test]
fn ray_far_tiny_sphere_breaks_textbook_f32_only() {
    let scene = [
        "--eye", "0,0,0", "--dir", "0,0,1", "--center", "0,0,4100", "--radius", "1",
    ];
    let stable: Vec<&str> = scene.iter().copied().chain(["--float", "f32"]).collect();
    let json = ray_json(&stable);
    assert_eq!(json["case"], "outside");
    let t1 = json["roots"][0].as_f64().expect("t1");
    assert!((t1 - 4099.0).abs() < 0.01, "stable f32 t1 = {t1}");
    let textbook: Vec<&str> = scene
        .iter()
        .copied()
        .chain(["--float", "f32", "--solver", "textbook"])
        .collect();
    let json = ray_json(&textbook);
    assert!(
        json["tangent"] == true || json["case"] == "miss",
        "textbook f32 should lose the sphere: {json}"
    );
}

#[test]
fn ray_text_explains_the_case() {
    let output = gfxlab()
        .args(["ray", "--preset", "inside"])
        .output()
        .expect("run gfxlab");
    assert!(output.status.success());
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("case    inside"), "{text}");
    assert!(text.contains("inward"), "{text}");
}

#[test]
fn ray_refuses_invalid_input_with_exit_2() {
    for args in [
        vec![
            "--eye", "0,0,0", "--dir", "0,0,0", "--center", "0,0,5", "--radius", "1",
        ],
        vec![
            "--eye", "0,0,0", "--dir", "0,0,1", "--center", "0,0,5", "--radius", "-1",
        ],
        vec![
            "--eye", "0,0,0", "--dir", "0,0,1", "--center", "0,0,5", "--radius", "0",
        ],
        vec![
            "--eye", "nan,0,0", "--dir", "0,0,1", "--center", "0,0,5", "--radius", "1",
        ],
        vec![
            "--eye", "0,0", "--dir", "0,0,1", "--center", "0,0,5", "--radius", "1",
        ],
        vec!["--eye", "0,0,0", "--dir", "0,0,1", "--center", "0,0,5"],
        vec!["--preset", "sideways"],
    ] {
        let output = gfxlab()
            .arg("ray")
            .args(&args)
            .output()
            .expect("run gfxlab");
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        assert!(!output.stderr.is_empty(), "{args:?}");
        assert!(output.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn screenshot_of_the_ray_topic() {
    let out = temp_path("ray.png");
    let output = gfxlab()
        .args([
            "screenshot",
            "--topic",
            "ray",
            "--preset",
            "inside",
            "--size",
            "800x500",
            "--out",
        ])
        .arg(&out)
        .output()
        .expect("run gfxlab");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(image::open(&out).expect("PNG").dimensions(), (800, 500));
}

fn sphere_json(args: &[&str]) -> serde_json::Value {
    json_of("sphere", args)
}

#[test]
fn sphere_json_follows_the_contract() {
    let json = sphere_json(&["--method", "icosahedron", "--budget", "2000"]);
    assert_eq!(json["method"], "icosahedron");
    assert_eq!(json["level"], 3);
    assert!(json["frequency"].is_null() && json["rings"].is_null() && json["segments"].is_null());
    assert_eq!(json["budget"], 2000);
    assert_eq!(
        (
            json["triangles"].as_u64(),
            json["vertices"].as_u64(),
            json["edges"].as_u64()
        ),
        (Some(1280), Some(642), Some(1920))
    );
    assert_eq!(json["euler"], 2);
    for key in [
        "max_deviation",
        "mean_deviation",
        "area_ratio",
        "min_angle_deg",
        "max_angle_deg",
    ] {
        assert!(json[key].as_f64().is_some_and(|v| v > 0.0), "{key}: {json}");
    }
    // A tessellation lies inside the sphere: both errors are negative.
    assert!(json["area_error"].as_f64().is_some_and(|v| v < 0.0));
    assert!(json["volume_error"].as_f64().is_some_and(|v| v < 0.0));

    let level0 = sphere_json(&["--method", "icosahedron", "--level", "0"]);
    assert!(level0["budget"].is_null());
    let deviation = level0["max_deviation"].as_f64().expect("a number");
    assert!(
        (deviation - 0.205_346).abs() < 1e-6,
        "published face-centre error: {deviation}"
    );

    let uv = sphere_json(&["--method", "uv", "--rings", "5", "--segments", "8"]);
    assert_eq!(
        (uv["rings"].as_u64(), uv["segments"].as_u64()),
        (Some(5), Some(8))
    );
    assert_eq!(uv["triangles"], 2 * 8 * (5 - 2));
    assert_eq!(uv["vertices"], 8 * (5 - 2) + 2);

    let geodesic = sphere_json(&["--method", "geodesic-octahedron", "--frequency", "5"]);
    assert_eq!(geodesic["frequency"], 5);
    assert_eq!(geodesic["triangles"], 8 * 25);
}

#[test]
fn sphere_out_writes_a_mesh_that_info_reads_back() {
    for extension in ["glb", "gltf", "obj"] {
        let out = temp_path(&format!("sphere.{extension}"));
        let output = gfxlab()
            .args(["sphere", "--method", "octahedron", "--level", "2", "--out"])
            .arg(&out)
            .output()
            .expect("run gfxlab");
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        let info = gfxlab()
            .args(["info", "--json"])
            .arg(&out)
            .output()
            .expect("run gfxlab");
        let json: serde_json::Value = serde_json::from_slice(&info.stdout).expect("JSON");
        assert_eq!(json["faces"], 128, "{extension}");
        assert_eq!(json["triangles"], 128, "{extension}");
        assert_eq!(json["vertices"], 66, "{extension}");
        assert_eq!(json["euler_characteristic"], 2, "{extension}");
    }
}

#[test]
fn sphere_refuses_bad_requests_with_exit_2() {
    let cases: [(&[&str], &str); 6] = [
        (&["--method", "icosahedron", "--budget", "10"], "20"),
        (
            &["--method", "dodecahedron", "--budget", "100"],
            "dodecahedron",
        ),
        (&["--method", "uv", "--level", "3"], "--level"),
        (&["--method", "icosahedron", "--level", "12"], "GB"),
        (
            &["--method", "uv", "--rings", "2", "--segments", "8"],
            "rings",
        ),
        (&["--budget", "100"], "--method"),
    ];
    for (args, needle) in cases {
        let output = gfxlab()
            .arg("sphere")
            .args(args)
            .output()
            .expect("run gfxlab");
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}

fn subdivide_json(file: &Path, args: &[&str]) -> serde_json::Value {
    let mut all: Vec<String> = vec!["--in".into(), file.display().to_string()];
    all.extend(args.iter().map(|s| (*s).to_owned()));
    let refs: Vec<&str> = all.iter().map(String::as_str).collect();
    json_of("subdivide", &refs)
}

#[test]
fn subdivide_json_follows_the_contract() {
    let cube = asset_path("cube.glb");
    for scheme in ["interpolating", "catmull-clark"] {
        for (levels, v, e, f) in [(1, 26, 48, 24), (2, 98, 192, 96), (3, 386, 768, 384)] {
            let json = subdivide_json(
                &cube,
                &["--levels", &levels.to_string(), "--scheme", scheme],
            );
            assert_eq!(json["scheme"], scheme);
            assert_eq!(json["rules"], "exam");
            assert_eq!(json["levels"], levels);
            assert_eq!(json["vertices"], v);
            assert_eq!(json["edges"], e);
            assert_eq!(json["faces"], f);
            assert_eq!(json["boundary_edges"], 0);
            assert_eq!(json["extraordinary"], serde_json::json!({"3": 8}));
        }
    }
    // An open grid: boundary edges double, no interior extraordinary vertex.
    let json = subdivide_json(
        &asset_path("grid.glb"),
        &["--levels", "1", "--rules", "kobbelt"],
    );
    assert_eq!(json["rules"], "kobbelt");
    assert_eq!(json["faces"], 256);
    assert_eq!(json["boundary_edges"], 64);
    assert_eq!(json["extraordinary"], serde_json::json!({}));
    let json = subdivide_json(
        &asset_path("icosa_quads.glb"),
        &["--levels", "2", "--rules", "opposite", "--tension", "0.05"],
    );
    assert_eq!(json["rules"], "opposite");
    assert_eq!(json["tension"], 0.05);
    assert_eq!(json["extraordinary"], serde_json::json!({"3": 20, "5": 12}));
    assert_eq!(json["faces"], 960);
}

#[test]
fn subdivide_splits_non_quads_and_keeps_obj_polygons() {
    // The OBJ pyramid has a quad base and four triangles.
    let json = subdivide_json(&data_path("quad_pyramid.obj"), &["--levels", "1"]);
    assert_eq!(json["split"], true);
    // Linear split: 4 + 4·3 = 16 quads; one more step: 64.
    assert_eq!(json["faces"], 64);
    let json = subdivide_json(
        &data_path("quad_pyramid.obj"),
        &["--levels", "1", "--scheme", "catmull-clark"],
    );
    assert_eq!(json["split"], false);
    assert_eq!(json["faces"], 16);
}

#[test]
fn subdivide_out_writes_a_mesh_that_info_reads_back() {
    for name in ["cube2.glb", "cube2.obj", "cube2.gltf"] {
        let out = temp_path(name);
        let status = gfxlab()
            .args(["subdivide", "--levels", "2", "--in"])
            .arg(asset_path("cube.glb"))
            .arg("--out")
            .arg(&out)
            .output()
            .expect("run gfxlab");
        assert!(
            status.status.success(),
            "{}",
            String::from_utf8_lossy(&status.stderr)
        );
        let json = json_of("info", &[out.to_str().expect("utf-8 path")]);
        assert_eq!(json["quads"], 96, "{name}");
        assert_eq!(json["vertices"], 98, "{name}");
        // And it subdivides again as quads.
        let again = subdivide_json(&out, &["--levels", "1"]);
        assert_eq!(again["faces"], 384, "{name}");
        assert_eq!(again["split"], false, "{name}");
    }
}

#[test]
fn subdivide_refuses_bad_input_with_exit_2_naming_the_file() {
    let corrupt_rules = temp_path("corrupt-rules.json");
    std::fs::write(
        &corrupt_rules,
        "{\"format\": \"gfxlab-rules\", \"version\": 1,",
    )
    .expect("write");
    let cube = asset_path("cube.glb");
    let cube = cube.to_str().expect("utf-8 path");
    let rules = corrupt_rules.to_str().expect("utf-8 path");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["--in", cube, "--levels", "1", "--rules", rules],
            "corrupt-rules.json",
        ),
        (
            vec!["--in", cube, "--levels", "1", "--rules", "bogus"],
            "bogus",
        ),
        (
            vec!["--in", cube, "--levels", "1", "--tension", "0.9"],
            "tension",
        ),
        (vec!["--in", cube, "--levels", "14"], "limit"),
        (
            vec!["--in", cube, "--levels", "1", "--out", "x.png"],
            ".glb",
        ),
        (
            vec!["--in", "/nonexistent/mesh.obj", "--levels", "1"],
            "mesh.obj",
        ),
    ];
    for (args, needle) in cases {
        let output = gfxlab()
            .arg("subdivide")
            .args(&args)
            .output()
            .expect("run gfxlab");
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
    let topology = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/bad_topology");
    let expected = [
        ("degenerate_face.obj", "twice"),
        ("flipped_face.obj", "inconsistent orientation"),
        ("nonmanifold_edge.obj", "shared by 3 faces"),
        ("nonmanifold_vertex.obj", "non-manifold"),
        ("zero_area_face.obj", "no area"),
    ];
    for (name, reason) in expected {
        let output = gfxlab()
            .args(["subdivide", "--levels", "1", "--in"])
            .arg(topology.join(name))
            .output()
            .expect("run gfxlab");
        assert_eq!(output.status.code(), Some(2), "{name}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            stderr.contains(name) && stderr.contains(reason),
            "{name}: {stderr}"
        );
    }
    // OBJ import drops unused vertices; a glTF file keeps them.
    let isolated = temp_path("isolated_vertex.glb");
    let mesh = gfxlab_core::Mesh::new(
        vec![
            glam::Vec3::ZERO,
            glam::Vec3::X,
            glam::Vec3::new(1.0, 0.0, -1.0),
            glam::Vec3::new(0.0, 0.0, -1.0),
            glam::Vec3::splat(5.0),
        ],
        vec![vec![0, 1, 2, 3]],
    )
    .expect("a mesh");
    std::fs::write(&isolated, gfxlab_core::io::write_glb(&mesh)).expect("write");
    let output = gfxlab()
        .args(["subdivide", "--levels", "1", "--in"])
        .arg(&isolated)
        .output()
        .expect("run gfxlab");
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("isolated_vertex.glb") && stderr.contains("vertex 4 is isolated"),
        "{stderr}"
    );
    for file in bad_files() {
        let output = gfxlab()
            .args(["subdivide", "--levels", "1", "--in"])
            .arg(&file)
            .output()
            .expect("run gfxlab");
        let name = file
            .file_name()
            .expect("a name")
            .to_string_lossy()
            .into_owned();
        assert_eq!(output.status.code(), Some(2), "{name}");
        assert!(
            String::from_utf8_lossy(&output.stderr).contains(&name),
            "{name}"
        );
    }
}

#[test]
fn screenshot_of_the_subdivision_topic() {
    let out = temp_path("subdivision.png");
    let output = gfxlab()
        .args([
            "screenshot",
            "--topic",
            "subdivision",
            "--asset",
            "patch_v5",
            "--levels",
            "3",
            "--view",
            "zebra",
            "--compare",
            "catmull-clark",
            "--stencil",
            "5",
            "--size",
            "900x600",
            "--out",
        ])
        .arg(&out)
        .output()
        .expect("run gfxlab");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let image = image::open(&out).expect("a PNG");
    assert_eq!(image.dimensions(), (900, 600));
    let output = gfxlab()
        .args([
            "screenshot",
            "--topic",
            "subdivision",
            "--levels",
            "9",
            "--out",
        ])
        .arg(temp_path("never.png"))
        .output()
        .expect("run gfxlab");
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("levels 0 to 6"));
}

/// `gfxlab state …` for these scene options: the fragment it prints.
fn state_fragment(args: &[&str]) -> String {
    let output = gfxlab()
        .arg("state")
        .args(args)
        .output()
        .expect("run gfxlab");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = String::from_utf8(output.stdout).expect("UTF-8");
    assert_eq!(text.lines().count(), 1, "{text}");
    text.trim().to_owned()
}

/// A screenshot's pixels.
fn screenshot_pixels(args: &[&str], name: &str) -> image::RgbaImage {
    screenshot_pixels_at("800x500", args, name)
}

/// [`screenshot_pixels`] at `size`.
fn screenshot_pixels_at(size: &str, args: &[&str], name: &str) -> image::RgbaImage {
    let out = temp_path(name);
    let output = gfxlab()
        .args(["screenshot", "--size", size])
        .args(args)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("run gfxlab");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    image::open(&out).expect("a PNG").to_rgba8()
}

#[test]
fn a_link_and_a_figure_are_one_thing() {
    for (name, scene) in [
        (
            "ray",
            vec![
                "--topic", "ray", "--preset", "inside", "--float", "f32", "--theme", "light",
            ],
        ),
        (
            "subdivision",
            vec![
                "--topic",
                "subdivision",
                "--asset",
                "patch_v5",
                "--rules",
                "kobbelt",
                "--levels",
                "2",
                "--yaw",
                "40",
                "--pitch",
                "25",
            ],
        ),
    ] {
        let fragment = state_fragment(&scene);
        assert!(fragment.starts_with(&format!("v1/{name}/")), "{fragment}");
        let direct = screenshot_pixels(&scene, &format!("{name}-direct.png"));
        let linked = screenshot_pixels(&["--state", &fragment], &format!("{name}-link.png"));
        assert!(
            direct == linked,
            "{name}: the link's figure differs from the options' figure"
        );
        // A whole link in a file opens the same scene.
        let file = temp_path(&format!("{name}.link"));
        std::fs::write(&file, format!("https://example.org/gfxlab/#{fragment}\n")).expect("write");
        let from_file = screenshot_pixels(
            &["--state", file.to_str().expect("UTF-8 path")],
            &format!("{name}-file.png"),
        );
        assert!(
            direct == from_file,
            "{name}: the link file's figure differs"
        );
    }
}

#[test]
fn bad_links_exit_2_with_the_reason_and_write_nothing() {
    for (link, reason) in [
        ("v2/ray/e30", "newer gfxlab"),
        ("v1/teapot/e30", "no topic called"),
        ("v1/ray/eyJyYXki", "cut short or damaged"),
        ("hello", "not a gfxlab link"),
    ] {
        let out = temp_path("bad-link.png");
        let _ = std::fs::remove_file(&out);
        let output = gfxlab()
            .args(["screenshot", "--state", link, "--out"])
            .arg(&out)
            .output()
            .expect("run gfxlab");
        assert_eq!(output.status.code(), Some(2), "{link}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(reason), "{link}: {stderr}");
        assert!(!out.exists(), "{link}");
    }
    // A link's scene and scene options together: which one is meant?
    let output = gfxlab()
        .args([
            "screenshot",
            "--state",
            "v1/ray/e30",
            "--topic",
            "ray",
            "--out",
            "x.png",
        ])
        .output()
        .expect("run gfxlab");
    assert_eq!(output.status.code(), Some(2));
    // Options refused when typed are refused by `state` too.
    let output = gfxlab()
        .args([
            "state", "--topic", "ray", "--radius", "-1", "--preset", "outside",
        ])
        .output()
        .expect("run gfxlab");
    assert_eq!(output.status.code(), Some(2));
    assert!(output.stdout.is_empty());
}

/// The colour at the centre of the 3D view of an 800×500 figure (the view
/// lies between the topic list and the controls, below the view bar).
fn view_centre(image: &image::RgbaImage) -> [u8; 4] {
    image.get_pixel(300, 240).0
}

fn close(a: [u8; 4], b: [u8; 4], within: u8) -> bool {
    a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= within)
}

#[test]
fn a_figure_waits_for_the_meshes_built_in_the_background() {
    // Level 8 (1,310,720 triangles) and the comparison at its budget are
    // built in the background; level 6 on the UI thread. Both are a lit
    // sphere at the view's centre once built (a spinner and the faint
    // reference sphere before).
    let heavy = [
        "--topic",
        "sphere",
        "--method",
        "icosahedron",
        "--level",
        "8",
    ];
    let light = [
        "--topic",
        "sphere",
        "--method",
        "icosahedron",
        "--level",
        "6",
    ];
    // At 650×500 (the medium layout) the view is 310 points wide, as the
    // wide layout's was at 800×500 when this test was written: level 6's
    // wireframe is as dense as level 8's there, so the two look alike at
    // the point sampled, 130 points into the view (where the sphere is).
    let built = screenshot_pixels_at("650x500", &heavy, "sphere-level8.png");
    let reference = screenshot_pixels_at("650x500", &light, "sphere-level6.png");
    let (a, b) = (built.get_pixel(130, 240).0, reference.get_pixel(130, 240).0);
    assert!(close(a, b, 12), "level 8 {a:?}, level 6 {b:?}");
    // A background-built subdivision level (the torus's 295 k quads of
    // level 5; level 3 is built on the UI thread): the same smooth torus,
    // framed the same way, where a figure that did not wait shows an empty
    // view. (Measured: 1.3 % of the view's pixels differ between the two.)
    let scene = |level| {
        [
            "--topic",
            "subdivision",
            "--asset",
            "torus",
            "--net",
            "off",
            "--wireframe",
            "off",
            "--levels",
            level,
        ]
    };
    let built = screenshot_pixels(&scene("5"), "torus-level5.png");
    let reference = screenshot_pixels(&scene("3"), "torus-level3.png");
    let mut differ = 0;
    let mut pixels = 0;
    for y in 76..498 {
        for x in 172..474 {
            pixels += 1;
            if !close(built.get_pixel(x, y).0, reference.get_pixel(x, y).0, 24) {
                differ += 1;
            }
        }
    }
    assert!(
        differ * 100 <= pixels * 3,
        "{differ} of {pixels} pixels of the view differ between levels 5 and 3"
    );
}

#[test]
fn a_figure_that_cannot_wait_long_enough_exits_2_saying_what_was_running() {
    let out = temp_path("sphere-not-ready.png");
    let output = gfxlab()
        .args(["screenshot", "--size", "800x500", "--timeout", "0"])
        .args([
            "--topic",
            "sphere",
            "--method",
            "icosahedron",
            "--level",
            "8",
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .expect("run gfxlab");
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("still building icosahedron, level 8") && stderr.contains("--timeout"),
        "{stderr}"
    );
    assert!(!out.exists(), "no figure of an unfinished scene");
    for bad in ["-1", "soon", "1e9"] {
        let output = gfxlab()
            .args(["screenshot", "--timeout", bad, "--out"])
            .arg(&out)
            .output()
            .expect("run gfxlab");
        assert_eq!(output.status.code(), Some(2), "--timeout {bad}");
    }
}

/// Found by a user asking for a 5 M-triangle budget: above 1.5 M triangles
/// the view drew only the faint reference sphere. Such meshes are drawn
/// from shared vertices now: at the centre of the level-9 icosphere
/// (5,242,880 triangles) the view shows its lit grey surface (each channel
/// above 90; measured 106, 117, 132) where the faint reference sphere alone
/// is a dark blue, and the torus's
/// level 6 (1,179,648 quads, 2.4 M triangles) covers the view as level 3
/// does, where a view that drew nothing shows the background.
#[test]
fn the_largest_meshes_are_drawn_from_shared_vertices() {
    let sphere = |level| {
        [
            "--topic",
            "sphere",
            "--method",
            "icosahedron",
            "--level",
            level,
        ]
    };
    let huge = screenshot_pixels(&sphere("9"), "sphere-level9.png");
    let centre = view_centre(&huge);
    assert!(
        centre[..3].iter().all(|&c| c > 90),
        "level 9's centre {centre:?}"
    );
    let torus = |level| {
        [
            "--topic",
            "subdivision",
            "--asset",
            "torus",
            "--net",
            "off",
            "--wireframe",
            "off",
            "--levels",
            level,
        ]
    };
    let huge = screenshot_pixels(&torus("6"), "torus-level6.png");
    let small = screenshot_pixels(&torus("3"), "torus-level3-again.png");
    let (mut differ, mut pixels) = (0, 0);
    for y in 76..498 {
        for x in 172..474 {
            pixels += 1;
            if !close(huge.get_pixel(x, y).0, small.get_pixel(x, y).0, 24) {
                differ += 1;
            }
        }
    }
    assert!(
        differ * 100 <= pixels * 3,
        "{differ} of {pixels} pixels of the view differ between levels 6 and 3"
    );
}

/// Figures for slides: `--scale 2` draws the same layout twice as large,
/// `--view-only` keeps the topic's view alone and `--transparent` leaves
/// its background clear, so the sphere sits on the slide's own colour.
#[test]
fn figures_for_slides_scale_crop_and_clear_the_background() {
    let args = [
        "--topic",
        "sphere",
        "--method",
        "icosahedron",
        "--level",
        "3",
    ];
    let one = screenshot_pixels(&args, "figure-1x.png");
    assert_eq!((one.width(), one.height()), (800, 500));
    let mut twice = args.to_vec();
    twice.extend(["--scale", "2"]);
    let two = screenshot_pixels(&twice, "figure-2x.png");
    assert_eq!((two.width(), two.height()), (1600, 1000));
    let mut slide = twice.clone();
    slide.extend(["--view-only", "--transparent"]);
    let view = screenshot_pixels(&slide, "figure-slide.png");
    assert!(
        view.width() < 1600 && view.height() < 1000,
        "{}×{}",
        view.width(),
        view.height()
    );
    let (w, h) = (view.width(), view.height());
    // A corner of the view is background: clear. Its centre is the sphere.
    assert_eq!(view.get_pixel(w / 20, h / 3).0[3], 0, "background");
    assert_eq!(view.get_pixel(w / 2, h / 2).0[3], 255, "the sphere");
    for bad in ["0", "9", "big"] {
        let output = gfxlab()
            .args(["screenshot", "--scale", bad, "--out"])
            .arg(temp_path("never.png"))
            .output()
            .expect("run gfxlab");
        assert_eq!(output.status.code(), Some(2), "--scale {bad}");
    }
}

/// A glTF file with parts gfxlab does not use, written as other tools write
/// them (an animation channel without a `node`, which glTF 2.0 makes
/// optional; a material): it opens, and stderr says what was left out.
#[test]
fn a_gltf_files_unused_parts_are_left_out_with_a_note() {
    let output = gfxlab()
        .args(["info", "--json"])
        .arg(data_path("animation_without_node.gltf"))
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let info: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(info["faces"], 16);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("left out what gfxlab does not use: 1 animation, 1 material"),
        "{stderr}"
    );
}
