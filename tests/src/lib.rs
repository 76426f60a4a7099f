//! Shared helpers for gfxlab's end-to-end and screenshot tests.
//!
//! One place owns the snapshot options so every screenshot test compares the
//! same way, and one builder starts the real eframe app on wgpu.

use egui_kittest::kittest::{NodeT as _, Queryable as _};
use egui_kittest::{Harness, SnapshotOptions};
use gfxlab::{AppState, GfxApp};

/// Size of the full-window screenshots: big enough for all three panels.
pub const WINDOW_SIZE: egui::Vec2 = egui::vec2(1100.0, 700.0);

/// Size of a smaller window, so the pictures stay small: for tests pictured
/// by their view alone ([`view_region`]), a view of about 370 × 370 points,
/// and for whole-window pictures that do not need the room (the theme).
pub const SMALL_WINDOW: egui::Vec2 = egui::vec2(860.0, 640.0);

/// Snapshot comparison used by every screenshot test: exact. On the
/// reference rasteriser ([`REFERENCE_DRIVER`]'s lavapipe, byte-identical
/// across runs, serial and parallel) that is the whole test; any change to
/// the UI or the viewport shows up and must be re-recorded on purpose
/// (`UPDATE_SNAPSHOTS=1`). On another adapter [`snapshot`] measures a
/// mismatch against [`OTHER_RASTERISER`].
pub fn snapshot_options() -> SnapshotOptions {
    SnapshotOptions::new()
        .threshold(0.0)
        .max_failed_pixels(0)
        .output_path(snapshot_dir())
}

/// Where the recorded pictures are: `tests/snapshots/`.
pub fn snapshot_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("snapshots")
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

/// The rasteriser the reference pictures are recorded on: Mesa's lavapipe
/// of Debian 12 (its adapter's `driver_info` starts with this).
pub const REFERENCE_DRIVER: &str = "Mesa 22.3.6";

/// How far a frame may be from its recorded picture (tests/README.md has
/// the measurements behind it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tolerance {
    /// On the reference rasteriser: not one pixel may differ.
    Exact,
    /// On any other adapter: each channel of each pixel within `levels`
    /// (of 255) of the recorded one, and at most `per_million` of the
    /// pixels different at all. A moved line, a changed label or a colour
    /// changed by more than `levels` still fails.
    Rasteriser { levels: u8, per_million: u64 },
}

/// The tolerance on an adapter other than the reference one. Mesa 25.0.7's
/// lavapipe (Debian 13) differed from the reference in 43 of 113 pictures,
/// by at most 2 levels, in at most 192 pixels of 700,000 (274 a million).
pub const OTHER_RASTERISER: Tolerance = Tolerance::Rasteriser {
    levels: 2,
    per_million: 1_000,
};

impl Tolerance {
    /// The tolerance for frames drawn on the adapter `info` describes.
    pub fn for_adapter(info: &egui_wgpu::wgpu::AdapterInfo) -> Tolerance {
        if info.device_type == egui_wgpu::wgpu::DeviceType::Cpu
            && info.driver_info.starts_with(REFERENCE_DRIVER)
        {
            Tolerance::Exact
        } else {
            OTHER_RASTERISER
        }
    }
}

/// How a frame differs from its recorded picture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Difference {
    /// Pixels with any channel different.
    pub pixels: u64,
    /// Of those, pixels with a channel more than the tolerance's levels off
    /// (all of them under [`Tolerance::Exact`]).
    pub beyond: u64,
    /// The largest difference of any channel, in levels of 255.
    pub largest: u8,
    /// Pixels in the picture.
    pub of: u64,
}

