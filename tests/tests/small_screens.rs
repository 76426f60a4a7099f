//! Phones and tablets: every topic at 390×844 and 844×390 points (a phone
//! upright and on its side: the compact layout, the view first and a sheet
//! of tabs) and at 820×1180 and 1024×768 (a tablet upright, the medium
//! layout's one side panel, and on its side), nothing off the screen and
//! no overlaps, in each tab of the sheet; the snapshots have been looked at.

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use gfxlab::layout::Layout;
use gfxlab::state::subdivision::SubdivisionState;
use gfxlab::{AppState, GfxApp, Tab};
use gfxlab_tests::app_builder;

const TOPICS: [&str; 4] = ["viewer", "ray", "sphere", "subdivision"];

const PHONE: egui::Vec2 = egui::vec2(390.0, 844.0);
const PHONE_ON_ITS_SIDE: egui::Vec2 = egui::vec2(844.0, 390.0);
const TABLET: egui::Vec2 = egui::vec2(820.0, 1180.0);
const TABLET_ON_ITS_SIDE: egui::Vec2 = egui::vec2(1024.0, 768.0);

fn state_on(topic: &str) -> AppState {
    AppState {
        topic: topic.to_owned(),
        subdivision: SubdivisionState {
            editor_open: topic == "subdivision",
            editor_valence: 5,
            ..SubdivisionState::default()
        },
        ..AppState::default()
    }
}

/// The app on `topic` at `size` points, settled; the subdivision topic
/// with its stencil editor open.
fn on(topic: &str, size: egui::Vec2) -> Harness<'static, GfxApp> {
    on_with(topic, app_builder(size))
}

/// [`on`] with the harness `builder` makes.
fn on_with(topic: &str, builder: egui_kittest::HarnessBuilder<GfxApp>) -> Harness<'static, GfxApp> {
    let state = state_on(topic);
    let mut harness = builder.build_eframe(move |cc| {
        gfxlab_tests::name_adapter_once(cc.wgpu_render_state.as_ref());
        GfxApp::from_state(&cc.egui_ctx, cc.wgpu_render_state.clone(), state)
    });
    settle(&mut harness, topic);
    harness
}

fn settle(harness: &mut Harness<'static, GfxApp>, topic: &str) {
    harness.run();
    gfxlab_tests::step_while_busy(harness, |app| app.busy().is_some(), topic);
    harness.run();
}

/// Every control's role, label and box in points (scroll bars left out:
/// they sit on their area's edge by design).
fn controls(harness: &Harness<'_, GfxApp>) -> Vec<(String, egui::Rect)> {
    harness
        .root()
        .children_recursive()
        .filter_map(|node| {
            let node = node.accesskit_node();
            let role = node.role();
            if node.is_hidden()
                || !egui::accessibility::is_input(role)
                || role == egui::accesskit::Role::ScrollBar
                || role == egui::accesskit::Role::Splitter
            {
                return None;
            }
            let b = node.bounding_box()?;
            let rect = egui::Rect::from_min_max(
                egui::pos2(b.x0 as f32, b.y0 as f32),
                egui::pos2(b.x1 as f32, b.y1 as f32),
            );
            Some((
                format!("{role:?} {:?}", node.label().unwrap_or_default()),
                rect,
            ))
        })
        .collect()
}

/// A draggable handle of the ray's cross-section.
fn is_handle(control: &str) -> bool {
    ["eye E", "tip of D", "centre C", "radius r"]
        .iter()
        .any(|name| control.starts_with(&format!("Button \"{name}")))
}

