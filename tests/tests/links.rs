//! Links to a scene from the running app: Copy link (menu and Ctrl+Shift+C)
//! puts a link on the clipboard that opens the same scene.

use egui_kittest::kittest::Queryable as _;
use gfxlab::AppState;
use gfxlab::state::link::Link;
use gfxlab::topics::ray::RayTopic;
use gfxlab_core::ray_sphere::Preset;
use gfxlab_tests::{WINDOW_SIZE, app_harness};

/// The text the last frames put on the clipboard.
fn copied(harness: &egui_kittest::Harness<'_, gfxlab::GfxApp>) -> Option<String> {
    harness
        .output()
        .platform_output
        .commands
        .iter()
        .find_map(|command| match command {
            egui::OutputCommand::CopyText(text) => Some(text.clone()),
            _ => None,
        })
}

fn ray_scene() -> AppState {
    let mut state = AppState {
        topic: "ray".to_owned(),
        ..AppState::default()
    };
    state.ray.query = Preset::Tangent.query();
    state
}

#[test]
fn ctrl_shift_c_copies_a_link_that_opens_the_same_scene() {
    let mut harness = app_harness(ray_scene(), WINDOW_SIZE);
    harness.run();
    // One frame for the key press, so its output is the last one.
    harness.event(egui::Event::Key {
        key: egui::Key::C,
        physical_key: None,
        pressed: true,
        repeat: false,
        modifiers: egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
    });
    harness.step();
    let text = copied(&harness).expect("Ctrl+Shift+C copies the link");
    assert!(text.starts_with("#v1/ray/"), "{text}");
    let shown = harness.state().state();
    let link = Link::parse(&text).expect("the copied link reads back");
    assert_eq!(link.apply_to(&shown), shown);
    assert_eq!(link.state.ray, shown.ray);

    // Opening it elsewhere shows the same ray scene.
    let mut other = app_harness(link.apply_to(&AppState::default()), WINDOW_SIZE);
    other.run();
    assert_eq!(other.state().topic_id(), "ray");
    assert_eq!(
        other.state().topic::<RayTopic>().state().query,
        Preset::Tangent.query()
    );
}

#[test]
fn file_copy_link_copies_it_too() {
    let mut harness = app_harness(ray_scene(), WINDOW_SIZE);
    harness.run();
    harness.get_by_label("File").click();
    harness.run();
    harness.get_by_label_contains("Copy link").click();
    harness.step();
    let text = copied(&harness).expect("File → Copy link copies the link");
    assert_eq!(
        Link::parse(&text).expect("reads").state.ray,
        harness.state().state().ray
    );
    harness.run();
    harness.get_by_label_contains("Copied the link to this scene");
}

/// The app as `gfxlab --state TEXT` starts it (no saved settings here).
fn started_with(text: &str) -> egui_kittest::Harness<'static, gfxlab::GfxApp> {
    let text = text.to_owned();
    gfxlab_tests::app_builder(WINDOW_SIZE).build_eframe(move |cc| {
        gfxlab_tests::name_adapter_once(cc.wgpu_render_state.as_ref());
        gfxlab::GfxApp::new(cc, Some(&text))
    })
}

#[test]
fn starting_with_a_link_opens_its_scene() {
    let fragment = Link::of(ray_scene()).fragment();
    let mut harness = started_with(&format!("https://example.org/gfxlab/#{fragment}"));
    harness.run();
    assert_eq!(harness.state().topic_id(), "ray");
    assert_eq!(
        harness.state().topic::<RayTopic>().state().query,
        Preset::Tangent.query()
    );
}

#[test]
fn starting_with_a_bad_link_opens_the_usual_scene_and_says_why() {
    for (text, reason) in [
        ("v7/ray/e30", "made by a newer gfxlab"),
        ("v1/ray/eyJyYXk", "cut short or damaged"),
        (
            "v1/sphere/eyJzcGhlcmUiOnsiYnVkZ2V0IjozfX0",
            "value gfxlab refuses",
        ),
    ] {
        let mut harness = started_with(text);
        harness.run();
        // The usual start (no saved settings here): the defaults, framed.
        let shown = harness.state().state();
        let defaults = AppState::default();
        assert_eq!(shown.topic, "viewer");
        assert_eq!(shown.viewer.source, defaults.viewer.source);
        assert_eq!(shown.viewer.options, defaults.viewer.options);
        assert_eq!(
            (shown.ray, shown.sphere, shown.subdivision),
            (defaults.ray, defaults.sphere, defaults.subdivision)
        );
        harness.get_by_label_contains(reason);
        harness.get_by_label_contains("This link could not be opened");
        if text.starts_with("v7") {
            // The whole window: the browser test (scripts/browser_test.py)
            // compares the page's frame for this link with this picture.
            gfxlab_tests::snapshot(&mut harness, "links_future_version_notice");
        }
    }
}

/// Opening a link puts a new topic on screen in place of the old one; the
/// old view's texture is let go by egui's renderer (it was kept, a texture
/// the size of the view for every link and walkthrough step, until the app
/// quit).
#[test]
fn a_replaced_view_lets_go_of_its_texture() {
    let render_state = std::sync::Arc::new(std::sync::Mutex::new(None));
    let kept = render_state.clone();
    let mut harness = gfxlab_tests::app_builder(WINDOW_SIZE).build_eframe(move |cc| {
        gfxlab_tests::name_adapter_once(cc.wgpu_render_state.as_ref());
        *kept.lock().expect("not poisoned") = cc.wgpu_render_state.clone();
        gfxlab::GfxApp::from_state(&cc.egui_ctx, cc.wgpu_render_state.clone(), ray_scene())
    });
    harness.run();
    let render_state = render_state
        .lock()
        .expect("not poisoned")
        .clone()
        .expect("the tests render on wgpu");
    let texture = |harness: &mut egui_kittest::Harness<'_, gfxlab::GfxApp>| {
        harness
            .state_mut()
            .current_viewport_mut()
            .and_then(|viewport| viewport.texture_id())
            .expect("the ray topic drew its 3D view")
    };
    let old = texture(&mut harness);
    assert!(render_state.renderer.read().texture(&old).is_some());
    let ctx = harness.ctx.clone();
    let mut state = ray_scene();
    state.ray.query = Preset::Miss.query();
    let link = Link::of(state).fragment();
    harness.state_mut().open_link(&ctx, &link);
    harness.run();
    let new = texture(&mut harness);
    assert_ne!(new, old, "the link's topic has a view of its own");
    assert!(render_state.renderer.read().texture(&new).is_some());
    assert!(
        render_state.renderer.read().texture(&old).is_none(),
        "the replaced view's texture is still held"
    );
}
