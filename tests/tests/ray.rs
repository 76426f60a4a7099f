//! Screenshot and interaction tests of the ray–sphere topic.

use egui_kittest::kittest::Queryable as _;
use gfxlab::AppState;
use gfxlab::state::ray::RayState;
use gfxlab::topics::ray::RayTopic;
use gfxlab_core::ray_sphere::{Case, Preset};
use gfxlab_tests::{WINDOW_SIZE, app_harness};

fn ray_state(preset: Preset) -> AppState {
    AppState {
        topic: "ray".to_owned(),
        ray: RayState {
            query: preset.query(),
            ..RayState::default()
        },
        ..AppState::default()
    }
}

fn preset_snapshot(preset: Preset) {
    let mut harness = app_harness(ray_state(preset), WINDOW_SIZE);
    harness.run();
    let app = harness.state();
    assert_eq!(app.topic_id(), "ray");
    let result = app
        .topic::<RayTopic>()
        .intersection()
        .expect("a valid preset");
    assert_eq!(result.case, preset.expected_case(), "{preset:?}");
    let central = gfxlab_tests::central_region(&harness);
    gfxlab_tests::snapshot_region(&mut harness, format!("ray_preset_{}", preset.id()), central);
}

#[test]
fn preset_outside() {
    preset_snapshot(Preset::OutsideHit);
}

#[test]
fn preset_inside() {
    preset_snapshot(Preset::InsideHit);
}

#[test]
fn preset_miss() {
    preset_snapshot(Preset::Miss);
}

#[test]
fn preset_behind() {
    preset_snapshot(Preset::Behind);
}

#[test]
fn preset_tangent() {
    let mut harness = app_harness(ray_state(Preset::Tangent), WINDOW_SIZE);
    harness.run();
    assert!(
        harness
            .state()
            .topic::<RayTopic>()
            .intersection()
            .expect("valid")
            .tangent
    );
    let central = gfxlab_tests::central_region(&harness);
    gfxlab_tests::snapshot_region(&mut harness, "ray_preset_tangent", central);
}

#[test]
fn preset_far() {
    preset_snapshot(Preset::FarTinySphere);
}

#[test]
fn every_preset_has_a_screenshot_test() {
    let ids: Vec<&str> = Preset::ALL.iter().map(|p| p.id()).collect();
    assert_eq!(
        ids,
        ["outside", "inside", "miss", "behind", "tangent", "far"]
    );
}

#[test]
fn precision_explorer() {
    let mut state = ray_state(Preset::FarTinySphere);
    state.ray.far_distance_radii = 4100.0;
    let mut harness = app_harness(state, egui::vec2(1100.0, 1500.0));
    harness.run();
    harness.get_by_label("Precision explorer").click();
    harness.run();
    // The explorer: the controls panel from its heading down.
    let heading = harness.get_by_label("Precision explorer").rect();
    let mut explorer = gfxlab_tests::controls_region(&harness);
    explorer.min.y = heading.min.y - 8.0;
    gfxlab_tests::snapshot_region(&mut harness, "ray_precision_explorer", explorer);
}

#[test]
fn dragging_the_eye_into_the_sphere_flips_the_case_to_inside() {
    let mut harness = app_harness(ray_state(Preset::OutsideHit), WINDOW_SIZE);
    harness.run();
    assert_eq!(
        harness
            .state()
            .topic::<RayTopic>()
            .intersection()
            .expect("valid")
            .case,
        Case::Outside
    );
    let handles = harness
        .state()
        .topic::<RayTopic>()
        .section_handles()
        .to_vec();
    let (eye, centre) = (handles[0], handles[2]);
    // Grab E and drop it a little off the centre, inside the circle.
    let target = centre + egui::vec2(6.0, 4.0);
    harness.hover_at(eye);
    harness.drag_at(eye);
    harness.step();
    for i in 1..=8 {
        harness.hover_at(eye + (target - eye) * (i as f32 / 8.0));
        harness.step();
    }
    harness.drop_at(target);
    harness.run();
    let app = harness.state();
    let result = app.topic::<RayTopic>().intersection().expect("still valid");
    assert_eq!(
        result.case,
        Case::Inside,
        "eye now at {:?}",
        app.topic::<RayTopic>().query().eye
    );
    let hit = result.hit.expect("an inside hit");
    // Inward normal: it points back against the ray.
    assert!(hit.normal.dot(app.topic::<RayTopic>().query().direction) < 0.0);
    let central = gfxlab_tests::central_region(&harness);
    gfxlab_tests::snapshot_region(&mut harness, "ray_eye_dragged_inside", central);

    // One undo step takes the whole drag back.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(
        harness.state().topic::<RayTopic>().query(),
        &Preset::OutsideHit.query()
    );
}

/// The arrow keys move the selected handle of the cross-section a tenth of
/// a unit (Shift: a hundredth) so a scene can be set up without a mouse;
/// each press is one undo step, and Esc lets the handle go.
#[test]
fn arrow_keys_nudge_the_selected_handle() {
    let mut harness = app_harness(ray_state(Preset::OutsideHit), WINDOW_SIZE);
    harness.run();
    let query =
        |h: &egui_kittest::Harness<'static, gfxlab::GfxApp>| *h.state().topic::<RayTopic>().query();
    let start = query(&harness);
    harness
        .state_mut()
        .topic_mut::<RayTopic>()
        .select_handle(Some(0));
    harness.key_press(egui::Key::ArrowRight);
    harness.run();
    let moved = query(&harness).eye - start.eye;
    assert!(
        (moved.length() - 0.1).abs() < 1e-9,
        "the eye moved {moved:?}"
    );
    assert_eq!(query(&harness).centre, start.centre, "only the eye moves");
    harness.key_press_modifiers(egui::Modifiers::SHIFT, egui::Key::ArrowUp);
    harness.run();
    let fine = query(&harness).eye - start.eye - moved;
    assert!((fine.length() - 0.01).abs() < 1e-9, "then {fine:?}");
    assert!(fine.dot(moved).abs() < 1e-12, "up is across right");
    // The radius handle: Right makes the sphere larger.
    harness
        .state_mut()
        .topic_mut::<RayTopic>()
        .select_handle(Some(3));
    harness.key_press(egui::Key::ArrowRight);
    harness.run();
    assert!((query(&harness).radius - (start.radius + 0.1)).abs() < 1e-9);
    // One undo step a press.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert!((query(&harness).radius - start.radius).abs() < 1e-12);
    harness.get_by_label_contains("Arrow keys move r");
    harness.key_press(egui::Key::Escape);
    harness.run();
    assert_eq!(harness.state().topic::<RayTopic>().selected_handle(), None);
    harness.key_press(egui::Key::ArrowRight);
    harness.run();
    assert!(
        (query(&harness).radius - start.radius).abs() < 1e-12,
        "nothing selected, nothing moves"
    );
}
