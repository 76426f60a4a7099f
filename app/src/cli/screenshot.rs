//! `gfxlab screenshot`: one full frame of the app, any topic, to a PNG; and
//! `gfxlab state`: the link to the same scene. Both read a scene from the
//! same options ([`SceneArgs`]), so a link and a figure are one thing.

use std::path::PathBuf;

use super::{Failure, RaySceneArgs, SphereSpecArgs, SubdivisionViewArgs, Toggle, choice};
use super::{ray_state, sphere_state};
use crate::app::GfxApp;
use crate::files;
use crate::meshes::MeshSource;
use crate::state::AppState;
use crate::state::link::{self, Link};
use crate::state::viewer::{self, ViewerOptions, ViewerState};
use crate::theme::ThemeChoice;
use crate::viewport::{OrbitCamera, Shading};

/// A scene: the topic and its options, as `screenshot` and `state` take them.
#[derive(clap::Args, Debug)]
pub struct SceneArgs {
    /// Topic to show: viewer, ray, sphere or subdivision.
    #[arg(long, default_value = "viewer")]
    pub topic: String,
    /// Light or dark look.
    #[arg(long, value_parser = choice::<ThemeChoice>(), default_value = "dark")]
    pub theme: ThemeChoice,
    /// Mesh file to open (glTF, GLB or OBJ) in the viewer or subdivision topic.
    #[arg(long, value_name = "FILE", conflicts_with = "asset")]
    pub open: Option<PathBuf>,
    /// Built-in mesh to show (e.g. cube, torus, grid).
    #[arg(long, value_name = "ID")]
    pub asset: Option<String>,
    /// Viewer: surface shading.
    #[arg(long, value_parser = choice::<Shading>(), default_value = "smooth")]
    pub shading: Shading,
    /// Viewer: wireframe overlay.
    #[arg(long, value_enum, default_value = "on")]
    pub wireframe: Toggle,
    /// Viewer: draw the vertices as points.
    #[arg(long)]
    pub points: bool,
    /// Viewer: draw face normals.
    #[arg(long)]
    pub normals: bool,
    /// Viewer: ground grid.
    #[arg(long, value_enum, default_value = "on")]
    pub grid: Toggle,
    /// Camera rotation about the vertical axis, degrees.
    #[arg(long, allow_negative_numbers = true)]
    pub yaw: Option<f32>,
    /// Camera elevation, degrees (−89 … 89).
    #[arg(long, allow_negative_numbers = true)]
    pub pitch: Option<f32>,
    /// Ray topic: the scene (same options as `gfxlab ray`).
    #[command(flatten)]
    pub ray: RaySceneArgs,
    /// Sphere topic: the tessellation (same options as `gfxlab sphere`).
    #[command(flatten)]
    pub sphere: SphereSpecArgs,
    /// Subdivision topic: mesh from --asset or --open, and these options.
    #[command(flatten)]
    pub subdivision: SubdivisionViewArgs,
}

/// Every option of [`SceneArgs`], which a link (`--state`) replaces: the
/// groups of the flattened option sets, and the options of the two sets
/// that flatten others into themselves.
pub(super) const SCENE_OPTIONS: &[&str] = &[
    "RaySceneArgs",
    "SphereSpecArgs",
    "SchemeArgs",
    "topic",
    "theme",
    "open",
    "asset",
    "shading",
    "wireframe",
    "points",
    "normals",
    "grid",
    "yaw",
    "pitch",
    "levels",
    "view",
    "compare",
    "net",
    "stencil",
    "stencil_part",
    "spectrum",
    "tune",
];

#[derive(clap::Args, Debug)]
pub struct ScreenshotArgs {
    /// Render the scene of a link (`v1/…`, a whole link, or a file holding
    /// either) instead of the scene options.
    #[arg(long, value_name = "TEXT_OR_FILE", conflicts_with_all = SCENE_OPTIONS)]
    pub state: Option<String>,
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Render a step of a walkthrough (a, b or c; with --step) instead of
    /// the scene options: its scene, bar and highlight.
    #[arg(long, value_name = "PART", value_parser = parse_part, requires = "step", conflicts_with = "state")]
    pub walkthrough: Option<crate::walkthrough::Part>,
    /// The walkthrough's step, from 1.
    #[arg(long, value_name = "N", requires = "walkthrough")]
    pub step: Option<usize>,
    /// Window size, `WIDTHxHEIGHT` (pixels at --scale 1).
    #[arg(long, default_value = "1280x800", value_parser = parse_size)]
    pub size: [u32; 2],
    #[command(flatten)]
    pub figure: FigureArgs,
    /// Where to write the PNG.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Wait at most this long for the scene's background builds and
    /// measurements before rendering; past it, fail (exit code 2) saying
    /// what was still running.
    #[arg(long, value_name = "SECONDS", default_value_t = 120.0, value_parser = parse_timeout)]
    pub timeout: f64,
}

