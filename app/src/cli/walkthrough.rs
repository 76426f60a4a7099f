//! `gfxlab walkthrough`: a walkthrough as a handout, one PNG per step and
//! an index.md with each step's title, text and formula beside its picture.

use std::fmt::Write as _;
use std::path::PathBuf;

use super::Failure;
use super::screenshot::{parse_part, parse_size, parse_timeout, write_png};
use crate::app::GfxApp;
use crate::theme::ThemeChoice;
use crate::walkthrough::Part;

#[derive(clap::Args, Debug)]
pub struct WalkthroughArgs {
    /// The part of the exam: a (ray–sphere), b (tessellation) or c (subdivision).
    #[arg(long, value_name = "PART", value_parser = parse_part)]
    pub part: Part,
    /// The folder to write into (made if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Pixels a point, the view alone, a transparent background: as
    /// `gfxlab screenshot`.
    #[command(flatten)]
    pub figure: super::screenshot::FigureArgs,
    /// Light or dark look.
    #[arg(long, value_parser = super::choice::<ThemeChoice>(), default_value = "dark")]
    pub theme: ThemeChoice,
    /// Window size in pixels, `WIDTHxHEIGHT`, as `gfxlab screenshot`.
    #[arg(long, default_value = "1280x800", value_parser = parse_size)]
    pub size: [u32; 2],
    /// Wait at most this long for each step's background work.
    #[arg(long, value_name = "SECONDS", default_value_t = 120.0, value_parser = parse_timeout)]
    pub timeout: f64,
}

/// The file name of step `n` (from 1)'s picture.
pub fn picture_name(n: usize) -> String {
    format!("step-{n:02}.png")
}

pub fn walkthrough(args: &WalkthroughArgs) -> Result<(), Failure> {
    let walkthrough = args
        .part
        .walkthrough()
        .map_err(|e| Failure::other(format!("the walkthrough could not be read: {e}")))?;
    std::fs::create_dir_all(&args.out).map_err(|e| {
        Failure::input(format!(
            "could not make the folder {}: {e}",
            args.out.display()
        ))
    })?;
    let mut index = format!(
        "# Walkthrough ({}): {}\n\nThe exam's model answer, step by step, as gfxlab shows it.\n",
        args.part.id(),
        walkthrough.title
    );
    for (i, step) in walkthrough.steps.iter().enumerate() {
        let n = i + 1;
        let image = render_step(
            args.part,
            n,
            args.theme,
            args.figure.figure(args.size),
            args.timeout,
            args.figure.view_only,
        )?;
        let name = picture_name(n);
        write_png(&image, &args.out.join(&name))?;
        let _ = write!(
            index,
            "\n## {n}. {}\n\n![Step {n}: {}]({name})\n\n{}\n",
            step.title, step.title, step.text
        );
        let lines = step.formula_lines(&step.link.state);
        if !lines.is_empty() {
            let _ = write!(index, "\n```text\n{}\n```\n", lines.join("\n"));
        }
    }
    let path = args.out.join("index.md");
    crate::files::write_atomically(&path, index.as_bytes())
        .map_err(|e| Failure::input(format!("could not write {}: {e}", path.display())))
}

/// Step `n` (from 1) of `part`'s walkthrough as `figure`: the whole
/// window, or with `view_only` the topic's view alone.
pub(super) fn render_step(
    part: Part,
    n: usize,
    theme: ThemeChoice,
    figure: crate::headless::Figure,
    timeout: f64,
    view_only: bool,
) -> Result<image::RgbaImage, Failure> {
    let step = n
        .checked_sub(1)
        .ok_or_else(|| Failure::input("steps are counted from 1"))?;
    // Checked before a graphics adapter is opened, so a bad step is an
    // input error whatever the machine.
    let walkthrough = part.walkthrough().map_err(Failure::other)?;
    if step >= walkthrough.steps.len() {
        return Err(Failure::input(format!(
            "walkthrough ({}) has steps 1 to {}, not {n}",
            part.id(),
            walkthrough.steps.len()
        )));
    }
    let mut built = Ok(());
    let image = crate::headless::render_app_figure(
        |ctx, render_state| {
            let mut app = GfxApp::at_walkthrough_step(ctx, Some(render_state.clone()), part, step)
                .unwrap_or_else(|e| {
                    built = Err(e);
                    GfxApp::from_state(ctx, Some(render_state), crate::state::AppState::default())
                });
            app.set_theme(ctx, theme);
            app
        },
        figure,
        view_only,
        std::time::Duration::from_secs_f64(timeout),
    )
    .map_err(|e| match e {
        crate::headless::HeadlessError::StillRunning { .. }
        | crate::headless::HeadlessError::BadSize(..) => Failure::input(e.to_string()),
        e => Failure::other(e.to_string()),
    })?;
    built.map_err(Failure::input)?;
    Ok(image)
}
