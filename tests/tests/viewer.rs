//! Screenshot tests of the mesh viewer driving the real app.

use egui_kittest::kittest::Queryable as _;
use gfxlab::AppState;
use gfxlab::meshes::MeshSource;
use gfxlab::state::viewer::{ViewerOptions, ViewerState};
use gfxlab::topics::viewer::MeshViewer;
use gfxlab::viewport::Shading;
use gfxlab_tests::{SMALL_WINDOW, WINDOW_SIZE, app_harness, data_path};

/// A file dropped on the window, as the windowing integration hands it over.
#[derive(Debug)]
struct TestFile(std::path::PathBuf);

impl egui::DroppedFile for TestFile {
    fn path(&self) -> &std::path::Path {
        &self.0
    }

    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

fn state_for(source: MeshSource) -> AppState {
    AppState {
        viewer: ViewerState {
            source,
            options: ViewerOptions {
                shading: Shading::Smooth,
                wireframe: true,
                ..ViewerOptions::default()
            },
            camera: None,
        },
        ..AppState::default()
    }
}

/// One screenshot of each built-in asset, smooth shaded with the wireframe.
fn asset_snapshot(id: &str) {
    let mut harness = app_harness(state_for(MeshSource::Asset(id.to_owned())), SMALL_WINDOW);
    harness.run();
    let app = harness.state();
    assert!(
        app.notices().list().is_empty(),
        "{id}: {:?}",
        app.notices().list()
    );
    assert_eq!(
        app.topic::<MeshViewer>().source(),
        &MeshSource::Asset(id.to_owned())
    );
    let view = gfxlab_tests::view_region(&mut harness);
    gfxlab_tests::snapshot_region(&mut harness, format!("viewer_{id}"), view);
}

macro_rules! asset_tests {
    ($($name:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                asset_snapshot(stringify!($name));
            }
        )*

        #[test]
        fn every_builtin_asset_has_a_screenshot_test() {
            let tested = [$(stringify!($name)),*];
            let shipped: Vec<&str> = gfxlab_core::assets::ASSETS.iter().map(|a| a.id).collect();
            assert_eq!(shipped, tested, "add the new asset to asset_tests!");
        }
    };
}

asset_tests!(cube, torus, grid, patch_v3, patch_v5, patch_v6, icosa_quads);

#[test]
fn flat_shading_with_points_and_normals() {
    let mut state = state_for(MeshSource::Asset("torus".to_owned()));
    state.viewer.options = ViewerOptions {
        shading: Shading::Flat,
        wireframe: false,
        vertex_points: true,
        face_normals: true,
        ground_grid: true,
    };
    let mut harness = app_harness(state, SMALL_WINDOW);
    harness.run();
    let view = gfxlab_tests::view_region(&mut harness);
    gfxlab_tests::snapshot_region(&mut harness, "viewer_torus_flat_points_normals", view);
}

#[test]
fn light_theme() {
    let mut state = state_for(MeshSource::Asset("cube".to_owned()));
    state.theme = gfxlab::ThemeChoice::Light;
    let mut harness = app_harness(state, SMALL_WINDOW);
    harness.run();
    gfxlab_tests::snapshot(&mut harness, "viewer_cube_light");
}

/// Screen pixels (points = pixels here) where the viewer's mesh surely is:
/// the projected centroids of its faces (each lies just inside the surface,
/// so some face of the mesh covers it).
fn surface_pixels(harness: &egui_kittest::Harness<'_, gfxlab::GfxApp>) -> Vec<(u32, u32)> {
    let rect = harness.get_by_label("3D viewport").rect();
    let viewer = harness.state().topic::<MeshViewer>();
    let clip_from_world = viewer
        .viewport
        .camera
        .clip_from_world(rect.width() / rect.height());
    let mesh = viewer.mesh();
    let positions = mesh.positions();
    mesh.faces()
        .filter_map(|face| {
            let sum: glam::Vec3 = face.iter().map(|&i| positions[i as usize]).sum();
            let clip = clip_from_world * (sum / face.len() as f32).extend(1.0);
            let ndc = clip.truncate() / clip.w;
            let x = rect.min.x + (ndc.x * 0.5 + 0.5) * rect.width();
            let y = rect.min.y + (0.5 - ndc.y * 0.5) * rect.height();
            (clip.w > 0.0 && rect.shrink(2.0).contains(egui::pos2(x, y)))
                .then_some((x as u32, y as u32))
        })
        .collect()
}

