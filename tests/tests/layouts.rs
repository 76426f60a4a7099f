//! Layouts that fit: every topic at the sizes of a small laptop, a
//! projector and a desktop, and at 2 pixels a point (a 1920×1080 laptop at
//! 200 %, 960×540 points): no control runs off the window's edge, and the
//! snapshots at 1280×720 and at 2× have been looked at.

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use gfxlab::state::subdivision::SubdivisionState;
use gfxlab::{AppState, GfxApp};
use gfxlab_tests::app_builder;

const TOPICS: [&str; 4] = ["viewer", "ray", "sphere", "subdivision"];

/// The app on `topic` at `size` points and `pixels_per_point`; the
/// subdivision topic with its stencil editor open (the panel that needs
/// the most room).
fn on(topic: &str, size: egui::Vec2, pixels_per_point: f32) -> Harness<'static, GfxApp> {
    let state = AppState {
        topic: topic.to_owned(),
        subdivision: SubdivisionState {
            editor_open: true,
            editor_valence: 5,
            ..SubdivisionState::default()
        },
        ..AppState::default()
    };
    let mut harness = app_builder(size)
        .with_pixels_per_point(pixels_per_point)
        .build_eframe(move |cc| {
            gfxlab_tests::name_adapter_once(cc.wgpu_render_state.as_ref());
            GfxApp::from_state(&cc.egui_ctx, cc.wgpu_render_state.clone(), state)
        });
    harness.run();
    // The sphere's comparison of every method is measured in the background.
    gfxlab_tests::step_while_busy(&mut harness, |app| app.busy().is_some(), topic);
    harness.run();
    harness
}

/// Every control (a widget one can press, type in or drag) that pokes out
/// of the window's left or right edge, by role and label. Long panels
/// scroll up and down, so only the sides are checked. (The accessibility
/// tree's boxes are in pixels, `size` in points.)
fn cut_off(harness: &Harness<'_, GfxApp>, size: egui::Vec2, pixels_per_point: f32) -> Vec<String> {
    let right = f64::from(size.x * pixels_per_point);
    harness
        .root()
        .children_recursive()
        .filter_map(|node| {
            let node = node.accesskit_node();
            if node.is_hidden() || !egui::accessibility::is_input(node.role()) {
                return None;
            }
            let b = node.bounding_box()?;
            let inside = b.x0 >= -0.5 && b.x1 <= right + 0.5;
            (!inside).then(|| {
                format!(
                    "{:?} {:?} at x {:.0}..{:.0}",
                    node.role(),
                    node.label().unwrap_or_default(),
                    b.x0,
                    b.x1
                )
            })
        })
        .filter(|what| !what.starts_with(&format!("{:?}", Role::ScrollBar)))
        .collect()
}

/// Every control, by role and label, with its box; and the panels' edges
/// (their resize handles).
fn controls(harness: &Harness<'_, GfxApp>) -> (Vec<(String, egui::Rect)>, Vec<egui::Rect>) {
    let mut controls = Vec::new();
    let mut edges = Vec::new();
    for node in harness.root().children_recursive() {
        let node = node.accesskit_node();
        let role = node.role();
        if node.is_hidden() || !egui::accessibility::is_input(role) || role == Role::ScrollBar {
            continue;
        }
        let Some(b) = node.bounding_box() else {
            continue;
        };
        let rect = egui::Rect::from_min_max(
            egui::pos2(b.x0 as f32, b.y0 as f32),
            egui::pos2(b.x1 as f32, b.y1 as f32),
        );
        if role == Role::Splitter {
            edges.push(rect);
        } else {
            controls.push((
                format!("{role:?} {:?}", node.label().unwrap_or_default()),
                rect,
            ));
        }
    }
    (controls, edges)
}

