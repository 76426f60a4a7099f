//! `gfxlab stencil`, run as a user would run it.

use std::process::Output;

mod common;
use common::{gfxlab, temp_path};

fn run(args: &[&str]) -> Output {
    gfxlab()
        .arg("stencil")
        .args(args)
        .output()
        .expect("run gfxlab")
}

fn json(args: &[&str]) -> serde_json::Value {
    let mut all = args.to_vec();
    all.push("--json");
    let output = run(&all);
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).expect("valid JSON")
}

fn pair(v: &serde_json::Value) -> (f64, f64) {
    (v[0].as_f64().expect("re"), v[1].as_f64().expect("im"))
}

fn catmull_clark_lambda(n: usize) -> f64 {
    let c = (std::f64::consts::TAU / n as f64).cos();
    let h = (std::f64::consts::PI / n as f64).cos();
    (5.0 + c + h * (2.0 * (9.0 + c)).sqrt()) / 16.0
}

#[test]
fn json_has_every_field_of_the_issue() {
    let j = json(&["--valence", "5"]);
    assert_eq!(j["valence"], 5);
    assert_eq!(j["scheme"], "interpolating");
    assert_eq!(j["rules"], "exam");
    // Three rings: 1 + 12n vertices.
    assert_eq!(j["size"], 61);
    let eigenvalues = j["eigenvalues"].as_array().expect("array");
    assert_eq!(eigenvalues.len(), 61);
    let moduli: Vec<f64> = eigenvalues
        .iter()
        .map(|e| {
            let (re, im) = pair(e);
            re.hypot(im)
        })
        .collect();
    for w in moduli.windows(2) {
        assert!(w[0] >= w[1] - 1e-7, "not by modulus: {w:?}");
    }
    assert!((moduli[0] - 1.0).abs() < 1e-9);
    let (re, im) = pair(&j["subdominant"]);
    assert!(re > 0.4 && re < 0.6 && im.abs() < 1e-9, "{re} {im}");
    assert_eq!(pair(&eigenvalues[1]), (re, im));
    for key in [
        "affine",
        "subdominant_real_double",
        "dominant_gap",
        "characteristic_map_regular",
    ] {
        assert!(j["conditions"][key].is_boolean(), "{key}");
        assert!(j["explanations"][key].is_string(), "{key}");
    }
    assert_eq!(j["c1"], true);
    assert!(
        j["verdict"]
            .as_str()
            .expect("text")
            .starts_with("C1 conditions hold")
    );
}

#[test]
fn catmull_clark_matches_the_closed_form() {
    for n in [3usize, 5, 6, 8, 12] {
        let j = json(&["--valence", &n.to_string(), "--scheme", "catmull-clark"]);
        assert_eq!(j["scheme"], "catmull-clark");
        assert_eq!(j["size"], 6 * n + 1);
        let (re, im) = pair(&j["subdominant"]);
        assert!((re - catmull_clark_lambda(n)).abs() < 1e-9, "n={n}: {re}");
        assert!(im.abs() < 1e-12);
        assert_eq!(j["c1"], true, "n={n}");
    }
}

#[test]
fn valence_four_is_one_half_under_every_preset() {
    for rules in ["exam", "kobbelt", "opposite"] {
        let j = json(&["--valence", "4", "--rules", rules]);
        assert_eq!(j["rules"], rules);
        let (re, _) = pair(&j["subdominant"]);
        assert!((re - 0.5).abs() < 1e-9, "{rules}: {re}");
        let (re2, _) = pair(&j["lambda2"]);
        assert!((re2 - 0.5).abs() < 1e-9, "{rules}: {re2}");
        assert_eq!(j["conditions"]["subdominant_real_double"], true);
    }
}

#[test]
fn tension_and_rule_files_change_the_spectrum() {
    let base = json(&["--valence", "5"]);
    let tense = json(&["--valence", "5", "--tension", "0.1"]);
    assert_eq!(tense["tension"], 0.1);
    assert_ne!(base["subdominant"], tense["subdominant"]);
    // A saved rule file whose weights do not sum to 1 is not affine.
    let mut set = gfxlab_core::subdivision::RuleSet::default();
    set.entries.get_mut(&5).expect("entry").straight.q[2] += 0.25;
    let path = temp_path("broken.json");
    std::fs::write(&path, set.to_json()).expect("write rules");
    let j = json(&["--valence", "5", "--rules", path.to_str().expect("utf-8")]);
    assert_eq!(j["rules"], "custom");
    assert_eq!(j["conditions"]["affine"], false);
    assert_eq!(j["c1"], false);
}

