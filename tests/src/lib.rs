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

/// Start the real app (eframe creation path, wgpu renderer) from a state.
///
/// `.wgpu()` makes kittest create a wgpu render state exactly as eframe does
/// and hand it to the app; creating it panics when no adapter exists, so a
/// machine without Vulkan fails these tests instead of skipping them.
pub fn app_harness(state: AppState, size: egui::Vec2) -> Harness<'static, GfxApp> {
    Harness::builder()
        .with_size(size)
        .with_pixels_per_point(1.0)
        .wgpu()
        .build_eframe(move |cc| {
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
