//! `gfxlab tune`, run as a user would run it, and the rules it writes read
//! back by `stencil` and `subdivide`.

use std::process::Output;

mod common;
use common::{asset_path, gfxlab, temp_path};

fn run(command: &str, args: &[&str]) -> Output {
    gfxlab()
        .arg(command)
        .args(args)
        .output()
        .expect("run gfxlab")
}

/// Runs `command` with `args` and checks that it succeeded.
fn ok(command: &str, args: &[&str]) -> Output {
    let output = run(command, args);
    assert!(
        output.status.success(),
        "{command} {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

fn json_of(output: &Output) -> serde_json::Value {
    serde_json::from_slice(&output.stdout).unwrap_or_else(|e| {
        panic!(
            "not JSON ({e}): {}\n{}",
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        )
    })
}

fn number(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// From the exam's weights, the regular target at valence 5: exit 0, the
/// issue's fields, and a rule file that `stencil` reads back with the same
/// spectrum.
#[test]
fn the_regular_target_is_reached_and_its_file_reproduces_it() {
    let out = temp_path("tuned-5.json");
    let path = out.to_str().expect("utf-8 path");
    let output = ok(
        "tune",
        &[
            "--valence",
            "5",
            "--start",
            "exam",
            "--target",
            "regular",
            "--out",
            path,
            "--json",
        ],
    );
    let j = json_of(&output);
    for key in [
        "reached",
        "lambda",
        "mu",
        "c1",
        "curvature",
        "iterations",
        "objective",
        "weights",
    ] {
        assert!(!j[key].is_null(), "{key} missing: {j}");
    }
    assert_eq!(j["reached"], true);
    assert_eq!(j["c1"], true);
    assert!((number(&j["lambda"][0]) - 0.5).abs() <= 1e-6);
    assert!(number(&j["mu"]) <= 0.25 + 1e-5);
    assert_eq!(j["curvature"]["verdict"], "bounded");
    assert!(j["iterations"].as_u64().expect("count") > 0);
    assert_eq!(
        j["weights"]["straight"]["q"].as_array().expect("q").len(),
        5
    );
    let stencil = ok("stencil", &["--valence", "5", "--rules", path, "--json"]);
    let s = json_of(&stencil);
    assert_eq!(s["rules"], "custom");
    assert_eq!(s["c1"], true);
    assert!((number(&s["subdominant"][0]) - number(&j["lambda"][0])).abs() < 1e-12);
    assert!((number(&s["curvature"]["mu"]) - number(&j["mu"])).abs() < 1e-12);
    // The rest of the spectrum: every non-unit eigenvalue but the pair at most ¼.
    let moduli: Vec<f64> = s["eigenvalues"]
        .as_array()
        .expect("eigenvalues")
        .iter()
        .map(|e| number(&e[0]).hypot(number(&e[1])))
        .collect();
    assert!(moduli[3..].iter().all(|&m| m <= 0.25 + 1e-5), "{moduli:?}");
    // And subdivide uses it.
    let patch = asset_path("patch_v5.glb");
    let patch = patch.to_str().expect("utf-8 path");
    let sub = ok(
        "subdivide",
        &["--in", patch, "--levels", "1", "--rules", path, "--json"],
    );
    assert_eq!(json_of(&sub)["rules"], "custom");
}

/// Catmull–Clark with only the vertex rule free cannot bound the curvature
/// at valence 5: exit 1, and the message names the saddle eigenvalue the
/// vertex rule cannot move.
#[test]
fn catmull_clark_misses_bounded_curvature_and_says_why() {
    let output = run(
        "tune",
        &[
            "--valence",
            "5",
            "--scheme",
            "catmull-clark",
            "--target",
            "bounded-curvature",
            "--json",
        ],
    );
    assert_eq!(output.status.code(), Some(1));
    let j = json_of(&output);
    assert_eq!(j["reached"], false);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("0.340107"), "{stderr}");
    assert!(stderr.contains("cannot move it"), "{stderr}");
    let w = &j["weights"];
    let sum = number(&w["centre"]) + 5.0 * (number(&w["neighbour"]) + number(&w["face"]));
    assert!((sum - 1.0).abs() < 1e-12, "{w}");
}

#[test]
fn kobbelt_tunes_to_lambda_one_half_at_valence_five() {
    let output = ok(
        "tune",
        &[
            "--valence",
            "5",
            "--start",
            "kobbelt",
            "--target",
            "lambda=0.5",
        ],
    );
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("target lambda=0.5: reached"), "{text}");
    assert!(text.contains("C1 holds"), "{text}");
}

/// `--target curvature-variation` from Kobbelt's weights at valence 3:
/// exit 0, C1, the variation before and after in the JSON (a tenth of the
/// start's or less) and in the text.
#[test]
fn the_curvature_variation_target_settles_with_c1() {
    let args = [
        "--valence",
        "3",
        "--start",
        "kobbelt",
        "--target",
        "curvature-variation",
    ];
    let j = json_of(&ok("tune", &[&args[..], &["--json"]].concat()));
    assert_eq!(j["target"], "curvature-variation");
    assert_eq!(j["reached"], true, "{j}");
    assert_eq!(j["c1"], true);
    let (start, tuned) = (number(&j["start"]["variation"]), number(&j["variation"]));
    assert!(tuned < start / 10.0, "{start} to {tuned}");
    let text = String::from_utf8_lossy(&ok("tune", &args).stdout).into_owned();
    assert!(
        text.contains("target curvature-variation: reached")
            && text.contains("curvature variation over 6 levels"),
        "{text}"
    );
}

#[test]
fn bad_input_is_exit_two_with_a_message() {
    for args in [
        "--valence 2 --target regular",
        "--valence 4 --target regular",
        "--valence 17 --target regular",
        "--valence 5 --target smooth",
        "--valence 5 --target lambda=1.5",
        "--valence 5 --target regular --start nonsense",
        "--valence 5 --target regular --start missing/rules.json",
        "--valence 5 --target regular --symmetry sideways",
    ] {
        let output = run("tune", &args.split(' ').collect::<Vec<_>>());
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.starts_with("gfxlab: "), "{args:?}: {stderr}");
    }
}

