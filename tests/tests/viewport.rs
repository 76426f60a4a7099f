//! The shared viewport on its own: every kind of primitive a topic can hand
//! it, the surface materials, two views with a linked camera, and the
//! promise that headless renders match kittest's.

use std::sync::Arc;

use egui::Color32;
use egui_kittest::kittest::Queryable as _;
use egui_kittest::{Harness, wgpu::WgpuTestRenderer};
use gfxlab::viewport::{
    Label, LineSet, Material, MeshColors, OrbitCamera, PointSet, Scene, SceneMesh, Shading,
    Surface, Viewport, Wireframe,
};
use glam::Vec3;

fn demo_scene() -> Scene {
    let cube = gfxlab_core::shapes::cube();
    let face_colors = vec![
        Color32::from_rgb(220, 80, 80),
        Color32::from_rgb(80, 200, 100),
        Color32::from_rgb(80, 120, 230),
        Color32::from_rgb(230, 200, 70),
        Color32::from_rgb(200, 90, 210),
        Color32::from_rgb(70, 210, 210),
    ];
    let sphere = gfxlab_core::shapes::icosahedron_quads().transformed(
        glam::Mat4::from_scale_rotation_translation(
            Vec3::splat(0.9),
            glam::Quat::IDENTITY,
            Vec3::new(2.4, 0.0, 0.0),
        ),
    );
    let mut scene = Scene::default();
    scene.meshes.push(SceneMesh {
        key: 1,
        mesh: Arc::new(cube),
        shading: Shading::Flat,
        colors: MeshColors::PerFace(face_colors),
        surface: Surface::Opaque,
        wireframe: Some(Wireframe {
            color: Color32::BLACK,
            width_px: 2.0,
        }),
        material: Material::Lit,
    });
    scene.meshes.push(SceneMesh {
        key: 2,
        mesh: Arc::new(sphere),
        shading: Shading::Smooth,
        colors: MeshColors::Uniform(Color32::from_rgb(120, 170, 255)),
        surface: Surface::Translucent(0.4),
        wireframe: Some(Wireframe {
            color: Color32::WHITE,
            width_px: 1.0,
        }),
        material: Material::Lit,
    });
    // A ray through both: solid in front of its origin, dashed behind it.
    let origin = Vec3::new(-3.0, 0.3, 0.0);
    scene.lines.push(LineSet::new(
        vec![[origin, Vec3::new(4.0, 0.3, 0.0)]],
        Color32::from_rgb(255, 150, 40),
        3.0,
    ));
    scene.lines.push(
        LineSet::new(
            vec![[origin, Vec3::new(-5.0, 0.3, 0.0)]],
            Color32::from_rgb(255, 150, 40),
            2.0,
        )
        .dashed(8.0, 6.0),
    );
    scene
        .points
        .push(PointSet::new(vec![origin], Color32::WHITE, 7.0).on_top());
    scene.points.push(PointSet::new(
        vec![Vec3::new(-1.0, 0.3, 0.0), Vec3::new(1.5, 0.3, 0.0)],
        Color32::from_rgb(255, 60, 60),
        5.0,
    ));
    scene.labels.push(Label {
        position: origin,
        text: "E (eye)".to_owned(),
        color: Color32::WHITE,
    });
    scene
}

fn viewport_harness(scene: Scene) -> (Harness<'static, Viewport>, egui_wgpu::RenderState) {
    let camera = OrbitCamera {
        target: Vec3::new(0.5, 0.0, 0.0),
        distance: 9.0,
        ..OrbitCamera::default()
    };
    viewport_harness_with(scene, camera)
}

fn viewport_harness_with(
    scene: Scene,
    camera: OrbitCamera,
) -> (Harness<'static, Viewport>, egui_wgpu::RenderState) {
    let render_state =
        gfxlab::headless::create_render_state().expect("a wgpu adapter (lavapipe on CI)");
    let for_ui = render_state.clone();
    let harness = Harness::builder()
        .with_size(egui::vec2(640.0, 400.0))
        .with_pixels_per_point(1.0)
        .renderer(WgpuTestRenderer::from_render_state(render_state.clone()))
        .build_ui_state(
            move |ui, viewport: &mut Viewport| {
                egui::CentralPanel::no_frame().show(ui, |ui| {
                    viewport.ui(ui, Some(&for_ui), &scene, &[]);
                });
            },
            Viewport::new(camera),
        );
    (harness, render_state)
}

