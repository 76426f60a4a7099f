//! Screenshot and interaction tests of the subdivision topic.

use egui_kittest::kittest::Queryable as _;
use gfxlab::AppState;
use gfxlab::meshes::{Input, MeshSource};
use gfxlab::state::subdivision::{Compare, DetailsTab, Part, SavedParams, SubdivisionState, View};
use gfxlab::topics::subdivision::SubdivisionTopic;
use gfxlab_core::subdivision::{Preset, RuleSet, Scheme};
use gfxlab_tests::{SMALL_WINDOW, WINDOW_SIZE, app_harness, step_while_busy};

/// Smaller frames for the many preset-by-level figures.
const SMALL: egui::Vec2 = egui::vec2(900.0, 560.0);

fn state(asset: &str, level: u32, preset: Preset) -> AppState {
    AppState {
        topic: "subdivision".to_owned(),
        subdivision: SubdivisionState {
            source: MeshSource::Asset(asset.to_owned()),
            level,
            params: SavedParams {
                rules: RuleSet::preset(preset),
                ..SavedParams::default()
            },
            ..SubdivisionState::default()
        },
        ..AppState::default()
    }
}

/// The app on the cube subdivided `level` times under `preset`.
fn cube_at(level: u32, preset: Preset) -> egui_kittest::Harness<'static, gfxlab::GfxApp> {
    let mut harness = app_harness(state("cube", level, preset), SMALL);
    harness.run();
    harness
}

/// The surface the subdivision topic built.
fn built<'h>(
    harness: &'h egui_kittest::Harness<'_, gfxlab::GfxApp>,
) -> &'h gfxlab::topics::subdivision::Built {
    harness
        .state()
        .topic::<SubdivisionTopic>()
        .built
        .as_ref()
        .expect("the surface is built")
}

/// The cube at levels 0 to 3 under `preset`. Level 0 is the control mesh,
/// the same under every preset, so it is pictured once (with the exam's).
fn cube_levels(preset: Preset) {
    let first = u32::from(preset != Preset::Exam);
    for level in first..=3 {
        let mut harness = cube_at(level, preset);
        let built = built(&harness);
        // 6 · 4^k faces, 8 valence-3 vertices at every level.
        assert_eq!(built.faces, 6 * 4usize.pow(level));
        assert_eq!(built.extraordinary.len(), 8);
        assert!(built.extraordinary.iter().all(|&(_, n)| n == 3));
        let view = gfxlab_tests::view_region(&mut harness);
        gfxlab_tests::snapshot_region(
            &mut harness,
            format!("subdivision_cube_{}_level{level}", preset.id()),
            view,
        );
    }
}

#[test]
fn cube_levels_exam() {
    cube_levels(Preset::Exam);
}

#[test]
fn cube_levels_kobbelt() {
    cube_levels(Preset::Kobbelt { omega: 1.0 });
}

/// At valence 3 the exam's rule is the opposite-only rule (the two other
/// neighbours half each, straight on and diagonally), so on the cube, all of
/// whose vertices have valence 3, the opposite preset builds exactly the
/// exam's surface: checked here, with no pictures of its own.
#[test]
fn cube_levels_opposite_are_the_exams() {
    assert_eq!(
        RuleSet::preset(Preset::Opposite).rule(3),
        RuleSet::preset(Preset::Exam).rule(3)
    );
    for level in 1..=3 {
        let surface = |preset| {
            let harness = cube_at(level, preset);
            let mesh = built(&harness).mesh.clone().expect("a mesh to draw");
            mesh.positions().to_vec()
        };
        let (exam, opposite) = (surface(Preset::Exam), surface(Preset::Opposite));
        assert_eq!(exam.len(), opposite.len());
        assert!(
            exam.iter()
                .zip(&opposite)
                .all(|(a, b)| a.to_array().map(f32::to_bits) == b.to_array().map(f32::to_bits)),
            "level {level}: the opposite preset moved a point"
        );
    }
}

