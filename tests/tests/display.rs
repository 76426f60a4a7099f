//! Projector mode (F5, View menu): the whole UI scaled 1.5× or 2× with
//! high contrast, lines in the 3D view as thick beside it, side panels that
//! can be hidden for the view's sake, and the choice kept between runs.

use egui_kittest::kittest::Queryable as _;
use gfxlab::AppState;
use gfxlab::state::display::{DisplayState, ProjectorScale};
use gfxlab_tests::app_harness;

/// A projector's common resolution, in pixels.
const SIZE: egui::Vec2 = egui::vec2(1280.0, 720.0);

/// The app on `topic` in a 1280×720-pixel window: the harness's size is in
/// points, so at projector mode's zoom the window has that many fewer.
fn on(topic: &str, display: DisplayState) -> egui_kittest::Harness<'static, gfxlab::GfxApp> {
    let zoom = display.zoom();
    let state = AppState {
        topic: topic.to_owned(),
        display,
        ..AppState::default()
    };
    let mut harness = app_harness(state, SIZE / zoom);
    harness.run();
    harness
}

#[test]
fn projector_mode_scales_the_whole_ui() {
    let mut harness = on(
        "ray",
        DisplayState {
            projector: true,
            ..DisplayState::default()
        },
    );
    assert!((harness.ctx.zoom_factor() - 1.5).abs() < 1e-6);
    gfxlab_tests::snapshot(&mut harness, "projector_ray_1_5x");
}

#[test]
fn at_2x_with_the_side_panels_hidden_the_view_has_the_room() {
    let mut harness = on(
        "sphere",
        DisplayState {
            projector: true,
            scale: ProjectorScale::Double,
            topic_list: false,
            controls: false,
        },
    );
    assert!((harness.ctx.zoom_factor() - 2.0).abs() < 1e-6);
    assert!(
        harness.query_by_label("Topics").is_none(),
        "the topic list is hidden"
    );
    assert!(
        harness.query_by_label("Export mesh\u{2026}").is_none(),
        "the controls are hidden"
    );
    gfxlab_tests::snapshot(&mut harness, "projector_sphere_2x_view_only");
}

#[test]
fn f5_toggles_projector_mode_and_the_choice_is_kept() {
    let mut harness = on("subdivision", DisplayState::default());
    assert!((harness.ctx.zoom_factor() - 1.0).abs() < 1e-6);
    harness.key_press(egui::Key::F5);
    harness.run();
    assert!(harness.state().display().projector);
    assert!((harness.ctx.zoom_factor() - 1.5).abs() < 1e-6);
    let saved = harness.state().state();
    assert!(saved.display.projector);
    let mut restored = app_harness(saved, SIZE);
    restored.run();
    assert!(
        (restored.ctx.zoom_factor() - 1.5).abs() < 1e-6,
        "kept on the next start"
    );
    restored.key_press(egui::Key::F5);
    restored.run();
    assert!(!restored.state().display().projector);
    assert!((restored.ctx.zoom_factor() - 1.0).abs() < 1e-6);
}