/// Compares `frame` with `recorded` under `tolerance`: `Ok` when it is
/// within, else how it differs. Pictures of different sizes differ in
/// every pixel.
pub fn compare(
    recorded: &image::RgbaImage,
    frame: &image::RgbaImage,
    tolerance: Tolerance,
) -> Result<(), Difference> {
    let of = u64::from(recorded.width()) * u64::from(recorded.height());
    if recorded.dimensions() != frame.dimensions() {
        return Err(Difference {
            pixels: of,
            beyond: of,
            largest: u8::MAX,
            of,
        });
    }
    let levels = match tolerance {
        Tolerance::Exact => 0,
        Tolerance::Rasteriser { levels, .. } => levels,
    };
    let mut difference = Difference {
        pixels: 0,
        beyond: 0,
        largest: 0,
        of,
    };
    for (a, b) in recorded.pixels().zip(frame.pixels()) {
        let largest =
            a.0.iter()
                .zip(b.0)
                .map(|(x, y)| x.abs_diff(y))
                .max()
                .unwrap_or(0);
        if largest > 0 {
            difference.pixels += 1;
            difference.largest = difference.largest.max(largest);
            if largest > levels {
                difference.beyond += 1;
            }
        }
    }
    let allowed = match tolerance {
        Tolerance::Exact => 0,
        Tolerance::Rasteriser { per_million, .. } => of * per_million / 1_000_000,
    };
    if difference.beyond == 0 && difference.pixels <= allowed {
        Ok(())
    } else {
        Err(difference)
    }
}

/// The adapter the screenshot tests of this program render on, in words,
/// and the tolerance its frames are compared with.
static ADAPTER: std::sync::OnceLock<(String, Tolerance)> = std::sync::OnceLock::new();

/// Names the adapter the screenshot tests render on, once per test
/// program, past the test runner's capture of output.
pub fn name_adapter_once(render_state: Option<&egui_wgpu::RenderState>) {
    if let Some(render_state) = render_state {
        ADAPTER.get_or_init(|| {
            use std::io::Write as _;
            let info = render_state.adapter.get_info();
            let named = gfxlab::headless::describe(&info);
            let tolerance = Tolerance::for_adapter(&info);
            let compared = match tolerance {
                Tolerance::Exact => "the reference rasteriser: compared exactly".to_owned(),
                Tolerance::Rasteriser {
                    levels,
                    per_million,
                } => format!(
                    "not the reference rasteriser (lavapipe of {REFERENCE_DRIVER}): \
                     pixels may differ by {levels} levels, {per_million} in a million"
                ),
            };
            let _ = writeln!(
                std::io::stderr(),
                "screenshot tests render on: {named} {} (choose another with {}); {compared}",
                info.driver_info,
                gfxlab::headless::ADAPTER_ENV
            );
            (named, tolerance)
        });
    }
}

/// Compares the harness's frame with `tests/snapshots/NAME.png` (see
/// [`snapshot_options`]). A mismatch fails at once and says plainly where
/// it was rendered, how many pixels differ and where the diff image is, so
/// a contributor can tell a rasteriser's difference from a regression.
///
/// On an adapter other than the reference rasteriser a frame within
/// [`OTHER_RASTERISER`] of its picture passes, and is not written even when
/// recording, so the pictures stay the reference rasteriser's. A picture
/// written anew (`UPDATE_SNAPSHOTS=1`, or a first recording) is recompressed
/// losslessly with [`optimise_png`].
#[track_caller]
pub fn snapshot<S>(harness: &mut Harness<'_, S>, name: impl Into<String>) {
    let name = name.into();
    let frame = render(harness, &name);
    compare_with_recorded(&name, &frame);
}

/// [`snapshot`] of the part `region` of the frame (in points, clipped to
/// the window): for a test about one part of the window (a panel, the
/// view), so the recorded picture holds only what the test is about.
#[track_caller]
pub fn snapshot_region<S>(
    harness: &mut Harness<'_, S>,
    name: impl Into<String>,
    region: egui::Rect,
) {
    snapshot_regions(harness, name, &[region]);
}

/// [`snapshot`] of the parts `regions` of the frame (in points, each
/// clipped to the window), one under the other from the left edge on the
/// window's background colour of the first: for a test about parts that
/// are not side by side (a bar across the top and the view under it).
#[track_caller]
pub fn snapshot_regions<S>(
    harness: &mut Harness<'_, S>,
    name: impl Into<String>,
    regions: &[egui::Rect],
) {
    let name = name.into();
    let frame = render(harness, &name);
    let scale = harness.ctx.pixels_per_point();
    let parts: Vec<image::RgbaImage> = regions
        .iter()
        .map(|&region| crop(&frame, region, scale, &name))
        .collect();
    let width = parts.iter().map(image::RgbaImage::width).max().unwrap_or(0);
    let height = parts.iter().map(image::RgbaImage::height).sum();
    assert!(width > 0, "snapshot {name}: no region to picture");
    let background = *frame.get_pixel(0, frame.height() - 1);
    let mut picture = image::RgbaImage::from_pixel(width, height, background);
    let mut top = 0;
    for part in &parts {
        image::imageops::replace(&mut picture, part, 0, i64::from(top));
        top += part.height();
    }
    compare_with_recorded(&name, &picture);
}

