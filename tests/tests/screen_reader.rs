//! The custom-painted views speak to screen readers: the cross-section's
//! handles with their coordinates, the stencil diagram's weights with their
//! values, and the eigenvalue plane's subdominant pair, read here from
//! kittest's accessibility tree.

use egui_kittest::kittest::{NodeT as _, Queryable as _};
use gfxlab::AppState;
use gfxlab::state::subdivision::DetailsTab;
use gfxlab_core::subdivision::rules::{Preset, RuleSet};
use gfxlab_tests::{WINDOW_SIZE, app_harness};

#[test]
fn the_cross_sections_handles_are_named_with_their_values() {
    let state = AppState {
        topic: "ray".to_owned(),
        ..AppState::default()
    };
    let mut harness = app_harness(state, WINDOW_SIZE);
    harness.run();
    harness.get_by_label("eye E (0, 0, -5)");
    harness.get_by_label("tip of D, E + D (0, 0, -4)");
    harness.get_by_label("centre C (0, 0, 0)");
    harness.get_by_label("radius r = 2");
}

fn patch_v5_editor(tab: DetailsTab) -> AppState {
    let mut state = AppState {
        topic: "subdivision".to_owned(),
        ..AppState::default()
    };
    let s = &mut state.subdivision;
    s.source = gfxlab::meshes::MeshSource::Asset("patch_v5".to_owned());
    s.level = 2;
    s.params.rules = RuleSet::preset(Preset::Exam);
    s.editor_open = true;
    s.editor_valence = 5;
    s.details_tab = tab;
    state
}

#[test]
fn the_stencil_diagrams_weights_say_their_values() {
    let mut harness = app_harness(patch_v5_editor(DetailsTab::Weights), WINDOW_SIZE);
    harness.run();
    // The exam's valence-5 edge stencil: q2 and q3 share the missing vertex.
    let value = |name: &str| harness.get_by_label(name).accesskit_node().value();
    assert_eq!(value("weight q2").as_deref(), Some("1/2"));
    assert_eq!(value("weight q3").as_deref(), Some("1/2"));
    assert_eq!(value("weight q1").as_deref(), Some("0"));
}

#[test]
fn the_eigenvalue_plane_names_the_subdominant_pair() {
    let mut harness = app_harness(patch_v5_editor(DetailsTab::Spectrum), WINDOW_SIZE);
    harness.run();
    harness.get_by_label_contains("eigenvalue \u{3bb}1 = 0.48");
    harness.get_by_label_contains("eigenvalue \u{3bb}2 = 0.48");
}