/// What is wrong with the frame: controls past the screen's sides, drawn
/// over one another, or (in the compact layout) shorter than a fingertip.
fn problems(harness: &Harness<'_, GfxApp>, size: egui::Vec2) -> Vec<String> {
    let compact = harness.state().layout().is_compact();
    let all = controls(harness);
    let mut found = Vec::new();
    for (i, (a, ra)) in all.iter().enumerate() {
        if ra.min.x < -0.5 || ra.max.x > size.x + 0.5 {
            found.push(format!(
                "{a} off the screen at x {:.0}..{:.0}",
                ra.min.x, ra.max.x
            ));
        }
        // A control scrolled out of its area's sight has a box there too:
        // only what is on screen can be tapped.
        let on_screen = ra.min.y >= 0.0 && ra.max.y <= size.y;
        if compact && on_screen && ra.height() < gfxlab::layout::TAP - 0.5 {
            found.push(format!("{a} only {:.0} points tall", ra.height()));
        }
        for (b, rb) in all.iter().skip(i + 1) {
            // Two handles of a view may reach over one another: a press
            // picks the nearer.
            if is_handle(a) && is_handle(b) {
                continue;
            }
            if ra.shrink(1.0).intersects(rb.shrink(1.0)) {
                found.push(format!("{a} and {b} overlap"));
            }
        }
    }
    found
}

/// The share of the screen the topic's view has.
fn view_share(harness: &Harness<'_, GfxApp>, size: egui::Vec2) -> f32 {
    harness.state().view_rect().area() / (size.x * size.y)
}

fn check(harness: &Harness<'_, GfxApp>, size: egui::Vec2, what: &str) {
    let found = problems(harness, size);
    assert!(
        found.is_empty(),
        "{what} at {}x{}: {found:#?}",
        size.x,
        size.y
    );
}

/// Taps the sheet's tab `label`.
fn tap_tab(harness: &mut Harness<'static, GfxApp>, label: &str, topic: &str) {
    harness.get_by_label(label).click();
    settle(harness, topic);
}

#[test]
fn a_phone_gets_the_compact_layout_and_the_view_first() {
    for (size, portrait) in [(PHONE, true), (PHONE_ON_ITS_SIDE, false)] {
        for topic in TOPICS {
            let harness = on(topic, size);
            assert_eq!(harness.state().layout(), Layout::Compact { portrait });
            // The sheet starts closed, the view on the screen (the
            // stencil editor, open, waits in its tab).
            assert!(
                !harness.state().sheet().1,
                "{topic}: the sheet starts closed"
            );
            let share = view_share(&harness, size);
            assert!(share > 0.6, "{topic} at {size:?}: the view has {share:.2}");
            check(&harness, size, topic);
        }
    }
}

#[test]
fn every_tab_of_the_phones_sheet_fits() {
    for size in [PHONE, PHONE_ON_ITS_SIDE] {
        for topic in TOPICS {
            let mut harness = on(topic, size);
            let mut tabs = vec!["Topics", "Controls"];
            tabs.extend(match topic {
                "ray" => &["Plot", "Practice"][..],
                "sphere" => &["Compare", "Practice"][..],
                "subdivision" => &["Stencil", "Practice"][..],
                _ => &[][..],
            });
            for tab in tabs {
                tap_tab(&mut harness, tab, topic);
                assert!(harness.state().sheet().1, "{topic}: {tab} opens the sheet");
                check(&harness, size, &format!("{topic}, {tab} tab"));
                // With the sheet open the view keeps more than half of the
                // screen upright and the most of it on its side.
                let share = view_share(&harness, size);
                assert!(
                    share > 0.45,
                    "{topic} {tab} at {size:?}: the view has {share:.2}"
                );
            }
        }
    }
}

#[test]
fn a_tablet_gets_one_side_panel_that_folds() {
    for topic in TOPICS {
        let mut harness = on(topic, TABLET);
        assert_eq!(harness.state().layout(), Layout::Medium);
        assert!(harness.state().sheet().1, "the side panel starts open");
        check(&harness, TABLET, topic);
        harness.get_by_label("Hide").click();
        settle(&mut harness, topic);
        assert!(
            !harness.state().sheet().1,
            "{topic}: the side panel folds away"
        );
        let share = view_share(&harness, TABLET);
        assert!(share > 0.8, "{topic}: folded, the view has {share:.2}");
        check(&harness, TABLET, &format!("{topic}, folded"));
    }
    for topic in TOPICS {
        let harness = on(topic, TABLET_ON_ITS_SIDE);
        assert_eq!(harness.state().layout(), Layout::Wide);
        check(&harness, TABLET_ON_ITS_SIDE, topic);
    }
}