/// The pixels of `region` (points, `scale` pixels a point) in `frame`.
#[track_caller]
fn crop(frame: &image::RgbaImage, region: egui::Rect, scale: f32, name: &str) -> image::RgbaImage {
    let window = egui::Rect::from_min_size(
        egui::Pos2::ZERO,
        egui::vec2(frame.width() as f32, frame.height() as f32),
    );
    let pixels = egui::Rect::from_min_max(
        (region.min.to_vec2() * scale).round().to_pos2(),
        (region.max.to_vec2() * scale).round().to_pos2(),
    )
    .intersect(window);
    assert!(
        pixels.is_positive(),
        "snapshot {name}: the region {region:?} is outside the {window:?} pixels of the window"
    );
    // Whole pixels within the frame: the casts are exact.
    image::imageops::crop_imm(
        frame,
        pixels.min.x as u32,
        pixels.min.y as u32,
        pixels.width() as u32,
        pixels.height() as u32,
    )
    .to_image()
}

/// The topic's central area in the last frame: its view bar, its view and
/// whatever sits under the view (the sphere's comparison, the stencil
/// editor), without the side panels.
pub fn central_region(harness: &Harness<'_, GfxApp>) -> egui::Rect {
    harness.state().view_rect()
}

/// The view bar and the 3D view (both, side by side, when comparing): the
/// central area down to the 3D view's bottom edge.
#[track_caller]
pub fn view_region(harness: &mut Harness<'_, GfxApp>) -> egui::Rect {
    let central = central_region(harness);
    let view = viewport_rect(harness);
    egui::Rect::from_min_max(central.min, egui::pos2(central.max.x, view.max.y))
}

/// The central area under the 3D view: the stencil editor, or the sphere's
/// comparison of every method.
#[track_caller]
pub fn under_view_region(harness: &mut Harness<'_, GfxApp>) -> egui::Rect {
    let central = central_region(harness);
    let view = viewport_rect(harness);
    egui::Rect::from_min_max(egui::pos2(central.min.x, view.max.y), central.max)
}

/// The central area and the practice panel beside it: the question, the
/// grading and what the view draws of the student's answer.
#[track_caller]
pub fn practice_region(harness: &Harness<'_, GfxApp>) -> egui::Rect {
    let practice = harness
        .state()
        .practice_rect()
        .expect("the practice panel is open");
    central_region(harness).union(practice)
}

/// The controls panel: right of the central area, to the window's edge
/// (with the practice panel closed).
pub fn controls_region(harness: &Harness<'_, GfxApp>) -> egui::Rect {
    let central = central_region(harness);
    egui::Rect::from_min_max(
        egui::pos2(central.max.x, central.min.y),
        harness.ctx.content_rect().max,
    )
}

/// The walkthrough bar: the step's title, text and working.
#[track_caller]
pub fn walkthrough_bar_region(harness: &Harness<'_, GfxApp>) -> egui::Rect {
    harness
        .state()
        .walkthrough_bar_rect()
        .expect("a walkthrough is on")
}

#[track_caller]
fn viewport_rect(harness: &mut Harness<'_, GfxApp>) -> egui::Rect {
    let ctx = harness.ctx.clone();
    harness
        .state_mut()
        .viewport_rect(&ctx)
        .expect("the topic drew its 3D view in the last frame")
}

#[track_caller]
fn render<S>(harness: &mut Harness<'_, S>, name: &str) -> image::RgbaImage {
    harness
        .render()
        .unwrap_or_else(|error| panic!("snapshot {name}: the frame could not be rendered: {error}"))
}

