//! Shared helpers for gfxlab's end-to-end and screenshot tests.
//!
//! One place owns the snapshot options so every screenshot test compares the
//! same way, and one builder starts the real eframe app on wgpu.

use egui_kittest::{Harness, SnapshotOptions};
use gfxlab::{AppState, GfxApp};

/// Size of the full-window screenshots: big enough for all three panels.
pub const WINDOW_SIZE: egui::Vec2 = egui::vec2(1100.0, 700.0);

/// Snapshot comparison used by every screenshot test.
///
/// - `threshold(0.0)`: rendering here is on Mesa's lavapipe (a CPU
///   rasteriser), which gave byte-identical images across runs, serial and
///   parallel, so no per-pixel colour tolerance is needed.
/// - `max_failed_pixels(0)`: for the same reason no pixel may differ; any
///   change to the UI or the viewport shows up and must be re-recorded on
///   purpose (`UPDATE_SNAPSHOTS=1`).
pub fn snapshot_options() -> SnapshotOptions {
    SnapshotOptions::new()
        .threshold(0.0)
        .max_failed_pixels(0)
        .output_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"))
}

/// A harness builder rendering on the adapter `gfxlab screenshot` uses
/// (`gfxlab::headless::wgpu_setup`: the software rasteriser unless
/// `GFXLAB_ADAPTER` says otherwise), so the reference images are reproduced
/// wherever lavapipe exists. The adapter is named once at the start of the
/// tests' output. Creating the render state panics when no adapter exists,
/// so a machine without one fails these tests instead of skipping them.
pub fn app_builder(size: egui::Vec2) -> egui_kittest::HarnessBuilder<GfxApp> {
    Harness::builder()
        .with_size(size)
        .with_pixels_per_point(1.0)
        .wgpu_setup(gfxlab::headless::wgpu_setup())
}

/// Names the adapter the screenshot tests render on, once per test
/// program, past the test runner's capture of output.
pub fn name_adapter_once(render_state: Option<&egui_wgpu::RenderState>) {
    static NAMED: std::sync::Once = std::sync::Once::new();
    if let Some(render_state) = render_state {
        NAMED.call_once(|| {
            use std::io::Write as _;
            let info = render_state.adapter.get_info();
            let _ = writeln!(
                std::io::stderr(),
                "screenshot tests render on: {} (choose another with {})",
                gfxlab::headless::describe(&info),
                gfxlab::headless::ADAPTER_ENV
            );
        });
    }
}

/// Start the real app (eframe creation path, wgpu renderer) from a state.
pub fn app_harness(state: AppState, size: egui::Vec2) -> Harness<'static, GfxApp> {
    app_builder(size).build_eframe(move |cc| {
        name_adapter_once(cc.wgpu_render_state.as_ref());
        GfxApp::from_state(&cc.egui_ctx, cc.wgpu_render_state.clone(), state)
    })
}

/// Path of a file in `tests/data`.
pub fn data_path(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join(name)
}

/// Steps the app while `busy` says a background build is running, then once
/// more so its result is shown. Fails after two minutes (naming `what`)
/// rather than hang.
pub fn step_while_busy(
    harness: &mut Harness<'_, GfxApp>,
    busy: impl Fn(&GfxApp) -> bool,
    what: &str,
) {
    let start = std::time::Instant::now();
    while busy(harness.state()) {
        assert!(
            start.elapsed() < std::time::Duration::from_mins(2),
            "{what} never finished building"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
        harness.step();
    }
    harness.step();
}
