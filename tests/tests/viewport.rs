//! The shared viewport on its own: every kind of primitive a topic can hand
//! it, picking, and the promise that headless renders match kittest's.

use std::sync::Arc;

use egui::Color32;
use egui_kittest::{Harness, wgpu::WgpuTestRenderer};
use gfxlab::viewport::{
    Label, LineSet, MeshColors, OrbitCamera, PointSet, Scene, SceneMesh, Shading, Surface,
    Viewport, Wireframe,
};
use gfxlab_tests::snapshot_options;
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
    let render_state =
        gfxlab::headless::create_render_state().expect("a wgpu adapter (lavapipe on CI)");
    let for_ui = render_state.clone();
    let camera = OrbitCamera {
        target: Vec3::new(0.5, 0.0, 0.0),
        distance: 9.0,
        ..OrbitCamera::default()
    };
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
    harness.snapshot_options("viewport_primitives", &snapshot_options());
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