/// Ctrl+T while the app runs: every pixel of the mesh's surface changes
/// colour (the surface's uniform colour once stayed in its cached vertex
/// buffer), and the whole frame is the light theme's (the snapshot).
#[test]
fn switching_the_theme_recolours_the_surface() {
    let mut harness = app_harness(
        state_for(MeshSource::Asset("torus".to_owned())),
        SMALL_WINDOW,
    );
    harness.run();
    let dark = harness.render().expect("render in the dark theme");
    let pixels = surface_pixels(&harness);
    assert!(pixels.len() > 100, "{} surface pixels", pixels.len());

    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::T);
    harness.run();
    assert_eq!(
        harness.state().state().theme,
        gfxlab::ThemeChoice::Light,
        "Ctrl+T switches to the light theme"
    );
    let switched = harness.render().expect("render after the switch");
    let unchanged: Vec<_> = pixels
        .iter()
        .filter(|&&(x, y)| dark.get_pixel(x, y) == switched.get_pixel(x, y))
        .collect();
    assert!(
        unchanged.is_empty(),
        "{} of {} surface pixels kept their dark-theme colour, e.g. {:?}",
        unchanged.len(),
        pixels.len(),
        unchanged.first()
    );

    gfxlab_tests::snapshot(&mut harness, "viewer_torus_theme_switched");
}

#[test]
fn dragging_in_the_viewport_rotates_the_camera() {
    let mut harness = app_harness(state_for(MeshSource::Asset("cube".to_owned())), WINDOW_SIZE);
    harness.run();
    let before_camera = harness.state().topic::<MeshViewer>().viewport.camera;
    let before = harness.render().expect("render before drag");

    let viewport = harness.get_by_label("3D viewport");
    let centre = viewport.rect().center();
    harness.hover_at(centre);
    harness.drag_at(centre);
    harness.step();
    for i in 1..=10 {
        harness.hover_at(centre + egui::vec2(i as f32 * 12.0, i as f32 * 4.0));
        harness.step();
    }
    harness.drop_at(centre + egui::vec2(120.0, 40.0));
    harness.run();

    let after_camera = harness.state().topic::<MeshViewer>().viewport.camera;
    assert!(
        (after_camera.yaw - before_camera.yaw).abs() > 0.5,
        "yaw should change by about 1.2 rad: {} -> {}",
        before_camera.yaw,
        after_camera.yaw
    );
    assert!(after_camera.pitch > before_camera.pitch);
    assert_eq!(
        after_camera.target, before_camera.target,
        "a rotation keeps the target"
    );
    let after = harness.render().expect("render after drag");
    let changed = before
        .pixels()
        .zip(after.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        changed > 5_000,
        "the view should change visibly; {changed} pixels changed"
    );
    let view = gfxlab_tests::view_region(&mut harness);
    gfxlab_tests::snapshot_region(&mut harness, "viewer_cube_after_drag", view);
}

#[test]
fn opening_a_file_shows_it_with_its_quads() {
    let mut harness = app_harness(
        state_for(MeshSource::Asset("cube".to_owned())),
        SMALL_WINDOW,
    );
    harness.run();
    let path = data_path("quad_pyramid.obj");
    harness.state_mut().open_path(path.clone());
    harness.run();
    let app = harness.state();
    assert!(
        app.notices().list().is_empty(),
        "{:?}",
        app.notices().list()
    );
    assert_eq!(app.topic::<MeshViewer>().source(), &MeshSource::File(path));
    let stats = app.topic::<MeshViewer>().stats();
    assert_eq!((stats.vertices, stats.edges, stats.faces), (5, 8, 5));
    assert_eq!((stats.triangles, stats.quads), (4, 1));
    assert_eq!(stats.euler_characteristic, 2);
    let central = gfxlab_tests::central_region(&harness);
    gfxlab_tests::snapshot_region(&mut harness, "viewer_opened_obj", central);
}