pub(super) fn parse_timeout(text: &str) -> Result<f64, String> {
    let seconds: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("\u{201c}{text}\u{201d} is not a number of seconds"))?;
    if !(seconds.is_finite() && (0.0..=86_400.0).contains(&seconds)) {
        return Err(format!(
            "the timeout must be 0 to 86400 seconds, not {seconds}"
        ));
    }
    Ok(seconds)
}

/// How a figure is drawn, for slides and print.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct FigureArgs {
    /// Pixels a point: 2 or 4 for slides and print (the layout stays that
    /// of --size; the picture is this many times larger).
    #[arg(long, default_value_t = 1.0, value_parser = parse_scale)]
    pub scale: f32,
    /// Leave the 3D view's background transparent.
    #[arg(long)]
    pub transparent: bool,
    /// The topic's view alone, not the whole window.
    #[arg(long)]
    pub view_only: bool,
}

impl FigureArgs {
    pub(super) fn figure(self, size: [u32; 2]) -> crate::headless::Figure {
        crate::headless::Figure {
            size,
            scale: self.scale,
            transparent: self.transparent,
        }
    }
}

pub(super) fn parse_scale(text: &str) -> Result<f32, String> {
    let scale: f32 = text
        .trim()
        .parse()
        .map_err(|_| format!("\u{201c}{text}\u{201d} is not a number"))?;
    if !(scale.is_finite() && (0.5..=4.0).contains(&scale)) {
        return Err(format!("the scale must be 0.5 to 4, not {scale}"));
    }
    Ok(scale)
}

#[derive(clap::Args, Debug)]
pub struct StateArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
}

pub(super) fn parse_size(text: &str) -> Result<[u32; 2], String> {
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(|| {
        format!("expected WIDTHxHEIGHT, such as 1280x800, not \u{201c}{text}\u{201d}")
    })?;
    let w: u32 = w
        .trim()
        .parse()
        .map_err(|_| format!("\u{201c}{w}\u{201d} is not a whole number of pixels"))?;
    let h: u32 = h
        .trim()
        .parse()
        .map_err(|_| format!("\u{201c}{h}\u{201d} is not a whole number of pixels"))?;
    if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
        return Err(format!(
            "each side must be between 16 and 8192 pixels, not {w}x{h}"
        ));
    }
    Ok([w, h])
}

/// The app state the scene options describe (the camera as the topic frames it).
pub fn screenshot_state(args: &SceneArgs) -> Result<AppState, Failure> {
    let topics = link::topic_ids();
    if !topics.contains(&args.topic) {
        return Err(Failure::input(format!(
            "there is no topic called \u{201c}{}\u{201d}; choose one of: {}",
            args.topic,
            topics.join(", ")
        )));
    }
    let source = if let Some(path) = &args.open {
        // Check the file now so a bad one is an input error with exit code 2.
        let imported =
            gfxlab_core::load_mesh_file_noting(path).map_err(|e| Failure::input(e.to_string()))?;
        if let Some(note) = imported.skipped_note(&path.display().to_string()) {
            eprintln!("note: {note}");
        }
        MeshSource::File(path.clone())
    } else if let Some(id) = &args.asset {
        if gfxlab_core::assets::asset(id).is_none() {
            let ids: Vec<&str> = gfxlab_core::assets::ASSETS.iter().map(|a| a.id).collect();
            return Err(Failure::input(format!(
                "there is no built-in mesh called \u{201c}{id}\u{201d}; choose one of: {}",
                ids.join(", ")
            )));
        }
        MeshSource::Asset(id.clone())
    } else {
        MeshSource::Asset(viewer::DEFAULT_ASSET.to_owned())
    };
    let ray = ray_state(&args.ray, false)?;
    let sphere = sphere_state(&args.sphere)?;
    let subdivision = super::subdivide::subdivision_state(args)?;
    Ok(AppState {
        ray,
        sphere,
        subdivision,
        theme: args.theme,
        topic: args.topic.clone(),
        viewer: ViewerState {
            source,
            options: ViewerOptions {
                shading: args.shading,
                wireframe: args.wireframe.is_on(),
                vertex_points: args.points,
                face_normals: args.normals,
                ground_grid: args.grid.is_on(),
            },
            camera: None,
        },
        practice: crate::state::practice::PracticeState::default(),
        walkthrough: crate::state::walkthrough::WalkthroughState::default(),
        display: crate::state::display::DisplayState::default(),
    })
}

