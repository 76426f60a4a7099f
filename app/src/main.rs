//! `gfxlab`: opens the window, or runs a subcommand (see `gfxlab --help`).

use std::process::ExitCode;

use clap::Parser as _;
use gfxlab::cli::{Cli, run};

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
