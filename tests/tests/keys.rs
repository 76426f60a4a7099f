//! F1 shows every key of the topic on screen and of the app; F1 again (or
//! the window's close button) hides it.

use egui_kittest::kittest::Queryable as _;
use gfxlab::AppState;
use gfxlab_tests::{WINDOW_SIZE, app_harness};

#[test]
fn f1_lists_the_keys_of_the_topic_on_screen() {
    let state = AppState {
        topic: "ray".to_owned(),
        ..AppState::default()
    };
    let mut harness = app_harness(state, WINDOW_SIZE);
    harness.run();
    assert!(harness.query_by_label_contains("Keys \u{b7}").is_none());
    harness.key_press(egui::Key::F1);
    harness.run();
    harness.get_by_label("Keys \u{b7} Ray\u{2013}sphere");
    harness.get_by_label("move the selected handle a tenth of a unit");
    harness.get_by_label("frame the scene");
    harness.get_by_label("projector mode");
    gfxlab_tests::snapshot(&mut harness, "keys_ray");
    // Another topic, its own keys.
    harness.get_by_label("Quad subdivision").click();
    harness.run();
    harness.get_by_label("Keys \u{b7} Quad subdivision");
    harness.get_by_label("one level finer");
    assert!(
        harness
            .query_by_label("move the selected handle a tenth of a unit")
            .is_none()
    );
    harness.key_press(egui::Key::F1);
    harness.run();
    assert!(harness.query_by_label_contains("Keys \u{b7}").is_none());
}

/// Every symbol of the quadratic's table says what it is on hover.
#[test]
fn the_quadratics_symbols_have_their_definitions() {
    let state = AppState {
        topic: "ray".to_owned(),
        ..AppState::default()
    };
    let mut harness = app_harness(state, WINDOW_SIZE);
    harness.run();
    for (symbol, meaning) in [
        ("a = D\u{b7}D", "the squared length of the direction D"),
        (
            "c = |E\u{2212}C|\u{b2} \u{2212} r\u{b2}",
            "negative when the eye is inside",
        ),
        ("t1", "where the line enters the sphere"),
        (
            "disc = 4a(r\u{b2} \u{2212} l\u{b2})",
            "with l the distance from C to the line",
        ),
    ] {
        harness.get_by_label(symbol).hover();
        harness.run_steps(8);
        harness.get_by_label_contains(meaning);
    }
}

/// The sphere's measures say what each is on hover.
#[test]
fn the_spheres_measures_have_their_definitions() {
    let state = AppState {
        topic: "sphere".to_owned(),
        ..AppState::default()
    };
    let mut harness = app_harness(state, WINDOW_SIZE);
    harness.run();
    for (name, meaning) in [
        (
            "Euler characteristic",
            "V \u{2212} E + F: 2 for any closed surface",
        ),
        ("Edges E", "so E = 3F/2"),
        ("Faces F", "2m(n \u{2212} 2) for a UV sphere"),
    ] {
        harness.get_by_label(name).hover();
        harness.run_steps(8);
        harness.get_by_label_contains(meaning);
    }
}

/// The subdivision panels' symbols say what they are on hover: the
/// mesh's extraordinary vertices, the tension, a stencil's sum and the
/// spectrum's matrix and eigenvalues.
#[test]
fn the_subdivision_symbols_have_their_definitions() {
    let state = AppState {
        topic: "subdivision".to_owned(),
        subdivision: gfxlab::state::subdivision::SubdivisionState {
            editor_open: true,
            editor_valence: 5,
            ..Default::default()
        },
        ..AppState::default()
    };
    let mut harness = app_harness(state, WINDOW_SIZE);
    harness.run();
    for (name, meaning) in [
        (
            "Extraordinary",
            "Vertices whose valence (the edges that meet there) is not 4",
        ),
        ("Tension w", "w = 0 gives straight lines"),
        (
            "Sum = 1 (affine invariant)",
            "moving, turning or scaling the mesh",
        ),
    ] {
        // The label, not the slider it names.
        harness
            .get_all_by_label(name)
            .next()
            .expect("the label")
            .hover();
        harness.run_steps(8);
        harness.get_by_label_contains(meaning);
    }
    harness.get_by_label("Spectrum (C1 check)").click();
    harness.run();
    for (name, meaning) in [
        (
            "Local subdivision matrix S",
            "its eigenvalues decide how the surface looks there",
        ),
        (", |\u{3bb}3| = ", "must be real and larger than |\u{3bb}3|"),
    ] {
        // Below the fold of the editor's column: scrolled to first.
        harness.get_by_label_contains(name).scroll_to_me();
        harness.run_steps(4);
        harness.get_by_label_contains(name).hover();
        harness.run_steps(8);
        harness.get_by_label_contains(meaning);
    }
}