#[test]
fn turning_the_device_keeps_the_scene() {
    let mut harness = on("ray", PHONE);
    tap_tab(&mut harness, "Controls", "ray");
    // The scene (the camera frames the view's new shape until it is moved).
    let scene = |harness: &Harness<'static, GfxApp>| {
        let ray = harness.state().state().ray;
        (ray.query, ray.layout, ray.solver, ray.precision)
    };
    let before = scene(&harness);
    harness.set_size(PHONE_ON_ITS_SIDE);
    settle(&mut harness, "ray");
    assert_eq!(
        harness.state().layout(),
        Layout::Compact { portrait: false }
    );
    assert_eq!(scene(&harness), before);
    assert_eq!(harness.state().sheet(), (Tab::Controls, true));
    harness.set_size(TABLET);
    settle(&mut harness, "ray");
    assert_eq!(harness.state().layout(), Layout::Medium);
    assert_eq!(scene(&harness), before);
}

/// Where the panel `name` was drawn in the last frame.
fn panel(harness: &Harness<'static, GfxApp>, name: &str) -> egui::Rect {
    harness
        .state()
        .panels()
        .iter()
        .find(|(n, _)| *n == name)
        .map_or_else(|| panic!("no {name} drawn"), |(_, at)| *at)
}

/// The pictures (kept small: the whole screen where the layout is the
/// point, the sheet where its page is): a phone upright with the sheet
/// closed and open on the controls, each topic's controls in the sheet,
/// the phone on its side with the sheet open, a tablet's side panel.
#[test]
fn snapshots_on_phones_and_tablets() {
    let mut harness = on("ray", PHONE);
    gfxlab_tests::snapshot(&mut harness, "small_ray_390x844");
    for topic in TOPICS {
        let mut harness = on(topic, PHONE);
        tap_tab(&mut harness, "Controls", topic);
        if topic == "ray" {
            gfxlab_tests::snapshot(&mut harness, "small_ray_390x844_controls");
        } else {
            let sheet = panel(&harness, "sheet");
            gfxlab_tests::snapshot_region(
                &mut harness,
                format!("small_{topic}_390x844_controls"),
                sheet,
            );
        }
    }
    let mut harness = on("subdivision", PHONE);
    tap_tab(&mut harness, "Stencil", "subdivision");
    let sheet = panel(&harness, "sheet");
    gfxlab_tests::snapshot_region(&mut harness, "small_subdivision_390x844_stencil", sheet);
    let mut harness = on("sphere", PHONE_ON_ITS_SIDE);
    tap_tab(&mut harness, "Compare", "sphere");
    gfxlab_tests::snapshot(&mut harness, "small_sphere_844x390_compare");
    let mut harness = on("ray", TABLET);
    let side = panel(&harness, "side");
    gfxlab_tests::snapshot_region(&mut harness, "small_ray_820x1180_side", side);
}

/// The primary button pressed or let go at `pos`.
fn primary(pos: egui::Pos2, pressed: bool) -> egui::Event {
    egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    }
}

/// Presses at `from` and moves up by `step` points `steps` times, a frame
/// each, without letting go; where it ends.
fn press_and_move_up(
    harness: &mut Harness<'static, GfxApp>,
    from: egui::Pos2,
    step: f32,
    steps: usize,
) -> egui::Pos2 {
    harness.drag_at(from);
    harness.step();
    let mut at = from;
    for _ in 0..steps {
        at.y -= step;
        harness.hover_at(at);
        harness.step();
    }
    at
}

/// Fingers at `at` in phase `phase`, then a frame: as eframe's page
/// sends them, a touch event for each finger and the first finger as the
/// pointer too.
fn fingers(harness: &mut Harness<'static, GfxApp>, phase: egui::TouchPhase, at: &[egui::Pos2]) {
    let first = at[0];
    let button = |pressed| primary(first, pressed);
    match phase {
        egui::TouchPhase::Start => {
            harness.event(egui::Event::PointerMoved(first));
            harness.event(button(true));
        }
        egui::TouchPhase::Move => harness.event(egui::Event::PointerMoved(first)),
        egui::TouchPhase::End | egui::TouchPhase::Cancel => {
            harness.event(button(false));
            harness.event(egui::Event::PointerGone);
        }
    }
    for (id, pos) in at.iter().enumerate() {
        harness.event(egui::Event::Touch {
            device_id: egui::TouchDeviceId(1),
            id: egui::TouchId(id as u64),
            phase,
            pos: *pos,
            force: None,
        });
    }
    harness.step();
}

