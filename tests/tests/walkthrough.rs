//! Walkthroughs in the app: a screenshot of every step of every part (the
//! walkthrough bar over the view: the text beside what the view shows), the
//! keys, Try it, Esc keeping the
//! step's scene, and the place saved with the app.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use gfxlab::GfxApp;
use gfxlab::topics::ray::RayTopic;
use gfxlab::walkthrough::Part;
use gfxlab_core::ray_sphere::Preset;
use gfxlab_tests::{app_builder, app_harness, name_adapter_once};

/// Small enough to keep the pictures small, large enough for the bar,
/// the panels and a view.
const SIZE: egui::Vec2 = egui::vec2(1000.0, 700.0);

fn at_step(part: Part, step: usize) -> Harness<'static, GfxApp> {
    let mut harness = app_builder(SIZE).build_eframe(move |cc| {
        name_adapter_once(cc.wgpu_render_state.as_ref());
        GfxApp::at_walkthrough_step(&cc.egui_ctx, cc.wgpu_render_state.clone(), part, step)
            .expect("every step exists")
    });
    gfxlab_tests::step_while_busy(&mut harness, |app| app.busy().is_some(), "the step's scene");
    harness.run();
    harness
}

fn every_step_of(part: Part) {
    let walkthrough = part.walkthrough().expect("the file reads");
    for (i, step) in walkthrough.steps.iter().enumerate() {
        let mut harness = at_step(part, i);
        harness.get_by_label(&step.title);
        harness.get_by_label_contains(&format!("step {} of {}", i + 1, walkthrough.steps.len()));
        assert_eq!(harness.state().topic_id(), part.topic());
        // The step's control is ringed (the ring is in the pictures of the
        // steps whose control is in the view; the side panels are left out).
        assert_eq!(
            gfxlab::walkthrough::highlight::current(&harness.ctx),
            step.highlight,
            "step {}",
            i + 1
        );
        // The text beside what the view shows: the bar over the view.
        let regions = [
            gfxlab_tests::walkthrough_bar_region(&harness),
            gfxlab_tests::central_region(&harness),
        ];
        gfxlab_tests::snapshot_regions(
            &mut harness,
            format!("walkthrough_{}_{:02}", part.id(), i + 1),
            &regions,
        );
    }
}

#[test]
fn every_step_of_part_a() {
    every_step_of(Part::A);
}

#[test]
fn every_step_of_part_b() {
    every_step_of(Part::B);
}

#[test]
fn every_step_of_part_c() {
    every_step_of(Part::C);
}

fn ray_query(harness: &Harness<'static, GfxApp>) -> gfxlab_core::ray_sphere::RaySphereQuery {
    harness.state().topic::<RayTopic>().state().query
}

#[test]
fn keys_move_through_the_steps_and_esc_leaves_the_scene_as_it_is() {
    let mut harness = app_harness(gfxlab::AppState::default(), SIZE);
    harness.get_by_label("Help").click();
    harness.run();
    harness.get_by_label("Walkthroughs").hover();
    harness.run();
    harness.get_by_label_contains("(a) Ray").click();
    harness.run();
    assert_eq!(harness.state().walkthrough().part, Some(Part::A));
    assert_eq!(harness.state().walkthrough().step, 0);
    assert_eq!(harness.state().topic_id(), "ray");
    let step = |h: &Harness<'static, GfxApp>| h.state().walkthrough().step;
    for (key, expected) in [
        (egui::Key::ArrowRight, 1),
        (egui::Key::PageDown, 2),
        (egui::Key::PageDown, 3),
        (egui::Key::ArrowLeft, 2),
        (egui::Key::PageUp, 1),
        (egui::Key::PageUp, 0),
        (egui::Key::ArrowLeft, 0),
    ] {
        harness.key_press(key);
        harness.run();
        assert_eq!(step(&harness), expected, "after {key:?}");
    }
    // Step 4 is the miss; Next with the button.
    for _ in 0..3 {
        harness.get_by_label("Next >").click();
        harness.run();
    }
    assert_eq!(step(&harness), 3);
    assert_eq!(ray_query(&harness), Preset::Miss.query());
    harness.key_press(egui::Key::Escape);
    harness.run();
    assert_eq!(harness.state().walkthrough().part, None, "Esc leaves");
    assert_eq!(
        ray_query(&harness),
        Preset::Miss.query(),
        "the step's scene stays"
    );
    assert!(harness.query_by_label("Next >").is_none());
}

#[test]
fn try_it_hands_the_keys_over_and_the_place_is_saved() {
    let mut harness = app_harness(gfxlab::AppState::default(), SIZE);
    harness.get_by_label("Quad subdivision").click();
    harness.run();
    harness.get_by_label("Walkthrough of part (c)").click();
    harness.run();
    harness.key_press(egui::Key::PageDown);
    harness.run();
    assert_eq!(harness.state().walkthrough().step, 1);
    harness.get_by_label("Try it").click();
    harness.run();
    assert!(harness.state().walkthrough().trying);
    // The subdivision topic's own Page Up (one level finer) works again.
    let level = |h: &Harness<'static, GfxApp>| h.state().state().subdivision.level;
    let before = level(&harness);
    harness.key_press(egui::Key::PageUp);
    harness.run();
    assert_eq!(
        harness.state().walkthrough().step,
        1,
        "the walkthrough waits"
    );
    assert_eq!(level(&harness), before + 1);
    // Set the step up again: its level comes back.
    harness.get_by_label("Set the step up again").click();
    harness.run();
    assert_eq!(level(&harness), before);
    assert!(!harness.state().walkthrough().trying);
    // The place survives a restart.
    let saved = harness.state().state();
    assert_eq!(saved.walkthrough.part, Some(Part::C));
    let mut restored = app_harness(saved, SIZE);
    restored.run();
    assert_eq!(restored.state().walkthrough().step, 1);
    restored.get_by_label_contains("step 2 of");
}