/// `--rules li-ma-bao` where the other presets go: stencil reports the
/// regular spectrum with bounded curvature.
#[test]
fn li_ma_bao_is_a_preset_of_the_command_line() {
    let output = ok(
        "stencil",
        &["--valence", "5", "--rules", "li-ma-bao", "--json"],
    );
    let j = json_of(&output);
    assert_eq!(j["rules"], "li-ma-bao");
    assert!((number(&j["subdominant"][0]) - 0.5).abs() < 1e-9);
    assert_eq!(j["curvature"]["verdict"], "bounded");
    let patch = asset_path("patch_v5.glb");
    let patch = patch.to_str().expect("utf-8 path");
    let sub = ok(
        "subdivide",
        &[
            "--in",
            patch,
            "--levels",
            "1",
            "--rules",
            "li-ma-bao",
            "--json",
        ],
    );
    assert_eq!(json_of(&sub)["rules"], "li-ma-bao");
}

/// `screenshot --tune`: the figure waits for the tune and shows the Tune
/// tab with the tuned weights, unlike the editor alone; a bad target, or
/// `--tune` without `--stencil`, is exit 2.
#[test]
fn screenshot_waits_for_a_tune() {
    let (tuned, plain) = (temp_path("tuned.png"), temp_path("plain.png"));
    let base = "screenshot --topic subdivision --asset patch_v5 --size 960x640 --stencil 5";
    for (out, extra) in [(&tuned, " --tune regular"), (&plain, "")] {
        let line = format!("{base}{extra}");
        let mut args: Vec<&str> = line.split(' ').collect();
        args.push("--out");
        args.push(out.to_str().expect("utf-8 path"));
        let output = gfxlab().args(&args).output().expect("run gfxlab");
        assert!(
            output.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let (a, b) = (
        image::open(&tuned).expect("a PNG").to_rgba8(),
        image::open(&plain).expect("a PNG").to_rgba8(),
    );
    assert_eq!(a.dimensions(), (960, 640));
    assert_ne!(a.as_raw(), b.as_raw(), "the tune changed nothing on screen");
    for bad in [
        format!("{base} --tune smooth"),
        "screenshot --topic subdivision --tune regular".to_owned(),
    ] {
        let mut args: Vec<&str> = bad.split(' ').collect();
        let out = temp_path("refused.png");
        args.push("--out");
        args.push(out.to_str().expect("utf-8 path"));
        let output = gfxlab().args(&args).output().expect("run gfxlab");
        assert_eq!(output.status.code(), Some(2), "{bad}");
        assert!(!out.exists(), "{bad}: a picture was written");
    }
}
