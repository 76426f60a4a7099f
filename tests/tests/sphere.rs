//! Screenshot and interaction tests of the sphere tessellation topic.

use gfxlab::AppState;
use gfxlab::state::sphere::{SphereState, Stage};
use gfxlab::topics::sphere::SphereTopic;
use gfxlab_core::tessellation::{Base, Method, SphereSpec};
use gfxlab_tests::{SMALL_WINDOW, app_harness};

fn sphere_state(method: Method, budget: u64) -> AppState {
    AppState {
        topic: "sphere".to_owned(),
        sphere: SphereState {
            method,
            budget,
            ..SphereState::default()
        },
        ..AppState::default()
    }
}

fn method_snapshot(method: Method) {
    let mut harness = app_harness(sphere_state(method, 2000), SMALL_WINDOW);
    harness.run();
    let topic = harness.state().topic::<SphereTopic>();
    let spec = topic.current_spec().expect("2000 fits every method");
    assert!(spec.triangle_count() <= 2000);
    let shown = topic.shown.as_ref().expect("a mesh is shown");
    assert_eq!(shown.metrics.faces, spec.triangle_count());
    assert_eq!(shown.metrics.euler, 2);
    let view = gfxlab_tests::view_region(&mut harness);
    gfxlab_tests::snapshot_region(&mut harness, format!("sphere_{}", method.id()), view);
}

macro_rules! method_tests {
    ($($name:ident => $method:expr),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                method_snapshot($method);
            }
        )*

        #[test]
        fn every_method_has_a_screenshot_test() {
            let tested = [$($method),*];
            assert_eq!(tested, Method::ALL);
        }
    };
}

method_tests!(
    tetrahedron => Method::Split(Base::Tetrahedron),
    octahedron => Method::Split(Base::Octahedron),
    icosahedron => Method::Split(Base::Icosahedron),
    uv => Method::Uv,
    geodesic_tetrahedron => Method::Geodesic(Base::Tetrahedron),
    geodesic_octahedron => Method::Geodesic(Base::Octahedron),
    geodesic_icosahedron => Method::Geodesic(Base::Icosahedron),
    normalized_cube => Method::NormalizedCube,
    spherified_cube => Method::SpherifiedCube,
);

#[test]
fn stepping_back_shows_the_split_before_the_push() {
    let mut harness = app_harness(
        sphere_state(Method::Split(Base::Icosahedron), 400),
        SMALL_WINDOW,
    );
    harness.run();
    assert_eq!(
        harness.state().topic::<SphereTopic>().levels(),
        Some((2, 2))
    );
    // Left arrow: level 2 with its midpoints still on the flat faces of level 1.
    harness.key_press(egui::Key::ArrowLeft);
    harness.run();
    let topic = harness.state().topic::<SphereTopic>();
    assert_eq!(topic.levels(), Some((2, 2)));
    assert_eq!(topic.state.stage, Stage::Split);
    let shown = topic.shown.as_ref().expect("shown");
    assert_eq!(
        shown.spec,
        SphereSpec::Split {
            base: Base::Icosahedron,
            level: 2
        }
    );
    assert_eq!(shown.stage, Stage::Split);
    // Level 1 has 42 vertices and 120 edges: one new midpoint per edge.
    assert_eq!(shown.new_vertices.len(), 120);
    // Before the push the surface is still level 1's: the same largest distance
    // from the sphere, and more than level 2 once pushed.
    let measure = |level| {
        let spec = SphereSpec::Split {
            base: Base::Icosahedron,
            level,
        };
        let mesh = gfxlab_core::tessellation::generate(&spec, 1.0).expect("mesh");
        gfxlab_core::tessellation::metrics(&mesh, 1.0).max_deviation
    };
    let (level1, level2) = (measure(1), measure(2));
    assert!(
        (shown.metrics.max_deviation - level1).abs() < 1e-6,
        "{} vs {level1}",
        shown.metrics.max_deviation
    );
    assert!(level1 > level2 * 3.0, "{level1} vs {level2}");
    let view = gfxlab_tests::view_region(&mut harness);
    gfxlab_tests::snapshot_region(&mut harness, "sphere_step_split_substep", view);

    // Twice more: back to level 1, fully pushed.
    harness.key_press(egui::Key::ArrowLeft);
    harness.run();
    let topic = harness.state().topic::<SphereTopic>();
    assert_eq!(topic.levels(), Some((1, 2)));
    assert_eq!(topic.state.stage, Stage::Pushed);
    // Right twice returns to the planned level.
    harness.key_press(egui::Key::ArrowRight);
    harness.run();
    harness.key_press(egui::Key::ArrowRight);
    harness.run();
    assert_eq!(
        harness.state().topic::<SphereTopic>().levels(),
        Some((2, 2))
    );
    assert_eq!(
        harness.state().topic::<SphereTopic>().state.stage,
        Stage::Pushed
    );
}

#[test]
fn a_budget_too_small_is_explained_and_nothing_is_drawn() {
    let mut harness = app_harness(
        sphere_state(Method::Split(Base::Icosahedron), 10),
        SMALL_WINDOW,
    );
    harness.run();
    let topic = harness.state().topic::<SphereTopic>();
    let error = topic
        .planned
        .as_ref()
        .expect_err("20 faces do not fit in 10");
    assert!(error.to_string().contains("20"), "{error}");
    assert!(topic.shown.is_none());
}

#[test]
fn uv_sphere_coloured_by_triangle_area() {
    let mut state = sphere_state(Method::Uv, 800);
    state.sphere.coloring = gfxlab::state::sphere::Coloring::Area;
    state.sphere.reference_sphere = false;
    let mut harness = app_harness(state, SMALL_WINDOW);
    harness.run();
    let shown = harness
        .state()
        .topic::<SphereTopic>()
        .shown
        .as_ref()
        .expect("shown");
    // The thin triangles at the poles are far smaller than those at the
    // equator: a much larger spread than a geodesic sphere of the same size.
    let spec = gfxlab_core::tessellation::plan(
        Method::Geodesic(Base::Icosahedron),
        800,
        gfxlab_core::tessellation::Fit::Under,
    )
    .expect("plan");
    let geodesic = gfxlab_core::tessellation::metrics(
        &gfxlab_core::tessellation::generate(&spec, 1.0).expect("mesh"),
        1.0,
    );
    assert!(
        shown.metrics.area_ratio > 2.0 * geodesic.area_ratio,
        "{} vs {}",
        shown.metrics.area_ratio,
        geodesic.area_ratio
    );
    let view = gfxlab_tests::view_region(&mut harness);
    gfxlab_tests::snapshot_region(&mut harness, "sphere_uv_area_colouring", view);
}