/// The comparison of [`snapshot`] and [`snapshot_region`].
#[track_caller]
fn compare_with_recorded(name: &str, frame: &image::RgbaImage) {
    let path = snapshot_dir().join(format!("{name}.png"));
    let (adapter, tolerance) = ADAPTER
        .get()
        .cloned()
        .unwrap_or_else(|| ("an adapter not named".to_owned(), Tolerance::Exact));
    // Off the reference rasteriser a frame within the tolerance passes and,
    // when recording, is not written: the references stay the reference
    // rasteriser's.
    let recorded = image::open(&path).ok().map(|image| image.to_rgba8());
    let measured = recorded
        .as_ref()
        .map(|recorded| compare(recorded, frame, tolerance));
    if tolerance != Tolerance::Exact && measured == Some(Ok(())) {
        return;
    }
    let modified = |path: &std::path::Path| std::fs::metadata(path).and_then(|m| m.modified()).ok();
    let before = modified(&path);
    let result = egui_kittest::try_image_snapshot_options(frame, name, &snapshot_options());
    if result.is_ok() && modified(&path) != before {
        optimise_png(&path);
    }
    let Err(error) = result else { return };
    let how = match measured {
        Some(Err(d)) => format!(
            " {} of {} pixels differ, {} by more than the tolerance, by up to {} levels.",
            d.pixels, d.of, d.beyond, d.largest
        ),
        _ => String::new(),
    };
    let hint = if tolerance == Tolerance::Exact {
        "The reference images are recorded on this rasteriser, so this is a change \
         to the picture: look at the diff image, and if the change is intended \
         re-record with UPDATE_SNAPSHOTS=1."
    } else {
        "The reference images are recorded on Mesa's lavapipe of Debian 12; this \
         adapter differs from it beyond what another lavapipe was measured to, so \
         the difference may be its rasterisation and not your change. Install \
         lavapipe (mesa-vulkan-drivers) and run with GFXLAB_ADAPTER=cpu to tell \
         the two apart."
    };
    panic!(
        "snapshot {name} differs, rendered on {adapter}: {error}{how}\n\
         The diff image is tests/snapshots/{name}.diff.png. {hint}"
    );
}

/// Recompresses the PNG at `path` in place, losslessly (oxipng: the same
/// pixels in about half the bytes of the image crate's files; the snapshot
/// comparison decodes both alike). Fails the test if the file cannot be
/// read or written.
#[track_caller]
pub fn optimise_png(path: &std::path::Path) {
    let options = oxipng::Options::from_preset(4);
    let out = oxipng::OutFile::from_path(path.to_path_buf());
    if let Err(error) = oxipng::optimize(&oxipng::InFile::Path(path.to_path_buf()), &out, &options)
    {
        panic!("could not recompress {}: {error}", path.display());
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

/// Types `path` over the suggested name in the in-app save dialog once it
/// is up (frames are stepped, not run: a save's spinner keeps them coming),
/// and waits for the save's notice, which it returns; fails on a notice
/// that says the file could not be written.
pub fn save_in_app_dialog(harness: &mut Harness<'_, GfxApp>, path: &std::path::Path) -> String {
    for _ in 0..100 {
        harness.step();
        if harness.query_by_label("File name").is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let name_field = harness
        .get_all_by_role(egui::accesskit::Role::TextInput)
        .last()
        .expect("the file name field");
    name_field.click();
    harness.run_steps(3);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    harness.run_steps(3);
    let name_field = harness
        .get_all_by_role(egui::accesskit::Role::TextInput)
        .last()
        .expect("still there");
    name_field.type_text(path.to_str().expect("a UTF-8 path"));
    harness.run_steps(3);
    harness.key_press(egui::Key::Enter);
    let start = std::time::Instant::now();
    loop {
        harness.step();
        if let Some(node) = harness.query_by_label_contains("Saved ") {
            return node
                .accesskit_node()
                .label()
                .or_else(|| node.value())
                .unwrap_or_else(|| format!("{node:?}"));
        }
        if let Some(node) = harness.query_by_label_contains("could not") {
            panic!("the export failed: {:?}", node.accesskit_node().label());
        }
        assert!(
            start.elapsed() < std::time::Duration::from_mins(2),
            "the figure was never written"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}
