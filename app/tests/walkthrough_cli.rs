//! `gfxlab walkthrough` and `gfxlab screenshot --walkthrough`: the handout
//! holds what it promises, and bad parts, steps and folders are refused
//! with exit code 2 and a message.

mod common;

use common::{gfxlab, succeeds_quietly, temp_path};

fn png_size(path: &std::path::Path) -> (u32, u32) {
    let image = image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (image.width(), image.height())
}

#[test]
fn the_handout_has_a_picture_and_a_section_for_every_step() {
    let walkthrough = gfxlab::walkthrough::Part::B
        .walkthrough()
        .expect("the file reads");
    let dir = temp_path("handout-b");
    let output = gfxlab()
        .args(["walkthrough", "--part", "b", "--size", "900x600", "--out"])
        .arg(&dir)
        .output()
        .expect("runs");
    succeeds_quietly(&output);
    let index = std::fs::read_to_string(dir.join("index.md")).expect("index.md");
    assert!(index.starts_with("# Walkthrough (b): Sphere tessellation to a budget"));
    for (i, step) in walkthrough.steps.iter().enumerate() {
        let n = i + 1;
        let name = format!("step-{n:02}.png");
        assert_eq!(png_size(&dir.join(&name)), (900, 600), "{name}");
        let section = format!(
            "## {n}. {}\n\n![Step {n}: {}]({name})",
            step.title, step.title
        );
        assert!(index.contains(&section), "index.md lacks {section:?}");
        assert!(index.contains(&step.text), "step {n}'s text");
    }
    // The working with the scene's numbers: 20·4³ = 1280 at D = 2000.
    assert!(index.contains("20·4³ = 1280"), "{index}");
    assert!(
        !dir.join(format!("step-{:02}.png", walkthrough.steps.len() + 1))
            .exists()
    );
}

#[test]
fn view_only_pictures_are_the_view_alone() {
    let dir = temp_path("handout-a-view");
    let output = gfxlab()
        .args(["walkthrough", "--part", "a", "--view-only", "--out"])
        .arg(&dir)
        .output()
        .expect("runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (w, h) = png_size(&dir.join("step-01.png"));
    // Narrower than the window by the topic list and the controls, shorter
    // by the menu, the walkthrough bar and the view bar.
    assert!(w < 1280 - 170 - 240 && h < 800 - 60, "{w}×{h}");
    assert!(w > 300 && h > 300, "{w}×{h}");
}

#[test]
fn one_step_as_a_screenshot() {
    let out = temp_path("walkthrough-a-4.png");
    let output = gfxlab()
        .args([
            "screenshot",
            "--walkthrough",
            "a",
            "--step",
            "4",
            "--size",
            "800x600",
            "--out",
        ])
        .arg(&out)
        .output()
        .expect("runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(png_size(&out), (800, 600));
}

fn refused(args: &[&str]) -> String {
    let output = gfxlab().args(args).output().expect("runs");
    assert_eq!(output.status.code(), Some(2), "{args:?}");
    assert!(output.stdout.is_empty());
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn bad_parts_steps_and_folders_are_refused() {
    let out = temp_path("unused");
    let out = out.to_str().expect("a UTF-8 path");
    assert!(
        refused(&["walkthrough", "--part", "d", "--out", out])
            .contains("there is no part \u{201c}d\u{201d}")
    );
    let message = refused(&[
        "screenshot",
        "--walkthrough",
        "a",
        "--step",
        "11",
        "--out",
        out,
    ]);
    assert!(
        message.contains("walkthrough (a) has steps 1 to 10, not 11"),
        "{message}"
    );
    let message = refused(&[
        "screenshot",
        "--walkthrough",
        "a",
        "--step",
        "0",
        "--out",
        out,
    ]);
    assert!(message.contains("counted from 1"), "{message}");
    // A folder that cannot be made: a file stands where it would go.
    let file = temp_path("a-file");
    std::fs::write(&file, b"not a folder").expect("write");
    let message = refused(&[
        "walkthrough",
        "--part",
        "c",
        "--out",
        file.to_str().expect("UTF-8"),
    ]);
    assert!(
        message.starts_with("gfxlab: could not make the folder"),
        "{message}"
    );
}