fn editor_state(asset: &str, valence: usize, part: Part) -> AppState {
    let mut s = state(asset, 2, Preset::Exam);
    s.subdivision.editor_open = true;
    s.subdivision.editor_valence = valence;
    s.subdivision.editor_part = part;
    s.subdivision.control_net = false;
    s
}

#[test]
fn stencil_editor_valence_3() {
    let mut harness = app_harness(editor_state("patch_v3", 3, Part::Straight), WINDOW_SIZE);
    harness.run();
    // The exam's valence-3 stencil: the two other neighbours share it.
    harness.get_by_label("weight q1");
    assert!(harness.query_by_label_contains("Sum = 1").is_some());
    let editor = gfxlab_tests::under_view_region(&mut harness);
    gfxlab_tests::snapshot_region(&mut harness, "subdivision_stencil_v3", editor);
}

#[test]
fn stencil_editor_valence_5_diagonal() {
    let mut harness = app_harness(editor_state("patch_v5", 5, Part::Diagonal), WINDOW_SIZE);
    harness.run();
    harness.get_by_label("weight r4");
    let editor = gfxlab_tests::under_view_region(&mut harness);
    gfxlab_tests::snapshot_region(&mut harness, "subdivision_stencil_v5_diagonal", editor);
}

#[test]
fn zebra_view() {
    let mut s = state("patch_v5", 3, Preset::Exam);
    s.subdivision.view = View::Zebra;
    s.subdivision.control_net = false;
    let mut harness = app_harness(s, SMALL_WINDOW);
    harness.run();
    let view = gfxlab_tests::view_region(&mut harness);
    gfxlab_tests::snapshot_region(&mut harness, "subdivision_zebra_v5", view);
}

#[test]
fn curvature_view() {
    let mut s = state("icosa_quads", 3, Preset::Kobbelt { omega: 1.0 });
    s.subdivision.view = View::Curvature;
    s.subdivision.control_net = false;
    let mut harness = app_harness(s, SMALL_WINDOW);
    harness.run();
    let view = gfxlab_tests::view_region(&mut harness);
    gfxlab_tests::snapshot_region(&mut harness, "subdivision_curvature_icosa", view);
}

#[test]
fn side_by_side_against_catmull_clark() {
    let mut s = state("cube", 2, Preset::Exam);
    s.subdivision.compare = Some(Compare::CatmullClark);
    let mut harness = app_harness(s, WINDOW_SIZE);
    harness.run();
    let topic = harness.state().topic::<SubdivisionTopic>();
    let b = topic
        .compare_built
        .as_ref()
        .expect("the comparison is built");
    assert_eq!(b.params.scheme, Scheme::CatmullClark);
    assert_eq!(b.faces, 96);
    // Linked camera.
    assert_eq!(topic.viewport.camera(), topic.viewport_b.camera());
    let view = gfxlab_tests::view_region(&mut harness);
    gfxlab_tests::snapshot_region(&mut harness, "subdivision_compare_catmull_clark", view);
}

