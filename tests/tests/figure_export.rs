//! File > Export figure…: a diagram as SVG and the window as a PNG at 2×,
//! written through the in-app file dialog (this machine has no desktop
//! portal), while the window keeps running. Its own test program: the
//! preference for the in-app dialog is process-wide.

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use gfxlab::{AppState, GfxApp};
use gfxlab_tests::{WINDOW_SIZE, app_harness, save_in_app_dialog};

/// The app on `topic` with the Export figure window opened by its key.
fn export_window_on(topic: &str) -> Harness<'static, GfxApp> {
    gfxlab::files::builtin::prefer_builtin(true);
    let state = AppState {
        topic: topic.to_owned(),
        ..AppState::default()
    };
    let mut harness = app_harness(state, WINDOW_SIZE);
    harness.run();
    harness.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::E,
    );
    harness.run();
    harness
}

fn temp(name: &str) -> std::path::PathBuf {
    let path = std::env::temp_dir().join(format!("gfxlab-figure-{}-{name}", std::process::id()));
    let _ = std::fs::remove_file(&path);
    path
}

#[test]
fn a_diagram_is_exported_as_svg_with_its_labels_as_text() {
    let mut harness = export_window_on("ray");
    harness.get_by_label("Export figure");
    // SVG is for diagrams only: off until one is chosen.
    assert!(
        harness
            .get_by_label("SVG (vectors)")
            .accesskit_node()
            .is_disabled()
    );
    harness
        .get_by_label("Cross-section: the ray, the sphere and the hit")
        .click();
    harness.run();
    harness.get_by_label("SVG (vectors)").click();
    harness.run();
    harness.get_by_label_contains("The figure: 640 \u{d7} 480 points");
    gfxlab_tests::snapshot(&mut harness, "figure_export_window");
    harness.get_by_label("Export\u{2026}").click();
    let out = temp("section.svg");
    let notice = save_in_app_dialog(&mut harness, &out);
    assert!(notice.contains("the section diagram as SVG"), "{notice}");
    let svg = std::fs::read_to_string(&out).expect("the SVG was written");
    assert!(svg.starts_with("<?xml"), "{svg}");
    for label in ["E", "E + D", "C", "t1 = 3", "t2 = 7"] {
        assert!(
            svg.contains(&format!(">{label}</text>")),
            "no text {label:?} in {svg}"
        );
    }
}

#[test]
fn the_window_is_exported_as_a_png_at_twice_its_size() {
    gfxlab::files::builtin::prefer_builtin(true);
    let mut harness = app_harness(AppState::default(), WINDOW_SIZE);
    harness.run();
    harness.get_by_label("File").click();
    harness.run();
    harness
        .get_by_label_contains("Export figure\u{2026}")
        .click();
    harness.run();
    // The defaults: the whole window, PNG at 2×.
    harness.get_by_label_contains("The figure: 2200 \u{d7} 1400 pixels");
    harness.get_by_label("Export\u{2026}").click();
    let out = temp("window.png");
    let notice = save_in_app_dialog(&mut harness, &out);
    assert!(
        notice.contains("the window (2200 \u{d7} 1400 pixels)"),
        "{notice}"
    );
    let image = image::open(&out).expect("a PNG").to_rgba8();
    assert_eq!(image.dimensions(), (2200, 1400));
    // The window itself is as it was: the figure drew on its own copy.
    harness.get_by_label("Export figure");
}

#[test]
fn the_3d_view_alone_is_the_view_without_its_bar_or_the_panels_beside_it() {
    let mut harness = export_window_on("ray");
    harness.get_by_label("The 3D view alone").click();
    harness.run();
    harness.get_by_label("1\u{d7}").click();
    harness.run();
    harness.get_by_label("Export\u{2026}").click();
    let out = temp("ray-3d.png");
    let notice = save_in_app_dialog(&mut harness, &out);
    assert!(notice.contains("the 3D view ("), "{notice}");
    let image = image::open(&out).expect("a PNG").to_rgba8();
    let (w, h) = image.dimensions();
    // The ray topic shows both views side by side, the f(t) plot below and
    // the view bar above: the 3D view is the right half of what is left
    // between the topic list (170) and the controls panel.
    assert!(w > 200 && w < 400, "{w}x{h}");
    assert!(h > 300 && h < 600, "{w}x{h}");
    // Its own background everywhere at the edge: no bar, no panel.
    let background = *image.get_pixel(w - 3, 3);
    assert_eq!(background, *image.get_pixel(w - 3, h - 3), "{w}x{h}");
}
