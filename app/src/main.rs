//! `gfxlab`: opens the window, or runs a subcommand (see `gfxlab --help`);
//! in the browser, starts the app on the page.

#[cfg(not(target_arch = "wasm32"))]
use std::process::ExitCode;

#[cfg(not(target_arch = "wasm32"))]
use clap::Parser as _;
#[cfg(not(target_arch = "wasm32"))]
use gfxlab::cli::{Cli, run};

#[cfg(target_arch = "wasm32")]
fn main() {
    gfxlab::web::start();
}

/// What the maths answers for a fixed set of scenes (`gfxlab self-check`
/// on the desktop), exported for the browser test to compare.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen]
pub fn self_check() -> String {
    gfxlab::self_check::report_text()
}

#[cfg(not(target_arch = "wasm32"))]
fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(command) = cli.command {
        quiet_headless_vulkan();
        return run(command);
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("gfxlab")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([800.0, 500.0])
            .with_drag_and_drop(true),
        // Same pixels in the window as in screenshot tests and headless figures.
        dithering: false,
        persist_window: true,
        ..Default::default()
    };
    match eframe::run_native(
        "gfxlab",
        options,
        Box::new(move |cc| Ok(Box::new(gfxlab::GfxApp::new(cc, cli.state.as_deref())))),
    ) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("gfxlab: could not open the window: {error}");
            ExitCode::from(1)
        }
    }
}

/// Mesa's device-select Vulkan layer connects to a Wayland display to pick
/// the default GPU, and on a machine without one prints "error:
/// `XDG_RUNTIME_DIR` is invalid or not set" for every instance made. The
/// commands never present to a display and choose their adapter themselves
/// (`headless::wgpu_setup`), so they turn the layer off unless the user set
/// its switch.
#[cfg(not(target_arch = "wasm32"))]
fn quiet_headless_vulkan() {
    const SWITCH: &str = "NODEVICE_SELECT";
    if std::env::var_os(SWITCH).is_none() {
        // SAFETY: called at the start of `main`, before anything has started
        // another thread that could read the environment at the same time.
        #[expect(unsafe_code, reason = "set_var before any other thread exists")]
        unsafe {
            std::env::set_var(SWITCH, "1");
        }
    }
}