#[test]
fn dragging_a_weight_updates_the_surface_and_undo_restores_it() {
    let mut harness = app_harness(editor_state("patch_v5", 5, Part::Straight), WINDOW_SIZE);
    harness.run();
    let before_rules = harness
        .state()
        .topic::<SubdivisionTopic>()
        .state
        .params
        .rules
        .clone();
    let before_key = harness
        .state()
        .topic::<SubdivisionTopic>()
        .built
        .as_ref()
        .map(|b| b.key);
    let node = harness.get_by_label("weight q2").rect().center();
    harness.hover_at(node);
    harness.drag_at(node);
    harness.step();
    for i in 1..=5 {
        harness.hover_at(node - egui::vec2(0.0, 4.0 * i as f32));
        harness.step();
    }
    harness.drop_at(node - egui::vec2(0.0, 20.0));
    harness.run();
    let topic = harness.state().topic::<SubdivisionTopic>();
    let rule = topic.state.params.rules.rule(5);
    // Mirror-symmetric editing moved q2 and q3 together, upwards.
    assert!(rule.straight.q[2] > 0.5, "{:?}", rule.straight.q);
    assert_eq!(rule.straight.q[2].to_bits(), rule.straight.q[3].to_bits());
    assert_eq!(topic.state.params.rules.id(), "custom");
    // The surface was rebuilt for the new rules.
    let built = topic.built.as_ref().expect("built");
    assert_eq!(built.params.rules, topic.state.params.rules);
    assert_ne!(Some(built.key), before_key);
    assert!(
        harness
            .query_by_label_contains("not 1: the surface")
            .is_some()
    );
    let central = gfxlab_tests::central_region(&harness);
    gfxlab_tests::snapshot_region(&mut harness, "subdivision_stencil_edited", central);

    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(
        harness
            .state()
            .topic::<SubdivisionTopic>()
            .state
            .params
            .rules,
        before_rules
    );
    harness.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    harness.run();
    assert_ne!(
        harness
            .state()
            .topic::<SubdivisionTopic>()
            .state
            .params
            .rules,
        before_rules
    );
    // Normalize brings the sum back to 1.
    harness.get_by_label("Normalize").scroll_to_me();
    harness.run();
    harness.get_by_label("Normalize").click();
    harness.run();
    let rule = harness
        .state()
        .topic::<SubdivisionTopic>()
        .state
        .params
        .rules
        .rule(5);
    assert!((rule.straight.sum() - 1.0).abs() < 1e-12);
}