/// Two fingers about `centre`, `from` points apart, spreading to `to`
/// apart and moving by `shift` on the way.
fn pinch(
    harness: &mut Harness<'static, GfxApp>,
    centre: egui::Pos2,
    from: f32,
    to: f32,
    shift: egui::Vec2,
) {
    use egui::TouchPhase::{End, Move, Start};
    let pair = |d: f32, moved: egui::Vec2| {
        [
            centre + moved - egui::vec2(d / 2.0, 0.0),
            centre + moved + egui::vec2(d / 2.0, 0.0),
        ]
    };
    fingers(harness, Start, &pair(from, egui::Vec2::ZERO));
    for step in 1..=4 {
        let t = step as f32 / 4.0;
        fingers(harness, Move, &pair(from + (to - from) * t, shift * t));
    }
    fingers(harness, End, &pair(to, shift));
    harness.run();
}

fn handle(harness: &Harness<'static, GfxApp>, name: &str) -> egui::Pos2 {
    harness
        .state()
        .handles(&harness.ctx)
        .into_iter()
        .find(|(n, _)| n == name)
        .map_or_else(|| panic!("no handle {name} on screen"), |(_, at)| at)
}

#[test]
fn a_pinch_zooms_and_two_fingers_pan_the_3d_view() {
    let mut harness = on("viewer", PHONE);
    let view = harness.state().view_rect();
    let before = harness
        .state_mut()
        .current_viewport_mut()
        .expect("a 3D view")
        .camera();
    pinch(&mut harness, view.center(), 60.0, 180.0, egui::Vec2::ZERO);
    let zoomed = harness
        .state_mut()
        .current_viewport_mut()
        .expect("a 3D view")
        .camera();
    assert!(
        zoomed.distance < before.distance * 0.6,
        "spreading the fingers three times apart comes closer: {} to {}",
        before.distance,
        zoomed.distance
    );
    assert_eq!(
        (zoomed.yaw, zoomed.pitch),
        (before.yaw, before.pitch),
        "a pinch does not orbit"
    );
    pinch(
        &mut harness,
        view.center(),
        100.0,
        100.0,
        egui::vec2(80.0, 0.0),
    );
    let panned = harness
        .state_mut()
        .current_viewport_mut()
        .expect("a 3D view")
        .camera();
    assert_ne!(
        panned.target, zoomed.target,
        "two fingers moving together pan"
    );
    assert_eq!(
        (panned.yaw, panned.pitch),
        (zoomed.yaw, zoomed.pitch),
        "and do not orbit"
    );
}

#[test]
fn a_pinch_zooms_the_cross_section_and_a_double_tap_fits_it_again() {
    // Frames a sixtieth of a second apart: a double tap's two taps come
    // within egui's 0.3 s (one press or release a frame).
    let builder = app_builder(PHONE).with_step_dt(1.0 / 60.0);
    let mut harness = on_with("ray", builder);
    let (e, c) = (handle(&harness, "E"), handle(&harness, "C"));
    let query = harness.state().state().ray.query;
    let between = e.distance(c);
    pinch(&mut harness, c, 40.0, 80.0, egui::Vec2::ZERO);
    let (e2, c2) = (handle(&harness, "E"), handle(&harness, "C"));
    assert!(
        (e2.distance(c2) / between - 2.0).abs() < 0.05,
        "twice as far apart: {between} to {}",
        e2.distance(c2)
    );
    assert!(
        c2.distance(c) < 1.0,
        "the point under the fingers stays: {c:?} to {c2:?}"
    );
    assert_eq!(
        harness.state().state().ray.query,
        query,
        "zooming moves no handle"
    );
    // A double tap away from the handles fits the view again.
    let empty = harness.state().view_rect().left_top() + egui::vec2(30.0, 120.0);
    harness.event(egui::Event::PointerMoved(empty));
    for pressed in [true, false, true, false] {
        harness.event(primary(empty, pressed));
    }
    harness.run();
    assert!(handle(&harness, "E").distance(e) < 1.0, "fitted again");
}