#[test]
fn every_primitive_kind_renders() {
    let (mut harness, _render_state) = viewport_harness(demo_scene());
    harness.run();
    gfxlab_tests::snapshot(&mut harness, "viewport_primitives");
}

#[test]
fn headless_frames_match_kittest_pixel_for_pixel() {
    let state = gfxlab::AppState::default();
    let size = egui::vec2(900.0, 560.0);
    let mut harness = gfxlab_tests::app_harness(state.clone(), size);
    harness.run();
    let kittest = harness.render().expect("kittest render");
    let headless = gfxlab::headless::render_app_once(
        |ctx, render_state| gfxlab::GfxApp::from_state(ctx, Some(render_state), state),
        [900, 560],
        std::time::Duration::from_mins(2),
    )
    .expect("headless render");
    assert_eq!(kittest.dimensions(), headless.dimensions());
    let differing = kittest
        .pixels()
        .zip(headless.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(
        differing, 0,
        "{differing} pixels differ between kittest and the headless renderer"
    );
}

/// A finely tessellated torus (smooth normals), seen from above at an angle.
fn torus_scene(material: Material) -> Scene {
    let torus = gfxlab_core::shapes::torus(96, 48, 1.0, 0.4).expect("valid torus");
    let mut scene = Scene::default();
    scene.meshes.push(SceneMesh {
        key: 10,
        mesh: Arc::new(torus),
        shading: Shading::Smooth,
        colors: MeshColors::Uniform(Color32::from_rgb(200, 170, 120)),
        surface: Surface::Opaque,
        wireframe: None,
        material,
    });
    scene
}

fn torus_camera() -> OrbitCamera {
    OrbitCamera {
        distance: 3.8,
        ..OrbitCamera::default()
    }
}

fn snapshot_material(name: &str, material: Material) {
    let (mut harness, _render_state) = viewport_harness_with(torus_scene(material), torus_camera());
    harness.run();
    gfxlab_tests::snapshot(&mut harness, name);
}

#[test]
fn zebra_stripes_on_a_smooth_torus() {
    snapshot_material("viewport_material_zebra", Material::Zebra { stripes: 10.0 });
}

#[test]
fn curvature_colours_on_a_smooth_torus() {
    snapshot_material(
        "viewport_material_curvature",
        Material::Curvature { scale: 0.2 },
    );
}

#[test]
fn normals_as_colours_on_a_smooth_torus() {
    snapshot_material("viewport_material_normals", Material::Normals);
}

/// Two views of one torus, lit (with its wireframe) and with reflection
/// lines, whose cameras follow each other.
struct LinkedPair {
    left: Viewport,
    right: Viewport,
    /// Whether a gesture in each view ever moved its camera.
    left_moved: bool,
    right_moved: bool,
}

fn linked_pair_harness() -> Harness<'static, LinkedPair> {
    let render_state =
        gfxlab::headless::create_render_state().expect("a wgpu adapter (lavapipe on CI)");
    let for_ui = render_state.clone();
    let mut lit = torus_scene(Material::Lit);
    lit.meshes[0].wireframe = Some(Wireframe {
        color: Color32::from_rgb(40, 44, 56),
        width_px: 1.0,
    });
    let zebra = torus_scene(Material::Zebra { stripes: 10.0 });
    let pair = LinkedPair {
        left: Viewport::new(OrbitCamera {
            distance: 5.4,
            ..torus_camera()
        }),
        right: Viewport::new(OrbitCamera {
            yaw: 2.2,
            pitch: -0.3,
            distance: 6.0,
            ..OrbitCamera::default()
        }),
        left_moved: false,
        right_moved: false,
    };
    Harness::builder()
        .with_size(egui::vec2(800.0, 400.0))
        .with_pixels_per_point(1.0)
        .renderer(WgpuTestRenderer::from_render_state(render_state))
        .build_ui_state(
            move |ui, pair: &mut LinkedPair| {
                egui::CentralPanel::no_frame().show(ui, |ui| {
                    ui.columns_const(|[left_ui, right_ui]| {
                        let left = pair.left.ui(left_ui, Some(&for_ui), &lit, &[]);
                        let right = pair.right.ui(right_ui, Some(&for_ui), &zebra, &[]);
                        pair.left_moved |= left.camera_changed_by_user;
                        pair.right_moved |= right.camera_changed_by_user;
                        if left.camera_changed_by_user {
                            pair.right.set_camera(pair.left.camera());
                            left_ui.ctx().request_repaint();
                        } else if right.camera_changed_by_user {
                            pair.left.set_camera(pair.right.camera());
                            right_ui.ctx().request_repaint();
                        }
                    });
                });
            },
            pair,
        )
}

