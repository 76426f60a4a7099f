//! `gfxlab figure`: one 2D diagram of a topic (the ray's cross-section or
//! f(t) plot, the sphere's error chart, the stencil ring or the eigenvalue
//! plane) alone, as SVG (vectors, text as text) or PNG.

use std::path::{Path, PathBuf};

use super::Failure;
use super::screenshot::{
    SCENE_OPTIONS, SceneArgs, parse_scale, parse_size, parse_timeout, read_link, scene_link,
};
use crate::app::GfxApp;
use crate::headless::{self, Figure, HeadlessError};
use crate::state::AppState;

#[derive(clap::Args, Debug)]
pub struct DiagramArgs {
    /// Draw the diagram of a link's scene (`v1/…`, a whole link, or a file
    /// holding either) instead of the scene options.
    #[arg(long, value_name = "TEXT_OR_FILE", conflicts_with_all = SCENE_OPTIONS)]
    pub state: Option<String>,
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The diagram: section or plot (ray), chart (sphere), stencil or
    /// eigenvalues (subdivision).
    #[arg(long, value_name = "NAME")]
    pub diagram: String,
    /// The figure's size in points, `WIDTHxHEIGHT` (SVG user units; a PNG
    /// has --scale pixels a point).
    #[arg(long, default_value = "640x480", value_parser = parse_size)]
    pub size: [u32; 2],
    /// PNG only: pixels a point (2 or 4 for slides and print).
    #[arg(long, default_value_t = 1.0, value_parser = parse_scale)]
    pub scale: f32,
    /// Leave the panel's background out: only the diagram's own parts.
    #[arg(long)]
    pub transparent: bool,
    /// Where to write it: a name ending in .svg or .png says which.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub out: PathBuf,
    /// Wait at most this long for the scene's background work (the
    /// sphere's mesh, the subdivided surface); past it, fail (exit code 2)
    /// saying what was still running.
    #[arg(long, value_name = "SECONDS", default_value_t = 120.0, value_parser = parse_timeout)]
    pub timeout: f64,
}

/// What a figure file is, by its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
}

impl Format {
    pub fn of(path: &Path) -> Option<Self> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "svg" => Some(Self::Svg),
            "png" => Some(Self::Png),
            _ => None,
        }
    }
}

pub fn figure(args: &DiagramArgs) -> Result<(), Failure> {
    let format = Format::of(&args.out).ok_or_else(|| {
        Failure::input(format!(
            "cannot tell what to write from the name {}: end it in .svg (vectors) or .png",
            args.out.display()
        ))
    })?;
    let link = match &args.state {
        Some(text) => read_link(text)?,
        None => scene_link(&args.scene)?,
    };
    let figure = Figure {
        size: args.size,
        scale: if format == Format::Svg {
            1.0
        } else {
            args.scale
        },
        transparent: args.transparent,
    };
    let wait = std::time::Duration::from_secs_f64(args.timeout);
    let ctx = egui::Context::default();
    let failure = |e: HeadlessError| match e {
        HeadlessError::StillRunning { .. } | HeadlessError::BadSize(..) => {
            Failure::input(e.to_string())
        }
        e => Failure::other(e.to_string()),
    };
    match format {
        Format::Svg => {
            // Vectors need no GPU: the diagrams are egui's own shapes.
            let mut app = GfxApp::from_link(&ctx, None, &AppState::default(), &link);
            check_diagram(&app, &args.diagram)?;
            let output =
                headless::diagram_output(&mut app, &ctx, None, &args.diagram, figure, wait)
                    .map_err(failure)?;
            let size = egui::vec2(args.size[0] as f32, args.size[1] as f32);
            let svg = crate::svg::document(&output.shapes, size);
            crate::files::write_atomically(&args.out, svg.as_bytes())
                .map_err(|e| Failure::input(format!("could not write {}: {e}", args.out.display())))
        }
        Format::Png => {
            let render_state = headless::create_render_state().map_err(failure)?;
            let mut app = GfxApp::from_link(
                &ctx,
                Some(render_state.clone()),
                &AppState::default(),
                &link,
            );
            check_diagram(&app, &args.diagram)?;
            let image = headless::render_diagram(
                &mut app,
                &ctx,
                &render_state,
                &args.diagram,
                figure,
                wait,
            )
            .map_err(failure)?;
            super::screenshot::write_png(&image, &args.out)
        }
    }
}

/// An input error naming the diagrams there are when the topic on screen
/// has no diagram `id`.
fn check_diagram(app: &GfxApp, id: &str) -> Result<(), Failure> {
    if app.diagrams().iter().any(|d| d.id == id) {
        return Ok(());
    }
    let names = |diagrams: &[crate::topic::Diagram]| {
        diagrams.iter().map(|d| d.id).collect::<Vec<_>>().join(", ")
    };
    let others: Vec<String> = app
        .all_diagrams()
        .into_iter()
        .filter(|(_, diagrams)| !diagrams.is_empty())
        .map(|(topic, diagrams)| format!("{topic}: {}", names(diagrams)))
        .collect();
    let topic = app.topic_id();
    let has = if app.diagrams().is_empty() {
        format!("the {topic} topic has no diagrams")
    } else {
        format!(
            "the {topic} topic has no diagram called \u{201c}{id}\u{201d}; it has {}",
            names(app.diagrams())
        )
    };
    Err(Failure::input(format!(
        "{has} (diagrams by topic: {})",
        others.join("; ")
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_file_name_says_what_is_written() {
        assert_eq!(Format::of(Path::new("a/b.svg")), Some(Format::Svg));
        assert_eq!(Format::of(Path::new("B.PNG")), Some(Format::Png));
        assert_eq!(Format::of(Path::new("b.jpg")), None);
        assert_eq!(Format::of(Path::new("svg")), None);
    }
}