/// The link to the scene the options describe: `--yaw` and `--pitch` set
/// the camera's angles, and the scene is framed in view when it opens.
pub fn scene_link(args: &SceneArgs) -> Result<Link, Failure> {
    let mut state = screenshot_state(args)?;
    let frame = args.yaw.is_some() || args.pitch.is_some();
    if frame && let Some(camera) = state.camera_mut(&args.topic) {
        let mut angles = OrbitCamera::default();
        if let Some(yaw) = args.yaw {
            angles.yaw = yaw.to_radians();
        }
        if let Some(pitch) = args.pitch {
            angles.pitch = pitch.to_radians();
        }
        *camera = Some(angles.sanitized());
    }
    Ok(Link { state, frame })
}

/// The link in `text`: a fragment, a whole link, or a file holding either.
pub fn read_link(text: &str) -> Result<Link, Failure> {
    let text = files::read_link_text(text).map_err(Failure::input)?;
    Link::parse(&text).map_err(|e| Failure::input(format!("cannot open the link: {e}")))
}

pub fn screenshot(args: &ScreenshotArgs) -> Result<(), Failure> {
    if let (Some(part), Some(step)) = (args.walkthrough, args.step) {
        let image = super::walkthrough::render_step(
            part,
            step,
            args.scene.theme,
            args.figure.figure(args.size),
            args.timeout,
            args.figure.view_only,
        )?;
        return write_png(&image, &args.out);
    }
    let link = match &args.state {
        Some(text) => read_link(text)?,
        None => scene_link(&args.scene)?,
    };
    let image = crate::headless::render_app_figure(
        |ctx, render_state| GfxApp::from_link(ctx, Some(render_state), &AppState::default(), &link),
        args.figure.figure(args.size),
        args.figure.view_only,
        std::time::Duration::from_secs_f64(args.timeout),
    )
    .map_err(|e| match e {
        crate::headless::HeadlessError::StillRunning { .. } => Failure::input(e.to_string()),
        e => Failure::other(e.to_string()),
    })?;
    write_png(&image, &args.out)
}

/// Writes `image` to `path` as a PNG (atomically: all or nothing).
pub(super) fn write_png(image: &image::RgbaImage, path: &std::path::Path) -> Result<(), Failure> {
    let png = crate::headless::encode_png(image).map_err(Failure::other)?;
    files::write_atomically(path, &png)
        .map_err(|e| Failure::input(format!("could not write {}: {e}", path.display())))
}

/// `a`, `b` or `c`.
pub(super) fn parse_part(text: &str) -> Result<crate::walkthrough::Part, String> {
    crate::walkthrough::Part::from_id(text.trim()).ok_or_else(|| {
        format!("there is no part \u{201c}{text}\u{201d} of the exam; choose a, b or c")
    })
}

/// `gfxlab state`: print the fragment of the link to the scene the options describe.
pub fn state(args: &StateArgs) -> Result<(), Failure> {
    println!("{}", scene_link(&args.scene)?.fragment());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_scene_option_conflicts_with_a_link() {
        use clap::CommandFactory as _;
        let mut cli = crate::cli::Cli::command();
        cli.build();
        let scene: Vec<String> = cli
            .find_subcommand("state")
            .expect("the state command")
            .get_arguments()
            .filter(|a| a.get_id() != "help")
            .map(|a| a.get_id().to_string())
            .collect();
        assert!(scene.len() > 30, "{scene:?}");
        for command in ["screenshot", "figure"] {
            let command = cli
                .find_subcommand(command)
                .expect("a command that renders a scene");
            let state = command
                .get_arguments()
                .find(|a| a.get_id() == "state")
                .expect("its --state");
            let conflicts: Vec<String> = command
                .get_arg_conflicts_with(state)
                .iter()
                .map(|a| a.get_id().to_string())
                .collect();
            for id in &scene {
                assert!(
                    conflicts.contains(id),
                    "{}: --{id} does not conflict with --state",
                    command.get_name()
                );
            }
        }
    }

    #[test]
    fn sizes_parse_and_refuse_nonsense() {
        assert_eq!(parse_size("1280x800"), Ok([1280, 800]));
        assert_eq!(parse_size("64X48"), Ok([64, 48]));
        assert!(parse_size("0x10").is_err());
        assert!(parse_size("100000x10").is_err());
        assert!(parse_size("big").is_err());
        assert!(parse_size("-5x10").is_err());
    }
}