#[test]
fn two_linked_viewports_render_side_by_side() {
    let mut harness = linked_pair_harness();
    harness.run();
    let left_start = harness.state().left.camera();
    assert_ne!(left_start, harness.state().right.camera());
    assert!(!harness.state().left_moved && !harness.state().right_moved);

    // Linking by hand: not a user change, and both report the same camera.
    harness.state_mut().right.set_camera(left_start);
    harness.run();
    let state = harness.state();
    assert_eq!(state.left.camera(), state.right.camera());
    assert!(!state.left_moved && !state.right_moved);
    assert!(!state.left.camera_changed_by_user() && !state.right.camera_changed_by_user());

    // Orbit the left view: the right one follows.
    let mut views: Vec<egui::Rect> = harness
        .get_all_by_label("3D viewport")
        .map(|node| node.rect())
        .collect();
    views.sort_by(|a, b| a.min.x.total_cmp(&b.min.x));
    assert_eq!(views.len(), 2, "two viewports: {views:?}");
    assert!(views[0].max.x <= views[1].min.x, "side by side: {views:?}");
    let start = views[0].center();
    harness.hover_at(start);
    harness.drag_at(start);
    harness.step();
    for i in 1..=8 {
        harness.hover_at(start + egui::vec2(i as f32 * -10.0, i as f32 * 3.0));
        harness.step();
    }
    harness.drop_at(start + egui::vec2(-80.0, 24.0));
    harness.run();
    let state = harness.state();
    assert!(state.left_moved, "the drag should move the left camera");
    assert!(!state.right_moved, "the right view was not touched");
    let moved = state.left.camera();
    assert!(
        (moved.yaw - left_start.yaw).abs() > 0.5,
        "yaw should change by about 0.8 rad: {} -> {}",
        left_start.yaw,
        moved.yaw
    );
    assert_eq!(moved, state.right.camera());

    // Each view shows its own image: both halves are drawn, and differ.
    let image = harness.render().expect("render");
    let background = image.get_pixel(2, 2).0;
    let half = image.width() / 2;
    let drawn = |x0: u32| {
        (0..image.height())
            .flat_map(|y| (x0..x0 + half).map(move |x| (x, y)))
            .filter(|&(x, y)| image.get_pixel(x, y).0 != background)
            .count()
    };
    let (left_drawn, right_drawn) = (drawn(0), drawn(half));
    assert!(left_drawn > 20_000, "left view drew {left_drawn} pixels");
    assert!(right_drawn > 20_000, "right view drew {right_drawn} pixels");
    let differing = (0..image.height())
        .flat_map(|y| (0..half).map(move |x| (x, y)))
        .filter(|&(x, y)| image.get_pixel(x, y) != image.get_pixel(x + half, y))
        .count();
    assert!(
        differing > 20_000,
        "the two views should show different materials; {differing} pixels differ"
    );
    gfxlab_tests::snapshot(&mut harness, "viewport_material_linked_pair");
}