#[test]
fn dropping_a_file_on_the_window_opens_it() {
    let mut harness = app_harness(state_for(MeshSource::Asset("cube".to_owned())), WINDOW_SIZE);
    harness.run();
    let path = data_path("quad_pyramid.obj");
    harness
        .input_mut()
        .dropped_files
        .push(std::sync::Arc::new(TestFile(path.clone())));
    harness.run();
    assert_eq!(
        harness.state().topic::<MeshViewer>().source(),
        &MeshSource::File(path)
    );
    assert_eq!(harness.state().topic::<MeshViewer>().stats().faces, 5);
}

#[test]
fn a_malformed_file_is_refused_with_a_notice_and_the_mesh_stays() {
    let mut harness = app_harness(
        state_for(MeshSource::Asset("torus".to_owned())),
        SMALL_WINDOW,
    );
    harness.run();
    let faces_before = harness.state().topic::<MeshViewer>().stats().faces;
    harness.state_mut().open_path(data_path("truncated.glb"));
    harness.run();
    let app = harness.state();
    assert_eq!(
        app.topic::<MeshViewer>().source(),
        &MeshSource::Asset("torus".to_owned())
    );
    assert_eq!(app.topic::<MeshViewer>().stats().faces, faces_before);
    let notices = app.notices().list();
    assert_eq!(notices.len(), 1, "{notices:?}");
    assert!(
        notices[0].text.contains("truncated.glb"),
        "the message names the file: {}",
        notices[0].text
    );
    let central = gfxlab_tests::central_region(&harness);
    gfxlab_tests::snapshot_region(&mut harness, "viewer_malformed_file_notice", central);

    // Dismissing the notice leaves the mesh as it was.
    harness.get_by_label("Dismiss").click();
    harness.run();
    assert!(harness.state().notices().list().is_empty());
    assert_eq!(
        harness.state().topic::<MeshViewer>().stats().faces,
        faces_before
    );
}

#[test]
fn every_bad_file_leaves_the_current_mesh_and_explains_why() {
    let mut harness = app_harness(state_for(MeshSource::Asset("cube".to_owned())), WINDOW_SIZE);
    harness.run();
    let dir = data_path("bad");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("tests/data/bad")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    files.sort();
    for file in files {
        let name = file
            .file_name()
            .expect("name")
            .to_string_lossy()
            .into_owned();
        harness.state_mut().open_path(file);
        harness.run();
        let app = harness.state();
        assert_eq!(
            app.topic::<MeshViewer>().source(),
            &MeshSource::Asset("cube".to_owned()),
            "{name}"
        );
        assert_eq!(app.topic::<MeshViewer>().stats().faces, 6, "{name}");
        let last = app.notices().list().last().expect("a notice");
        assert!(
            last.text.starts_with(&format!("cannot open {name}: ")),
            "{name}: {}",
            last.text
        );
    }
}

/// A glTF file with an animation without a `node` and a material opens in
/// the viewer, and a notice says what of it was left out.
#[test]
fn a_gltf_files_unused_parts_are_left_out_with_a_notice() {
    let mut harness = app_harness(
        state_for(MeshSource::Asset("torus".to_owned())),
        SMALL_WINDOW,
    );
    harness.run();
    let path = data_path("animation_without_node.gltf");
    harness.state_mut().open_path(path.clone());
    harness.run();
    let app = harness.state();
    assert_eq!(app.topic::<MeshViewer>().source(), &MeshSource::File(path));
    assert_eq!(app.topic::<MeshViewer>().stats().faces, 16);
    let notices = app.notices().list();
    assert_eq!(notices.len(), 1, "{notices:?}");
    assert_eq!(
        notices[0].text,
        "animation_without_node.gltf: left out what gfxlab does not use: 1 animation, 1 material"
    );
}
