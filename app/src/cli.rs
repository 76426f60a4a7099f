//! The command line: `gfxlab` alone opens the window; subcommands work
//! without one. Exit codes: 0 success, 2 bad arguments or bad input files,
//! 1 anything else (e.g. no graphics adapter for a screenshot).

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

use crate::app::{AppState, GfxApp, ThemeChoice};
use crate::topics::viewer::{MeshSource, ViewerOptions, ViewerState};
use crate::viewport::{OrbitCamera, Shading};

#[derive(Parser, Debug)]
#[command(
    name = "gfxlab",
    version,
    about = "Explore advanced computer-graphics exam material interactively."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render one full frame of the app (viewport included) to a PNG, with no window or display.
    Screenshot(ScreenshotArgs),
    /// Print the statistics of a glTF, GLB or OBJ mesh.
    Info(InfoArgs),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ThemeArg {
    Dark,
    Light,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ShadingArg {
    Flat,
    Smooth,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Toggle {
    On,
    Off,
}

impl Toggle {
    fn is_on(self) -> bool {
        self == Self::On
    }
}

#[derive(clap::Args, Debug)]
pub struct ScreenshotArgs {
    /// Topic to show.
    #[arg(long, default_value = "viewer")]
    pub topic: String,
    /// Image size in pixels, `WIDTHxHEIGHT`.
    #[arg(long, default_value = "1280x800", value_parser = parse_size)]
    pub size: [u32; 2],
    #[arg(long, value_enum, default_value = "dark")]
    pub theme: ThemeArg,
    /// Mesh file to open (glTF, GLB or OBJ).
    #[arg(long, value_name = "FILE", conflicts_with = "asset")]
    pub open: Option<PathBuf>,
    /// Built-in mesh to show (e.g. cube, torus, grid).
    #[arg(long, value_name = "ID")]
    pub asset: Option<String>,
    /// Viewer: surface shading.
    #[arg(long, value_enum, default_value = "smooth")]
    pub shading: ShadingArg,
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
    /// Where to write the PNG.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct InfoArgs {
    /// The mesh file.
    pub file: PathBuf,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

fn parse_size(text: &str) -> Result<[u32; 2], String> {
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

/// A failure with its exit code and message.
pub struct Failure {
    pub code: u8,
    pub message: String,
}

impl Failure {
    fn input(message: impl Into<String>) -> Self {
        Self {
            code: 2,
            message: message.into(),
        }
    }

    fn other(message: impl Into<String>) -> Self {
        Self {
            code: 1,
            message: message.into(),
        }
    }
}

/// Run a subcommand; print errors on stderr and return the exit code.
pub fn run(command: Command) -> ExitCode {
    let result = match command {
        Command::Screenshot(args) => screenshot(&args),
        Command::Info(args) => info(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("gfxlab: {}", failure.message);
            ExitCode::from(failure.code)
        }
    }
}

/// The app state a screenshot starts from.
pub fn screenshot_state(args: &ScreenshotArgs) -> Result<AppState, Failure> {
    if !crate::app::TOPIC_IDS.contains(&args.topic.as_str()) {
        return Err(Failure::input(format!(
            "there is no topic called \u{201c}{}\u{201d}; choose one of: {}",
            args.topic,
            crate::app::TOPIC_IDS.join(", ")
        )));
    }
    let source = if let Some(path) = &args.open {
        // Check the file now so a bad one is an input error with exit code 2.
        gfxlab_core::load_mesh_file(path).map_err(|e| Failure::input(e.to_string()))?;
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
        MeshSource::Asset(crate::topics::viewer::DEFAULT_ASSET.to_owned())
    };
    let mut camera = None;
    if args.yaw.is_some() || args.pitch.is_some() {
        let mut c = OrbitCamera::default();
        if let Some(yaw) = args.yaw {
            c.yaw = yaw.to_radians();
        }
        if let Some(pitch) = args.pitch {
            c.pitch = pitch.to_radians();
        }
        camera = Some(c.sanitized());
    }
    Ok(AppState {
        theme: match args.theme {
            ThemeArg::Dark => ThemeChoice::Dark,
            ThemeArg::Light => ThemeChoice::Light,
        },
        topic: args.topic.clone(),
        viewer: ViewerState {
            source,
            options: ViewerOptions {
                shading: match args.shading {
                    ShadingArg::Flat => Shading::Flat,
                    ShadingArg::Smooth => Shading::Smooth,
                },
                wireframe: args.wireframe.is_on(),
                vertex_points: args.points,
                face_normals: args.normals,
                ground_grid: args.grid.is_on(),
            },
            camera,
        },
    })
}

fn screenshot(args: &ScreenshotArgs) -> Result<(), Failure> {
    let state = screenshot_state(args)?;
    let frame_camera = state.viewer.camera;
    let image = crate::headless::render_app_once(
        |ctx, render_state| {
            let mut app = GfxApp::from_state(ctx, Some(render_state), state);
            if let Some(camera) = frame_camera {
                // Keep the chosen angles but fit the mesh in view.
                let bounds = app.viewer().stats().bounding_box;
                let viewport = &mut app.viewer_mut().viewport;
                viewport.camera = camera;
                viewport.camera.frame(&bounds);
            }
            app
        },
        args.size,
    )
    .map_err(|e| Failure::other(e.to_string()))?;
    let mut png = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|e| Failure::other(format!("could not encode the PNG: {e}")))?;
    write_atomically(&args.out, &png)
        .map_err(|e| Failure::input(format!("could not write {}: {e}", args.out.display())))
}

/// Write to a temporary file beside `path`, then rename it into place, so a
/// crash mid-write never leaves half a file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path.file_name().ok_or_else(|| {
        std::io::Error::new(std::io::ErrorKind::InvalidInput, "the path names no file")
    })?;
    let mut temp_name = std::ffi::OsString::from(".");
    temp_name.push(name);
    temp_name.push(format!(".{}.tmp", std::process::id()));
    let temp = dir.join(temp_name);
    let result = (|| {
        let mut file = std::fs::File::create(&temp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&temp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result
}

fn info(args: &InfoArgs) -> Result<(), Failure> {
    let mesh =
        gfxlab_core::load_mesh_file(&args.file).map_err(|e| Failure::input(e.to_string()))?;
    let stats = gfxlab_core::MeshStats::of(&mesh);
    if args.json {
        let mut value = serde_json::to_value(&stats).map_err(|e| Failure::other(e.to_string()))?;
        if let Some(object) = value.as_object_mut() {
            object.insert("file".to_owned(), args.file.display().to_string().into());
        }
        let text =
            serde_json::to_string_pretty(&value).map_err(|e| Failure::other(e.to_string()))?;
        println!("{text}");
    } else {
        print!("{}", info_table(&args.file, &stats));
    }
    Ok(())
}

/// The human-readable `info` report.
pub fn info_table(file: &Path, s: &gfxlab_core::MeshStats) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let b = &s.bounding_box;
    let _ = writeln!(out, "file                  {}", file.display());
    let _ = writeln!(out, "vertices              {}", s.vertices);
    let _ = writeln!(out, "edges                 {}", s.edges);
    let _ = writeln!(out, "faces                 {}", s.faces);
    let _ = writeln!(out, "  triangles           {}", s.triangles);
    let _ = writeln!(out, "  quads               {}", s.quads);
    let _ = writeln!(out, "  n-gons              {}", s.ngons);
    let _ = writeln!(out, "boundary edges        {}", s.boundary_edges);
    let _ = writeln!(out, "non-manifold edges    {}", s.non_manifold_edges);
    let _ = writeln!(out, "isolated vertices     {}", s.isolated_vertices);
    let _ = writeln!(out, "euler characteristic  {}", s.euler_characteristic);
    let _ = writeln!(
        out,
        "bounding box          ({:.4}, {:.4}, {:.4}) .. ({:.4}, {:.4}, {:.4})",
        b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z
    );
    let _ = writeln!(out, "valence histogram");
    for (valence, count) in &s.valence_histogram {
        let _ = writeln!(out, "  {valence:>3}                 {count}");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_refuse_nonsense() {
        assert_eq!(parse_size("1280x800"), Ok([1280, 800]));
        assert_eq!(parse_size("64X48"), Ok([64, 48]));
        assert!(parse_size("0x10").is_err());
        assert!(parse_size("100000x10").is_err());
        assert!(parse_size("big").is_err());
        assert!(parse_size("-5x10").is_err());
    }

    #[test]
    fn atomic_write_replaces_the_file_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("gfxlab-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join("out.bin");
        write_atomically(&path, b"first").expect("write");
        write_atomically(&path, b"second").expect("write");
        assert_eq!(std::fs::read(&path).expect("read"), b"second");
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .expect("list")
            .filter_map(Result::ok)
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
        std::fs::remove_dir_all(&dir).expect("clean up");
    }
}
