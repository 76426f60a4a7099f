//! The command line: `gfxlab` alone opens the window; subcommands work
//! without one, one command to a file. Exit codes: 0 success, 2 bad
//! arguments or bad input files, 1 anything else (e.g. no graphics adapter
//! for a screenshot).

use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

mod choice;
mod export;
mod figure;
mod info;
mod practice;
mod ray;
mod screenshot;
mod sheet;
mod sphere;
mod stencil;
mod subdivide;
mod tune;
mod walkthrough;

pub use choice::{Choice, choice};
pub use figure::DiagramArgs;
pub use info::{InfoArgs, info_table};
pub use practice::PracticeArgs;
pub use ray::{RayArgs, RaySceneArgs, ray_explanation, ray_json, ray_state};
pub use screenshot::{
    SceneArgs, ScreenshotArgs, StateArgs, read_link, scene_link, screenshot_state,
};
pub use sphere::{SphereArgs, SphereRequest, SphereSpecArgs, sphere_request, sphere_state};
pub use stencil::StencilArgs;
pub use subdivide::{SchemeArgs, SubdivideArgs, SubdivisionViewArgs};
pub use tune::TuneArgs;
pub use walkthrough::WalkthroughArgs;

#[derive(Parser, Debug)]
#[command(
    name = "gfxlab",
    version,
    about = "Explore advanced computer-graphics exam material interactively."
)]
pub struct Cli {
    /// Open the window on the scene of a link (`v1/…`, a whole link, or a
    /// file holding either); the other topics keep their saved settings.
    #[arg(long, value_name = "TEXT_OR_FILE")]
    pub state: Option<String>,
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render one full frame of the app (viewport included) to a PNG, with no window or display.
    Screenshot(Box<ScreenshotArgs>),
    /// Write one 2D diagram of a topic alone, as SVG (vectors, text as
    /// text) or PNG: section or plot (ray), chart (sphere), stencil or
    /// eigenvalues (subdivision).
    Figure(Box<DiagramArgs>),
    /// Print the link (the text after `#`) to the scene the options describe,
    /// without opening a window: the same options as `screenshot`.
    State(Box<StateArgs>),
    /// Print the statistics of a glTF, GLB or OBJ mesh.
    Info(InfoArgs),
    /// Intersect a ray with a sphere and explain the result (exam part a).
    Ray(RayArgs),
    /// Tessellate a sphere to a triangle budget and measure it (exam part b).
    Sphere(SphereArgs),
    /// Subdivide a quad mesh with the interpolating 4-point scheme or
    /// Catmull–Clark (exam part c).
    Subdivide(SubdivideArgs),
    /// Analyse an extraordinary vertex: the local subdivision matrix, its
    /// eigenvalues and Reif's C1 conditions (exam part c).
    Stencil(StencilArgs),
    /// Find extraordinary-vertex weights by optimisation against a target
    /// (the regular spectrum, bounded curvature, a chosen λ), C1 kept.
    /// Exit 0 when reached, 1 when the best found misses it, 2 on bad input.
    Tune(TuneArgs),
    /// Exam-style questions from a seed, as a worksheet or JSON; `practice
    /// grade` checks a student's answers step by step.
    Practice(Box<PracticeArgs>),
    /// Write a walkthrough of the exam's model answer as a handout: one PNG
    /// per step and DIR/index.md with each step's title, text and formula
    /// beside its picture.
    Walkthrough(WalkthroughArgs),
    /// Print, as JSON, what the maths answers for a fixed set of scenes of
    /// every topic; two builds (the desktop and the browser) must agree.
    SelfCheck,
}

/// An on/off option (`--wireframe on`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Toggle {
    On,
    Off,
}

impl Toggle {
    pub(crate) fn is_on(self) -> bool {
        self == Self::On
    }
}

/// A failure with its exit code and message.
pub struct Failure {
    pub code: u8,
    pub message: String,
}

impl Failure {
    pub(crate) fn input(message: impl Into<String>) -> Self {
        Self {
            code: 2,
            message: message.into(),
        }
    }

    pub(crate) fn other(message: impl Into<String>) -> Self {
        Self {
            code: 1,
            message: message.into(),
        }
    }
}

/// Run a subcommand; print errors on stderr and return the exit code.
pub fn run(command: Command) -> ExitCode {
    let result = match command {
        Command::Screenshot(args) => screenshot::screenshot(&args),
        Command::State(args) => screenshot::state(&args),
        Command::Figure(args) => figure::figure(&args),
        Command::Info(args) => info::info(&args),
        Command::Ray(args) => ray::ray(&args),
        Command::Sphere(args) => sphere::sphere(&args),
        Command::Subdivide(args) => subdivide::subdivide(&args),
        Command::Stencil(args) => stencil::stencil(&args),
        Command::Tune(args) => tune::tune_command(&args),
        Command::Practice(args) => practice::practice(&args),
        Command::Walkthrough(args) => walkthrough::walkthrough(&args),
        Command::SelfCheck => {
            use std::io::Write as _;
            // A reader that stops early (`| head`) is not an error.
            let _ = writeln!(std::io::stdout(), "{}", crate::self_check::report_text());
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("gfxlab: {}", failure.message);
            ExitCode::from(failure.code)
        }
    }
}