#[test]
fn a_corrupt_rule_file_is_refused_and_the_rules_stay() {
    let mut harness = app_harness(state("cube", 1, Preset::Opposite), WINDOW_SIZE);
    harness.run();
    let dir = std::env::temp_dir().join(format!("gfxlab-rules-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        "{\"format\":\"gfxlab-rules\",\"version\":1,\"name\":\"x\"",
    )
    .expect("write");
    let before = harness
        .state()
        .topic::<SubdivisionTopic>()
        .state
        .params
        .clone();
    let e = harness
        .state_mut()
        .topic_mut::<SubdivisionTopic>()
        .load_rules(&bad)
        .expect_err("corrupt");
    assert!(e.contains("bad.json"), "{e}");
    assert_eq!(
        harness.state().topic::<SubdivisionTopic>().state.params,
        before
    );
    // A good one loads, and saving writes it back exactly.
    let good = dir.join("good.json");
    let custom = RuleSet::preset(Preset::Kobbelt { omega: 0.5 });
    gfxlab::files::write_atomically(&good, &gfxlab::files::encode_rules(&custom).bytes)
        .expect("save");
    harness
        .state_mut()
        .topic_mut::<SubdivisionTopic>()
        .load_rules(&good)
        .expect("loads");
    assert_eq!(
        harness
            .state()
            .topic::<SubdivisionTopic>()
            .state
            .params
            .rules,
        custom
    );
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn clicking_an_extraordinary_vertex_opens_its_stencil() {
    let mut harness = app_harness(state("patch_v5", 1, Preset::Exam), WINDOW_SIZE);
    harness.run();
    assert!(
        !harness
            .state()
            .topic::<SubdivisionTopic>()
            .state
            .editor_open
    );
    let &(at, valence) = harness
        .state()
        .topic::<SubdivisionTopic>()
        .markers_on_screen
        .first()
        .expect("the valence-5 vertex is marked");
    assert_eq!(valence, 5);
    harness.hover_at(at);
    harness.step();
    // A press and release without moving: a click.
    harness.drag_at(at);
    harness.step();
    harness.drop_at(at);
    harness.run();
    let topic = harness.state().topic::<SubdivisionTopic>();
    assert!(topic.state.editor_open);
    assert_eq!(topic.state.editor_valence, 5);
}

/// The stencil editor at valence 5 of the valence-5 patch, on its Tune
/// tab, in a window tall enough for the result's table under the settings.
fn tune_tab() -> egui_kittest::Harness<'static, gfxlab::GfxApp> {
    let mut s = editor_state("patch_v5", 5, Part::Straight);
    s.subdivision.details_tab = DetailsTab::Tune;
    let mut harness = app_harness(s, egui::vec2(1280.0, 1000.0));
    harness.run();
    harness
}

/// The Tune tab: Tune the weights runs the tuner on its worker, the
/// result (the regular spectrum at valence 5, from the exam's proposal)
/// becomes the rules in one edit, and Ctrl+Z gives the exam's back.
#[test]
fn tuning_in_the_editor_is_one_undoable_edit() {
    let mut harness = tune_tab();
    harness.get_by_label("Tune the weights").click();
    harness.step();
    assert!(harness.state().topic::<SubdivisionTopic>().is_tuning());
    step_while_busy(
        &mut harness,
        |app| app.topic::<SubdivisionTopic>().is_tuning(),
        "the tune",
    );
    harness.run();
    let topic = harness.state().topic::<SubdivisionTopic>();
    assert_eq!(topic.state.params.rules.id(), "custom");
    let a = gfxlab_core::subdivision::analyse(5, &topic.params()).expect("analysis");
    assert!(
        (a.subdominant.lambda1.re - 0.5).abs() <= 1e-6,
        "{:?}",
        a.subdominant
    );
    assert!(a.c1());
    assert!(harness.query_by_label("Target regular reached").is_some());
    harness.hover_at(egui::pos2(5.0, 995.0));
    harness.run();
    let editor = gfxlab_tests::under_view_region(&mut harness);
    gfxlab_tests::snapshot_region(&mut harness, "subdivision_tune_v5_regular", editor);
    // The start was the current weights, the exam's: the A/B view can
    // show them beside the tuned surface.
    harness.get_by_label("Compare with Exam proposal").click();
    harness.run();
    assert_eq!(
        harness.state().topic::<SubdivisionTopic>().state.compare,
        Some(Compare::Preset(Preset::Exam))
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    let rules = &harness
        .state()
        .topic::<SubdivisionTopic>()
        .state
        .params
        .rules;
    assert_eq!(*rules, RuleSet::preset(Preset::Exam));
}

fn spectrum_snapshot(asset: &str, valence: usize, preset: Preset) {
    let mut s = editor_state(asset, valence, Part::Straight);
    s.subdivision.params.rules = RuleSet::preset(preset);
    s.subdivision.details_tab = gfxlab::state::subdivision::DetailsTab::Spectrum;
    s.subdivision.level = 1;
    let mut harness = app_harness(s, egui::vec2(1400.0, 1100.0));
    harness.run();
    let expected = gfxlab_core::subdivision::analysis::analyse(
        valence,
        &harness.state().topic::<SubdivisionTopic>().params(),
    )
    .expect("analysis");
    // The verdict on screen is the analysis of the rules in use.
    harness.get_by_label(&expected.verdict.to_string());
    let editor = gfxlab_tests::under_view_region(&mut harness);
    gfxlab_tests::snapshot_region(
        &mut harness,
        format!("subdivision_spectrum_v{valence}_{}", preset.id()),
        editor,
    );
}

/// Each preset's spectrum at valence 3; the opposite preset's rule is the
/// exam's here, so it has the exam's picture (see the valence-6 test).
#[test]
fn spectrum_panel_valence_3_each_preset() {
    assert_eq!(
        RuleSet::preset(Preset::Opposite).rule(3),
        RuleSet::preset(Preset::Exam).rule(3)
    );
    for preset in [Preset::Exam, Preset::Kobbelt { omega: 1.0 }] {
        spectrum_snapshot("patch_v3", 3, preset);
    }
}

/// Each preset's spectrum at valence 5; the opposite preset's rule is the
/// exam's here, so it has the exam's picture (see the valence-6 test).
#[test]
fn spectrum_panel_valence_5_each_preset() {
    assert_eq!(
        RuleSet::preset(Preset::Opposite).rule(5),
        RuleSet::preset(Preset::Exam).rule(5)
    );
    for preset in [Preset::Exam, Preset::Kobbelt { omega: 1.0 }] {
        spectrum_snapshot("patch_v5", 5, preset);
    }
}

/// Valence 6, where the exam's rule (the three neighbours past the two next
/// to the edge, a third each) and the opposite-only rule (the one opposite
/// neighbour) differ.
#[test]
fn spectrum_panel_valence_6_exam_and_opposite() {
    assert_ne!(
        RuleSet::preset(Preset::Opposite).rule(6),
        RuleSet::preset(Preset::Exam).rule(6)
    );
    for preset in [Preset::Exam, Preset::Opposite] {
        spectrum_snapshot("patch_v6", 6, preset);
    }
}

// --- Background builds --------------------------------------------------------

/// The torus asset (288 quads) at level 4 is 73,728 faces, built on the UI
/// thread; levels 5 (294,912) and 6 (1,179,648) go to the worker.
fn torus_at_level_4() -> egui_kittest::Harness<'static, gfxlab::GfxApp> {
    let mut harness = app_harness(state("torus", 4, Preset::Exam), SMALL);
    harness.step();
    let topic = harness.state().topic::<SubdivisionTopic>();
    assert!(!topic.is_busy(), "level 4 is built at once");
    assert_eq!(topic.built.as_ref().map(|b| b.faces), Some(73_728));
    harness
}

fn set_level(harness: &mut egui_kittest::Harness<'_, gfxlab::GfxApp>, level: u32) {
    harness
        .state_mut()
        .topic_mut::<SubdivisionTopic>()
        .state
        .level = level;
    harness.step();
}

/// Steps the app until the background build is done.
fn wait_for_surface(harness: &mut egui_kittest::Harness<'_, gfxlab::GfxApp>) {
    step_while_busy(
        harness,
        |app| app.topic::<SubdivisionTopic>().is_busy(),
        "the surface",
    );
}

#[test]
fn a_heavy_level_is_built_in_the_background() {
    let mut harness = torus_at_level_4();
    set_level(&mut harness, 5);
    let topic = harness.state().topic::<SubdivisionTopic>();
    assert!(topic.is_busy(), "level 5 is left to the worker");
    assert_eq!(topic.progress().map(|(_, of)| of), Some(5));
    assert_eq!(
        topic.built.as_ref().map(|b| b.level),
        Some(4),
        "the previous surface stays on screen meanwhile"
    );
    harness.get_by_label("Cancel");
    wait_for_surface(&mut harness);
    let topic = harness.state().topic::<SubdivisionTopic>();
    let built = topic.built.as_ref().expect("a surface");
    assert_eq!((built.level, built.faces), (5, 294_912));
    assert_eq!(topic.build_error, None);
    assert_eq!(topic.builds_started(), 1);
}

/// Twelve level changes, one per frame, while heavy levels build: one
/// worker builds them one at a time, each replaced build stops at its next
/// level and its result is dropped, and the last request is what is shown.
/// (How many of the twelve get started depends on how long a frame takes
/// against a level here; that queued requests are skipped is tested in
/// `worker.rs`.)
#[test]
fn replaced_background_builds_are_dropped_and_the_last_is_shown() {
    let mut harness = big_torus_at_level_1();
    for change in 0..12 {
        set_level(&mut harness, if change % 2 == 0 { 4 } else { 3 });
        let topic = harness.state().topic::<SubdivisionTopic>();
        assert!(topic.is_busy(), "change {change} is left to the worker");
        assert!(topic.builds_started() <= change + 1);
    }
    wait_for_surface(&mut harness);
    let topic = harness.state().topic::<SubdivisionTopic>();
    assert_eq!(
        topic.built.as_ref().map(|b| (b.level, b.faces)),
        Some((3, 640_000)),
        "the last request is what is shown"
    );
    assert_eq!(topic.build_error, None);
    assert_eq!(topic.cancelled, None);
}

/// The app on a 10,000-quad torus at level 1 (40,000 faces, built at once);
/// level 3 (640,000 faces), level 4 (2,560,000) and level 5 (10,240,000)
/// go to the worker.
fn big_torus_at_level_1() -> egui_kittest::Harness<'static, gfxlab::GfxApp> {
    let mut harness = app_harness(state("cube", 1, Preset::Exam), SMALL);
    harness.step();
    harness
        .state_mut()
        .topic_mut::<SubdivisionTopic>()
        .set_input(Input {
            source: MeshSource::Dropped("torus_10000.obj".to_owned()),
            mesh: gfxlab_core::shapes::torus(100, 100, 1.0, 0.35).expect("a valid torus"),
            paired: None,
            skipped: None,
        });
    harness.step();
    let topic = harness.state().topic::<SubdivisionTopic>();
    assert!(!topic.is_busy());
    assert_eq!(topic.built.as_ref().map(|b| b.faces), Some(40_000));
    harness
}

/// Cancel keeps the surface on screen and does not start the build again;
/// going back to the level on screen stops the build too.
#[test]
fn cancelling_a_background_build_keeps_the_surface() {
    let mut harness = big_torus_at_level_1();

    // Level 5 (10,240,000 faces) takes seconds: the click comes long before.
    set_level(&mut harness, 5);
    assert!(harness.state().topic::<SubdivisionTopic>().is_busy());
    harness.get_by_label("Cancel").click();
    harness.step();
    harness.step();
    let topic = harness.state().topic::<SubdivisionTopic>();
    assert!(!topic.is_busy(), "cancelled, and not started again");
    assert_eq!(topic.built.as_ref().map(|b| b.level), Some(1));
    assert!(harness.query_by_label("Cancel").is_none());
    harness.get_by_label("Building level 5 was cancelled: the view still shows level 1.");

    // Back to level 1 while level 3 builds: nothing more is built.
    set_level(&mut harness, 3);
    assert!(harness.state().topic::<SubdivisionTopic>().is_busy());
    set_level(&mut harness, 1);
    let topic = harness.state().topic::<SubdivisionTopic>();
    assert!(
        !topic.is_busy(),
        "the build of level 3 is not wanted any more"
    );
    assert_eq!(topic.built.as_ref().map(|b| b.level), Some(1));
    assert_eq!(topic.cancelled, None, "nothing the user cancelled");
    // Whatever the worker was doing, its result is never shown.
    std::thread::sleep(std::time::Duration::from_millis(500));
    harness.step();
    assert_eq!(
        harness
            .state()
            .topic::<SubdivisionTopic>()
            .built
            .as_ref()
            .map(|b| b.level),
        Some(1)
    );
}

#[test]
fn comparing_presets_that_coincide_says_so() {
    // Exam against opposite-only: the same stencils at valence 5, the one
    // extraordinary valence of this patch.
    let mut s = state("patch_v5", 2, Preset::Exam);
    s.subdivision.compare = Some(Compare::Preset(Preset::Opposite));
    let mut harness = app_harness(s, SMALL);
    harness.run();
    let note = harness
        .state()
        .topic::<SubdivisionTopic>()
        .comparison_note();
    assert_eq!(
        note.as_deref(),
        Some(
            "Same stencils as A at every extraordinary vertex here (valence 5), so A and B are the same surface."
        )
    );
    harness
        .get_by_label("Same stencils as A at every extraordinary vertex here (valence 5), so A and B are the same surface.");
    // Against Kobbelt's rules the surfaces differ: no note.
    harness
        .state_mut()
        .topic_mut::<SubdivisionTopic>()
        .state
        .compare = Some(Compare::Preset(Preset::Kobbelt { omega: 1.0 }));
    harness.run();
    assert_eq!(
        harness
            .state()
            .topic::<SubdivisionTopic>()
            .comparison_note(),
        None
    );
    // A mesh without extraordinary vertices gives every rule set the same surface.
    let mut s = state("grid", 1, Preset::Exam);
    s.subdivision.compare = Some(Compare::Preset(Preset::Kobbelt { omega: 1.0 }));
    let mut harness = app_harness(s, SMALL);
    harness.run();
    assert_eq!(
        harness
            .state()
            .topic::<SubdivisionTopic>()
            .comparison_note()
            .as_deref(),
        Some("This mesh has no extraordinary vertices, so every rule set gives the same surface.")
    );
}

/// The app's own work per frame (one `step`: the UI, the topic, the
/// worker's checkpoint) with the Tune tab open, idle and then while the
/// curvature-variation tune from the exam's weights at valence 5 runs on
/// its worker (a tune of seconds): the median and the longest of each.
/// A measurement, not a check: `scripts/tune-frames` runs it in release and
/// BENCHMARKS.md keeps the figures.
#[test]
#[ignore = "a measurement: scripts/tune-frames"]
fn frame_times_during_a_tune() {
    fn summary(mut frames: Vec<f64>) -> (f64, f64, usize) {
        frames.sort_by(f64::total_cmp);
        let median = frames.get(frames.len() / 2).copied().unwrap_or(f64::NAN);
        (
            median,
            frames.last().copied().unwrap_or(f64::NAN),
            frames.len(),
        )
    }
    let mut harness = tune_tab();
    // The start: the current weights, the exam's.
    harness.get_by_label("Even curvature").click();
    harness.run();
    let frame = |harness: &mut egui_kittest::Harness<'_, gfxlab::GfxApp>| {
        let start = std::time::Instant::now();
        harness.step();
        start.elapsed().as_secs_f64() * 1000.0
    };
    let idle: Vec<f64> = (0..120).map(|_| frame(&mut harness)).collect();
    harness.get_by_label("Tune the weights").click();
    harness.step();
    let mut tuning = Vec::new();
    let started = std::time::Instant::now();
    while harness.state().topic::<SubdivisionTopic>().is_tuning() {
        assert!(
            started.elapsed() < std::time::Duration::from_mins(5),
            "the tune never ended"
        );
        // About 60 frames a second, as a desktop draws.
        std::thread::sleep(std::time::Duration::from_millis(16));
        tuning.push(frame(&mut harness));
    }
    let (idle_median, idle_longest, idle_n) = summary(idle);
    let (median, longest, n) = summary(tuning);
    println!(
        "tune frames: idle median {idle_median:.3} ms, longest {idle_longest:.3} ms ({idle_n} frames); \
         tuning median {median:.3} ms, longest {longest:.3} ms ({n} frames over {:.2} s); \
         ratio of medians {:.2}",
        started.elapsed().as_secs_f64(),
        median / idle_median
    );
}

/// A mesh with 32 extraordinary vertices (the quad sphere: 20 of valence 3,
/// 12 of valence 5) in a small view: every marker drawn in its valence's
/// colour, labels only where they do not overlap, and the legend with the
/// counts and how many labels were left out (a marker's hover says its
/// valence).
#[test]
fn a_busy_meshs_valence_labels_never_overlap() {
    let mut harness = app_harness(state("icosa_quads", 1, Preset::Exam), SMALL);
    harness.run();
    let markers = harness
        .state()
        .topic::<SubdivisionTopic>()
        .markers_on_screen
        .len();
    assert_eq!(markers, 32);
    let view = gfxlab_tests::view_region(&mut harness);
    gfxlab_tests::snapshot_region(&mut harness, "subdivision_busy_labels", view);
}
