//! Where the native file dialog cannot be shown (Linux without an
//! xdg-desktop-portal: rfd answers at once with nothing), File > Open and
//! every save use the in-app dialog instead. Its own test program: the
//! preference for the in-app dialog is process-wide.

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable as _;
use gfxlab::AppState;
use gfxlab::meshes::MeshSource;
use gfxlab::topics::viewer::MeshViewer;
use gfxlab_tests::{WINDOW_SIZE, app_harness, data_path, save_in_app_dialog};

#[test]
fn file_open_works_through_the_in_app_dialog() {
    gfxlab::files::builtin::prefer_builtin(true);
    let mut harness = app_harness(AppState::default(), WINDOW_SIZE);
    harness.run();
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    // The job's thread hands the asking over to the in-app dialog.
    for _ in 0..50 {
        harness.step();
        if harness.query_by_label("Open a mesh").is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    harness.get_by_label("Open a mesh");
    let file = data_path("quad_pyramid.obj");
    let inputs: Vec<_> = harness.get_all_by_role(Role::TextInput).collect();
    let name_field = inputs.last().expect("the dialog's file name field");
    name_field.click();
    harness.run();
    let name_field = harness
        .get_all_by_role(Role::TextInput)
        .last()
        .expect("still there");
    name_field.type_text(file.to_str().expect("a UTF-8 path"));
    harness.run();
    harness.key_press(egui::Key::Enter);
    for _ in 0..200 {
        harness.step();
        if harness.state().topic::<MeshViewer>().source() == &MeshSource::File(file.clone()) {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    assert_eq!(
        harness.state().topic::<MeshViewer>().source(),
        &MeshSource::File(file.clone())
    );
    assert!(
        harness.query_by_label("Open a mesh").is_none(),
        "the dialog closed"
    );
}

/// A save through the in-app dialog: Export mesh… on the sphere topic
/// writes the file named, and says so.
#[test]
fn export_works_through_the_in_app_dialog() {
    gfxlab::files::builtin::prefer_builtin(true);
    let state = AppState {
        topic: "sphere".to_owned(),
        ..AppState::default()
    };
    let mut harness = app_harness(state, WINDOW_SIZE);
    harness.run();
    harness.get_by_label("Export mesh\u{2026}").click();
    let out = std::env::temp_dir().join(format!("gfxlab-picker-export-{}.obj", std::process::id()));
    let _ = std::fs::remove_file(&out);
    save_in_app_dialog(&mut harness, &out);
    harness.get_by_label_contains("Saved icosahedron, level 3");
    let text = std::fs::read_to_string(&out).expect("the file was written");
    assert_eq!(text.lines().filter(|l| l.starts_with("f ")).count(), 1280);
}
