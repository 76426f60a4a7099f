//! The command line under hostile input: every corrupt file and every absurd
//! request is refused quickly, with exit code 2, a message naming the file or
//! the figure, no panic, and no output file left behind.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

mod common;
use common::{asset_path, data_path, gfxlab, temp_path};

/// Longest a refusal may take. A limit check, not a benchmark: a refusal
/// normally takes milliseconds.
const TIME_LIMIT: Duration = Duration::from_secs(5);

/// Every file in a folder of `tests/data`, sorted.
fn files_in(folder: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(data_path(folder))
        .unwrap_or_else(|e| panic!("tests/data/{folder}: {e}"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .expect("a file name")
        .to_string_lossy()
        .into_owned()
}

/// Runs `command`, checks it finished within [`TIME_LIMIT`] and was refused as
/// bad input: exit code 2, `needle` in its message, no panic, nothing on
/// stdout. Returns stderr.
fn assert_refused(command: &mut Command, what: &str, needle: &str) -> String {
    let start = Instant::now();
    let output: Output = command.output().expect("run gfxlab");
    let elapsed = start.elapsed();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(
        elapsed < TIME_LIMIT,
        "{what}: took {elapsed:?}, more than {TIME_LIMIT:?}"
    );
    assert!(!stderr.contains("panicked"), "{what}: {stderr}");
    assert_eq!(output.status.code(), Some(2), "{what}: {stderr}");
    assert!(
        stderr.contains(needle),
        "{what}: the message should contain {needle:?}: {stderr}"
    );
    assert!(
        output.stdout.is_empty(),
        "{what}: printed {}",
        String::from_utf8_lossy(&output.stdout)
    );
    stderr
}

/// Why each rule-set file in `tests/data/bad_rules` is refused (a phrase of
/// the message). Files not listed must still be refused, for any reason.
const RULE_REASONS: &[(&str, &str)] = &[
    ("empty.json", "not a gfxlab rule-set file"),
    ("kobbelt_omega_negative.json", "ω = -3"),
    ("negative_version.json", "not a gfxlab rule-set file"),
    ("not_json.json", "not a gfxlab rule-set file"),
    ("truncated.json", "EOF"),
    ("unknown_preset.json", "loop"),
    ("valence_1000.json", "valence 1000"),
    ("valence_4_entry.json", "valence 4"),
    ("valence_not_a_number.json", "\"five\""),
    ("version_2.json", "version 2"),
    ("weight_1e9.json", "1000000000"),
    ("weight_nan_string.json", "NaN"),
    ("weight_overflows_f64.json", "out of range"),
    ("wrong_format_tag.json", "gfxlab-mesh"),
    ("wrong_stencil_length.json", "2 neighbour"),
];

#[test]
fn every_bad_rule_set_is_refused_by_subdivide_with_its_name_and_reason() {
    let files = files_in("bad_rules");
    assert!(files.len() >= 8, "the rule corpus shrank: {}", files.len());
    let names: Vec<String> = files.iter().map(|f| file_name(f)).collect();
    for (listed, _) in RULE_REASONS {
        assert!(
            names.iter().any(|n| n == listed),
            "{listed} is gone from tests/data/bad_rules"
        );
    }
    let cube = asset_path("cube.glb");
    for file in &files {
        let name = file_name(file);
        let mut command = gfxlab();
        command
            .args(["subdivide", "--levels", "1", "--in"])
            .arg(&cube)
            .arg("--rules")
            .arg(file);
        let stderr = assert_refused(&mut command, &name, &name);
        if let Some((_, reason)) = RULE_REASONS.iter().find(|(n, _)| *n == name) {
            assert!(stderr.contains(reason), "{name}: {stderr}");
        }
    }
}

#[test]
fn every_bad_rule_set_is_refused_by_the_subdivision_screenshot() {
    for file in files_in("bad_rules") {
        let name = file_name(&file);
        let out = temp_path(&format!("rules-{name}.png"));
        let mut command = gfxlab();
        command
            .args(["screenshot", "--topic", "subdivision", "--rules"])
            .arg(&file)
            .arg("--out")
            .arg(&out);
        assert_refused(&mut command, &name, &name);
        assert!(!out.exists(), "{name}: a PNG was written");
    }
}

#[test]
fn every_bad_mesh_is_refused_by_subdivide_and_both_screenshot_topics() {
    let files = files_in("bad");
    assert!(files.len() >= 30, "the corpus shrank: {}", files.len());
    for file in files {
        let name = file_name(&file);
        let mut command = gfxlab();
        command
            .args(["subdivide", "--levels", "1", "--in"])
            .arg(&file);
        assert_refused(&mut command, &format!("subdivide {name}"), &name);
        for topic in ["subdivision", "viewer"] {
            let out = temp_path(&format!("{topic}-{name}.png"));
            let mut command = gfxlab();
            command
                .args(["screenshot", "--topic", topic, "--open"])
                .arg(&file)
                .arg("--out")
                .arg(&out);
            assert_refused(&mut command, &format!("screenshot {topic} {name}"), &name);
            assert!(
                !out.exists(),
                "screenshot {topic} {name}: a PNG was written"
            );
        }
    }
}

#[test]
fn every_mesh_that_is_not_a_surface_is_refused_by_subdivide() {
    let files = files_in("bad_topology");
    assert!(files.len() >= 5, "the corpus shrank: {}", files.len());
    for file in files {
        let name = file_name(&file);
        let mut command = gfxlab();
        command
            .args(["subdivide", "--levels", "1", "--in"])
            .arg(&file);
        assert_refused(&mut command, &name, &name);
    }
}

#[test]
fn every_mesh_that_is_not_a_surface_is_refused_by_the_subdivision_screenshot() {
    for file in files_in("bad_topology") {
        let name = file_name(&file);
        let out = temp_path(&format!("topology-{name}.png"));
        let mut command = gfxlab();
        command
            .args(["screenshot", "--topic", "subdivision", "--open"])
            .arg(&file)
            .arg("--out")
            .arg(&out);
        assert_refused(&mut command, &name, &name);
        assert!(!out.exists(), "{name}: a PNG was written");
    }
}

#[test]
fn subdivide_refuses_absurd_levels_with_the_face_count_they_would_need() {
    let cube = asset_path("cube.glb");
    // 6 · 4^30 faces: fits in 64 bits, so the figure is exact.
    let mut command = gfxlab();
    command
        .args(["subdivide", "--levels", "30", "--in"])
        .arg(&cube);
    assert_refused(&mut command, "--levels 30", "6917529027641081856");
    // Beyond 64 bits the count saturates: the message says it is a floor
    // and never prints the saturated u64::MAX as if it were the count.
    for levels in ["31", "64", "4294967295"] {
        let mut command = gfxlab();
        command
            .args(["subdivide", "--levels", levels, "--in"])
            .arg(&cube);
        let message = assert_refused(
            &mut command,
            &format!("--levels {levels}"),
            "would make more than 1.8 \u{d7} 10^19 faces",
        );
        assert!(!message.contains("18446744073709551615"), "{message}");
    }
    let out = temp_path("never-subdivided.obj");
    let mut command = gfxlab();
    command
        .args(["subdivide", "--levels", "30", "--in"])
        .arg(&cube)
        .arg("--out")
        .arg(&out);
    assert_refused(&mut command, "--levels 30 --out", "limit");
    assert!(!out.exists(), "a mesh was written");
}

#[test]
fn sphere_refuses_absurd_sizes() {
    let cases: [&[&str]; 6] = [
        &["--method", "icosahedron", "--level", "40"],
        &["--method", "octahedron", "--level", "4294967295"],
        &[
            "--method",
            "icosahedron",
            "--budget",
            "18446744073709551615",
        ],
        &[
            "--method",
            "uv",
            "--rings",
            "4294967295",
            "--segments",
            "4294967295",
        ],
        &[
            "--method",
            "geodesic-icosahedron",
            "--frequency",
            "4294967295",
        ],
        &["--method", "normalized-cube", "--frequency", "100000"],
    ];
    for args in cases {
        let out = temp_path("never-sphere.glb");
        let mut command = gfxlab();
        command.arg("sphere").args(args).arg("--out").arg(&out);
        let message = assert_refused(&mut command, &format!("{args:?}"), "limit");
        assert!(!out.exists(), "{args:?}: a mesh was written");
        // The saturated u64::MAX is never printed as a count (a budget typed
        // as that number is echoed, as typed).
        let typed = args.contains(&"18446744073709551615");
        assert!(
            typed || !message.contains("18446744073709551615"),
            "{message}"
        );
        assert!(!message.contains("about more"), "{message}");
    }
    // Level 40: 20 · 4^40 triangles do not fit in 64 bits.
    let mut command = gfxlab();
    command.args(["sphere", "--method", "icosahedron", "--level", "40"]);
    assert_refused(
        &mut command,
        "--level 40",
        "would have more than 1.8 \u{d7} 10^19 triangles, more than the limit of 20000000; \
         it would need more than 18 EB of memory",
    );
}

#[test]
fn screenshot_refuses_absurd_image_sizes() {
    for size in [
        "100000x10",
        "10x100000",
        "8193x8193",
        "4294967296x16",
        "0x0",
    ] {
        let out = temp_path("never-sized.png");
        let mut command = gfxlab();
        command
            .args(["screenshot", "--size", size, "--out"])
            .arg(&out);
        assert_refused(&mut command, size, size);
        assert!(!out.exists(), "{size}: a PNG was written");
    }
    let out = temp_path("never-level.png");
    let mut command = gfxlab();
    command
        .args([
            "screenshot",
            "--topic",
            "subdivision",
            "--levels",
            "30",
            "--out",
        ])
        .arg(&out);
    assert_refused(&mut command, "--levels 30", "levels 0 to 6");
    assert!(!out.exists(), "a PNG was written");
}

#[test]
fn numbers_that_are_not_finite_are_refused() {
    let cube = asset_path("cube.glb");
    let cube = cube.to_str().expect("utf-8 path");
    let cases: [(&str, &[&str], &str); 8] = [
        (
            "ray",
            &[
                "--eye", "nan,0,0", "--dir", "0,0,1", "--center", "0,0,5", "--radius", "1",
            ],
            "not a finite number",
        ),
        (
            "ray",
            &[
                "--eye", "0,0,0", "--dir", "0,0,1", "--center", "0,0,5", "--radius", "inf",
            ],
            "not a finite number",
        ),
        (
            "ray",
            &[
                "--eye",
                "-1e308,0,0",
                "--dir",
                "1e308,0,1",
                "--center",
                "1e308,0,5",
                "--radius",
                "1e308",
            ],
            "too large",
        ),
        (
            "sphere",
            &[
                "--method",
                "uv",
                "--rings",
                "3",
                "--segments",
                "3",
                "--radius",
                "nan",
            ],
            "NaN",
        ),
        (
            "sphere",
            &[
                "--method",
                "icosahedron",
                "--level",
                "0",
                "--radius",
                "3e38",
            ],
            "radius",
        ),
        (
            "subdivide",
            &["--in", cube, "--levels", "1", "--tension", "nan"],
            "NaN",
        ),
        (
            "subdivide",
            &["--in", cube, "--levels", "1", "--tension", "-1e308"],
            "tension",
        ),
        (
            "subdivide",
            &[
                "--in", cube, "--levels", "1", "--rules", "kobbelt", "--omega", "inf",
            ],
            "ω",
        ),
    ];
    for (subcommand, args, needle) in cases {
        let mut command = gfxlab();
        command.arg(subcommand).args(args);
        assert_refused(&mut command, &format!("{subcommand} {args:?}"), needle);
    }
}

/// The most memory a refusal may use: heap and other private data, capped
/// for the child process with util-linux's `prlimit --data`. Reading any
/// file of the corpus honestly takes a few megabytes; a reader that trusted
/// a lying count or length (or expanded a node tree before checking it)
/// would need gigabytes, hit the cap and abort instead of answering.
const MEMORY_LIMIT_BYTES: u64 = 512 << 20;

/// `gfxlab` started under [`MEMORY_LIMIT_BYTES`].
fn gfxlab_with_memory_limit() -> Command {
    let prlimit = ["/usr/bin/prlimit", "/bin/prlimit"]
        .into_iter()
        .find(|p| Path::new(p).exists())
        .expect("prlimit (Debian: util-linux) caps the memory of the command under test");
    let mut command = Command::new(prlimit);
    command
        .arg(format!("--data={MEMORY_LIMIT_BYTES}"))
        .arg("--")
        .arg(env!("CARGO_BIN_EXE_gfxlab"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY");
    command
}

#[test]
fn the_memory_cap_is_real() {
    // Under the cap a mesh is still read; a request for more than the cap
    // fails. Without this, the tests below could pass with no cap at all.
    let mut command = gfxlab_with_memory_limit();
    command.arg("info").arg(asset_path("cube.glb"));
    let output = command.output().expect("run gfxlab");
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    // A sphere of 2 million triangles needs about 140 MB at its peak: fine
    // under the cap; 16.8 million (about 1 GB) is not.
    let mut command = gfxlab_with_memory_limit();
    command.args(["sphere", "--method", "octahedron", "--level", "9"]);
    let output = command.output().expect("run gfxlab");
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    let mut command = gfxlab_with_memory_limit();
    command.args(["sphere", "--method", "tetrahedron", "--level", "11"]);
    let output = command.output().expect("run gfxlab");
    assert_ne!(output.status.code(), Some(0), "the cap did not bite");
}

#[test]
fn every_bad_file_is_refused_within_the_memory_cap() {
    for folder in ["bad", "bad_topology"] {
        for file in files_in(folder) {
            let name = file_name(&file);
            let mut command = gfxlab_with_memory_limit();
            command.arg("info").arg(&file);
            if folder == "bad" {
                assert_refused(&mut command, &format!("info {name} (capped)"), &name);
            } else {
                // Not surfaces, but meshes all the same: `info` describes them.
                let output = command.output().expect("run gfxlab");
                assert_eq!(output.status.code(), Some(0), "info {name}: {output:?}");
            }
            let mut command = gfxlab_with_memory_limit();
            command
                .args(["subdivide", "--levels", "1", "--in"])
                .arg(&file);
            assert_refused(&mut command, &format!("subdivide {name} (capped)"), &name);
        }
    }
    for file in files_in("bad_rules") {
        let name = file_name(&file);
        let mut command = gfxlab_with_memory_limit();
        command
            .args(["subdivide", "--levels", "1", "--rules"])
            .arg(&file)
            .arg("--in")
            .arg(asset_path("cube.glb"));
        assert_refused(
            &mut command,
            &format!("subdivide --rules {name} (capped)"),
            &name,
        );
    }
}
