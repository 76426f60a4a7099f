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