#[test]
fn the_table_names_the_conditions_and_the_verdict() {
    let output = run(&["--valence", "6", "--rules", "opposite"]);
    assert!(output.status.success());
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("Valence 6"), "{text}");
    assert!(text.contains("73 × 73"), "{text}");
    for name in [
        "affine",
        "subdominant real double",
        "dominant gap",
        "characteristic map regular",
    ] {
        assert!(text.contains(name), "{name} missing: {text}");
    }
    // Opposite-only at an even valence: ½ comes three times (modes 1, 3, 5).
    assert!(text.contains("[no ] dominant gap"), "{text}");
    assert!(text.contains("Not C1"), "{text}");
    let output = run(&["--valence", "3", "--scheme", "catmull-clark"]);
    assert!(String::from_utf8_lossy(&output.stdout).contains("C1 conditions hold"));
}

#[test]
fn bad_arguments_exit_2_with_a_message() {
    let missing = temp_path("missing-rules.json");
    let garbage = temp_path("garbage.json");
    std::fs::write(&garbage, "not json").expect("write");
    let cases: Vec<Vec<String>> = vec![
        vec!["--valence".into(), "2".into()],
        vec!["--valence".into(), "17".into()],
        vec!["--valence".into(), "0".into()],
        vec!["--valence".into(), "five".into()],
        vec![],
        vec![
            "--valence".into(),
            "5".into(),
            "--tension".into(),
            "0.5".into(),
        ],
        vec![
            "--valence".into(),
            "5".into(),
            "--tension".into(),
            "-0.1".into(),
        ],
        vec![
            "--valence".into(),
            "5".into(),
            "--tension".into(),
            "NaN".into(),
        ],
        vec![
            "--valence".into(),
            "5".into(),
            "--rules".into(),
            "nosuch".into(),
        ],
        vec![
            "--valence".into(),
            "5".into(),
            "--rules".into(),
            missing.display().to_string(),
        ],
        vec![
            "--valence".into(),
            "5".into(),
            "--rules".into(),
            garbage.display().to_string(),
        ],
        vec![
            "--valence".into(),
            "5".into(),
            "--scheme".into(),
            "loop".into(),
        ],
    ];
    for args in cases {
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let output = run(&refs);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        assert!(output.stdout.is_empty(), "{args:?}");
        let err = String::from_utf8_lossy(&output.stderr);
        assert!(!err.trim().is_empty(), "{args:?}: no message");
    }
    let err = String::from_utf8_lossy(&run(&["--valence", "17"]).stderr).into_owned();
    assert!(err.contains("3 to 16"), "{err}");
}

#[test]
fn kobbelt_face_points_come_from_the_edge_points_unless_asked_otherwise() {
    let paper = json(&["--valence", "5", "--rules", "kobbelt"]);
    let tensor = json(&[
        "--valence",
        "5",
        "--rules",
        "kobbelt",
        "--faces",
        "tensor-product",
    ]);
    let same = json(&[
        "--valence",
        "5",
        "--rules",
        "kobbelt",
        "--faces",
        "from-edge-points",
    ]);
    assert_eq!(paper["subdominant"], same["subdominant"]);
    assert_eq!(same["rules"], "kobbelt");
    assert_eq!(tensor["rules"], "custom");
    let ((a, _), (b, _)) = (pair(&paper["subdominant"]), pair(&tensor["subdominant"]));
    assert!((a - b).abs() > 1e-4, "{a} vs {b}");
    assert_eq!(paper["c1"], true);
    let output = run(&["--valence", "5", "--faces", "diagonal"]);
    assert_eq!(output.status.code(), Some(2));
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(err.contains("no face rule called"), "{err}");
    assert!(err.contains("tensor-product or from-edge-points"), "{err}");
}

/// The ring's Gaussian curvature beside the verdict: it grows for
/// Catmull–Clark at valence 5 (μ > λ²) and settles for Li–Ma–Bao
/// (μ = λ²), six levels each, in the JSON and the table.
#[test]
fn the_ring_curvature_follows_the_verdict() {
    for (args, verdict, trend) in [
        (
            &["--valence", "5", "--scheme", "catmull-clark"][..],
            "unbounded",
            "grows",
        ),
        (
            &["--valence", "5", "--rules", "li-ma-bao"][..],
            "bounded",
            "settles",
        ),
    ] {
        let j = json(args);
        assert_eq!(j["curvature"]["verdict"], verdict, "{args:?}");
        let ring = &j["ring_curvature"];
        assert_eq!(ring["trend"], trend, "{args:?}");
        let levels = ring["levels"].as_array().expect("levels");
        assert_eq!(levels.len(), 6, "{args:?}");
        for (i, l) in levels.iter().enumerate() {
            assert_eq!(l["level"], i + 1);
            let (min, max, largest) = (
                l["min"].as_f64().expect("min"),
                l["max"].as_f64().expect("max"),
                l["max_abs"].as_f64().expect("max_abs"),
            );
            assert!(min <= max && largest >= max.abs().max(min.abs()) - 1e-15);
        }
        let table = run(args);
        let text = String::from_utf8_lossy(&table.stdout);
        assert!(
            text.contains(&format!("{trend} (×")) && text.contains("as the verdict says"),
            "{text}"
        );
    }
}