#[test]
fn one_finger_drags_e_where_handles_says_it_is() {
    let mut harness = on("ray", PHONE);
    let e = handle(&harness, "E");
    let before = harness.state().state().ray.query.eye;
    // A fingertip's reach: pressed 15 points beside the handle's centre.
    let start = e + egui::vec2(0.0, 15.0);
    let end = press_and_move_up(&mut harness, start, 12.0, 5);
    harness.event(primary(end, false));
    harness.run();
    let after = harness.state().state().ray.query.eye;
    assert_ne!(after, before, "E moved");
    let moved = handle(&harness, "E");
    assert!(
        moved.y < e.y - 40.0,
        "E followed the finger up: {e:?} to {moved:?}"
    );
}

/// The app at step `step` of walkthrough `part` on a screen of `size`.
fn at_step(
    part: gfxlab::walkthrough::Part,
    step: usize,
    size: egui::Vec2,
) -> Harness<'static, GfxApp> {
    let mut harness = app_builder(size).build_eframe(move |cc| {
        gfxlab_tests::name_adapter_once(cc.wgpu_render_state.as_ref());
        GfxApp::at_walkthrough_step(&cc.egui_ctx, cc.wgpu_render_state.clone(), part, step)
            .expect("every step exists")
    });
    settle(&mut harness, "the step's scene");
    harness
}

#[test]
fn every_walkthrough_step_fits_a_phone_and_a_tablet() {
    use gfxlab::walkthrough::Part;
    for size in [PHONE, PHONE_ON_ITS_SIDE, TABLET, TABLET_ON_ITS_SIDE] {
        for part in Part::ALL {
            let steps = part.walkthrough().expect("the file reads").steps.len();
            for step in 0..steps {
                let harness = at_step(part, step, size);
                let what = format!("walkthrough ({}) step {}", part.id(), step + 1);
                check(&harness, size, &what);
                // The bar says the step over the view, which keeps a third
                // of the screen or more.
                let share = view_share(&harness, size);
                assert!(share > 0.3, "{what} at {size:?}: the view has {share:.2}");
            }
        }
    }
    let mut harness = at_step(Part::A, 2, PHONE);
    gfxlab_tests::snapshot(&mut harness, "small_walkthrough_a_03_390x844");
}

#[test]
fn the_eye_view_is_a_preview_while_e_is_dragged() {
    // The tablet's side panel shows the eye view beside the cross-section.
    let mut harness = on("ray", TABLET);
    let ray = |h: &Harness<'static, GfxApp>| {
        h.state()
            .topic::<gfxlab::topics::ray::RayTopic>()
            .eye_view_pixels()
    };
    assert_eq!(ray(&harness), 320 * 240, "the whole image at rest");
    let e = handle(&harness, "E");
    let end = press_and_move_up(&mut harness, e, 10.0, 4);
    assert_eq!(
        ray(&harness),
        80 * 60,
        "a quarter of the width and height while dragged"
    );
    harness.event(primary(end, false));
    harness.run();
    assert_eq!(ray(&harness), 320 * 240, "the whole image once let go");
}

#[test]
fn the_practice_tab_opens_practice_and_closing_practice_leaves_it() {
    let mut harness = on("ray", PHONE);
    assert!(!harness.state().practice_open());
    tap_tab(&mut harness, "Practice", "ray");
    assert!(harness.state().practice_open(), "the tab opens practice");
    assert_eq!(harness.state().sheet(), (Tab::Practice, true));
    assert_eq!(
        harness.state().practice_rect(),
        Some(panel(&harness, "sheet")),
        "the sheet is the practice panel"
    );
    // Closed from the View menu (or Ctrl+P): the sheet turns to the controls.
    harness.state_mut().toggle_practice();
    settle(&mut harness, "ray");
    assert_eq!(harness.state().sheet(), (Tab::Controls, true));
    assert_eq!(harness.state().practice_rect(), None);
    // Ctrl+P opens it again on its tab.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::P);
    settle(&mut harness, "ray");
    assert_eq!(harness.state().sheet(), (Tab::Practice, true));
}