/// Controls drawn over another, or reaching across a panel's edge (a row
/// too wide for its panel, clipped there, its end under the next panel).
fn overlapping(harness: &Harness<'_, GfxApp>) -> Vec<String> {
    let (controls, edges) = controls(harness);
    let mut found = Vec::new();
    for (i, (a, ra)) in controls.iter().enumerate() {
        for (b, rb) in controls.iter().skip(i + 1) {
            // A pixel's touch is spacing, not overlap.
            if ra.shrink(1.0).intersects(rb.shrink(1.0)) {
                found.push(format!("{a} and {b}"));
            }
        }
        for edge in &edges {
            let centre = edge.center();
            let across = if edge.height() > edge.width() {
                // A side panel's edge: a control beside it reaching over its x.
                ra.min.x + 1.0 < centre.x
                    && centre.x < ra.max.x - 1.0
                    && ra.y_range().intersects(edge.y_range())
            } else {
                // A bottom panel's edge: a control reaching over its y.
                ra.min.y + 1.0 < centre.y
                    && centre.y < ra.max.y - 1.0
                    && ra.x_range().intersects(edge.x_range())
            };
            if across {
                found.push(format!("{a} across a panel's edge at {centre:?}"));
            }
        }
    }
    found
}

#[test]
fn no_control_runs_off_the_window_at_any_common_size() {
    for (size, ppp) in [
        (egui::vec2(1280.0, 720.0), 1.0),
        (egui::vec2(1366.0, 768.0), 1.0),
        (egui::vec2(1920.0, 1080.0), 1.0),
        (egui::vec2(960.0, 540.0), 2.0),
    ] {
        for topic in TOPICS {
            let harness = on(topic, size, ppp);
            let cut = cut_off(&harness, size, ppp);
            assert!(
                cut.is_empty(),
                "{topic} at {}x{} points, {ppp}x: cut off: {cut:#?}",
                size.x,
                size.y
            );
            let over = overlapping(&harness);
            assert!(
                over.is_empty(),
                "{topic} at {}x{} points, {ppp}x: overlapping: {over:#?}",
                size.x,
                size.y
            );
        }
    }
}

#[test]
fn every_topic_at_1280x720() {
    for topic in TOPICS {
        let mut harness = on(topic, egui::vec2(1280.0, 720.0), 1.0);
        gfxlab_tests::snapshot(&mut harness, format!("layout_{topic}_1280x720"));
    }
}

#[test]
fn every_topic_at_2x_on_a_1080p_laptop() {
    for topic in TOPICS {
        let mut harness = on(topic, egui::vec2(960.0, 540.0), 2.0);
        // The controls, where twice the pixels change the text and the
        // rows (the view is the 1× picture at twice the pixels).
        let controls = gfxlab_tests::controls_region(&harness);
        gfxlab_tests::snapshot_region(&mut harness, format!("layout_{topic}_960x540_2x"), controls);
    }
}

/// With Practice open on a 1366×768 screen the ray topic's f(t) plot is
/// small, and its legend folds into a key above it instead of covering
/// the curve: the key's entries are labels outside the plot.
#[test]
fn a_small_plot_folds_its_legend() {
    let size = egui::vec2(1366.0, 768.0);
    let state = AppState {
        topic: "ray".to_owned(),
        practice: gfxlab::state::practice::PracticeState {
            open: true,
            ..Default::default()
        },
        ..AppState::default()
    };
    let mut harness = app_builder(size).build_eframe(move |cc| {
        gfxlab_tests::name_adapter_once(cc.wgpu_render_state.as_ref());
        GfxApp::from_state(&cc.egui_ctx, cc.wgpu_render_state.clone(), state)
    });
    harness.run();
    for entry in [
        "\u{2014} f(t)",
        "\u{2014} f = 0",
        "- - t = 0 (the eye)",
        "\u{2022} roots t1, t2",
        "\u{2022} vertex \u{2212}b/2a",
    ] {
        use egui_kittest::kittest::Queryable as _;
        assert!(
            harness.query_by_label(entry).is_some(),
            "no key entry {entry:?}"
        );
    }
    gfxlab_tests::snapshot(&mut harness, "layout_ray_practice_1366x768");
    // At 1280×720 without Practice the plot keeps its legend inside.
    let mut wide = on("ray", egui::vec2(1280.0, 720.0), 1.0);
    assert!(wide.query_by_label("\u{2022} roots t1, t2").is_none());
    wide.run();
}
