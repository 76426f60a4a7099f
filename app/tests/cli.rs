//! The command line, run as a user would run it.

use std::path::{Path, PathBuf};
use std::process::Command;

fn gfxlab() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_gfxlab"));
    // Headless commands must not need a display.
    command.env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY");
    command
}

fn asset_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets")
        .join(name)
}

fn data_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data")
        .join(name)
}

fn temp_path(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gfxlab-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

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
