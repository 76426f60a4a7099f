//! The command line: `gfxlab` alone opens the window; subcommands work
//! without one. Exit codes: 0 success, 2 bad arguments or bad input files,
//! 1 anything else (e.g. no graphics adapter for a screenshot).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

mod stencil;
mod subdivide;
pub use subdivide::{SchemeArgs, SubdivideArgs, SubdivisionViewArgs};

use crate::app::{AppState, GfxApp, ThemeChoice};
pub use crate::files::write_atomically;
use crate::topics::ray::RayState;
use crate::topics::sphere::SphereState;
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
    Screenshot(Box<ScreenshotArgs>),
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
    Stencil(stencil::StencilArgs),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FitArg {
    Under,
    Nearest,
}

/// A sphere tessellation, as `sphere` and `screenshot --topic sphere` take it.
#[derive(clap::Args, Debug, Default)]
pub struct SphereSpecArgs {
    /// tetrahedron, octahedron, icosahedron, uv, geodesic-tetrahedron,
    /// geodesic-octahedron, geodesic-icosahedron, normalized-cube or spherified-cube.
    #[arg(long)]
    pub method: Option<String>,
    /// Triangle budget D: the method's largest mesh within it (or nearest, with --fit).
    #[arg(long, conflicts_with_all = ["level", "frequency", "rings", "segments", "subdivisions"])]
    pub budget: Option<u64>,
    #[arg(long, value_enum, requires = "budget")]
    pub fit: Option<FitArg>,
    /// Split methods: number of 1-to-4 splits.
    #[arg(long, conflicts_with_all = ["frequency", "rings", "segments", "subdivisions"])]
    pub level: Option<u32>,
    /// Geodesic methods: each base edge split into F parts (cubes: per cube edge).
    #[arg(long, conflicts_with_all = ["rings", "segments", "subdivisions"])]
    pub frequency: Option<u32>,
    /// UV sphere: lines of latitude n, both poles counted.
    #[arg(long, requires = "segments")]
    pub rings: Option<u32>,
    /// UV sphere: lines of longitude m.
    #[arg(long, requires = "rings")]
    pub segments: Option<u32>,
    /// Cube methods: k × k quads per cube face.
    #[arg(long)]
    pub subdivisions: Option<u32>,
}

#[derive(clap::Args, Debug)]
pub struct SphereArgs {
    #[command(flatten)]
    pub spec: SphereSpecArgs,
    /// Sphere radius.
    #[arg(long, default_value = "1", allow_hyphen_values = true)]
    pub radius: f32,
    /// Write the mesh (.glb, .gltf or .obj).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// A ray and a sphere, as the `ray` command and `screenshot --topic ray` take them.
#[derive(clap::Args, Debug, Default)]
pub struct RaySceneArgs {
    /// Eye point E, as X,Y,Z.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_vec3)]
    pub eye: Option<glam::DVec3>,
    /// Ray direction D (need not be unit length), as X,Y,Z.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_vec3)]
    pub dir: Option<glam::DVec3>,
    /// Sphere centre C, as X,Y,Z.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_vec3)]
    pub center: Option<glam::DVec3>,
    /// Sphere radius r (> 0).
    #[arg(long, allow_hyphen_values = true)]
    pub radius: Option<f64>,
    /// Start from a preset scene: outside, inside, miss, behind, tangent, far.
    #[arg(long)]
    pub preset: Option<String>,
    #[arg(long, value_enum)]
    pub solver: Option<SolverArg>,
    #[arg(long = "float", value_enum)]
    pub float: Option<FloatArg>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SolverArg {
    Textbook,
    Stable,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FloatArg {
    F32,
    F64,
}

#[derive(clap::Args, Debug)]
pub struct RayArgs {
    #[command(flatten)]
    pub scene: RaySceneArgs,
    /// Print one JSON object instead of an explanation.
    #[arg(long)]
    pub json: bool,
}

fn parse_vec3(text: &str) -> Result<glam::DVec3, String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let [x, y, z] = parts.as_slice() else {
        return Err(format!(
            "expected three numbers X,Y,Z such as 0,0,-5, not \u{201c}{text}\u{201d}"
        ));
    };
    let number = |s: &str| {
        s.parse::<f64>()
            .map_err(|_| format!("\u{201c}{s}\u{201d} is not a number"))
    };
    Ok(glam::DVec3::new(number(x)?, number(y)?, number(z)?))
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
    /// Mesh file to open (glTF, GLB or OBJ) in the viewer or subdivision topic.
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
    /// Ray topic: the scene (same options as `gfxlab ray`).
    #[command(flatten)]
    pub ray: RaySceneArgs,
    /// Sphere topic: the tessellation (same options as `gfxlab sphere`).
    #[command(flatten)]
    pub sphere: SphereSpecArgs,
    /// Subdivision topic: mesh from --asset or --open, and these options.
    #[command(flatten)]
    pub subdivision: SubdivisionViewArgs,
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
        Command::Ray(args) => ray(&args),
        Command::Sphere(args) => sphere(&args),
        Command::Subdivide(args) => subdivide::subdivide(&args),
        Command::Stencil(args) => stencil::stencil(&args),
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
    let ray = ray_state(&args.ray, false)?;
    let sphere = sphere_state(&args.sphere)?;
    let subdivision = subdivide::subdivision_state(args)?;
    Ok(AppState {
        ray,
        sphere,
        subdivision,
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
            camera: None,
        },
    })
}

fn screenshot(args: &ScreenshotArgs) -> Result<(), Failure> {
    let state = screenshot_state(args)?;
    let (yaw, pitch) = (args.yaw, args.pitch);
    let image = crate::headless::render_app_once(
        |ctx, render_state| {
            let mut app = GfxApp::from_state(ctx, Some(render_state), state);
            if (yaw.is_some() || pitch.is_some())
                && let Some(viewport) = app.current_viewport_mut()
            {
                // The chosen angles, with the scene framed in view.
                let mut camera = OrbitCamera::default();
                if let Some(yaw) = yaw {
                    camera.yaw = yaw.to_radians();
                }
                if let Some(pitch) = pitch {
                    camera.pitch = pitch.to_radians();
                }
                viewport.camera = camera.sanitized();
                viewport.request_frame();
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

/// The ray topic's state from the command line. With `complete`, E, D, C and
/// r must each come from a preset or a flag.
pub fn ray_state(args: &RaySceneArgs, complete: bool) -> Result<RayState, Failure> {
    use gfxlab_core::ray_sphere::{Precision, Preset, Solver};
    let mut state = RayState::default();
    let preset = match &args.preset {
        Some(id) => Some(
            Preset::ALL
                .into_iter()
                .find(|p| p.id() == id)
                .ok_or_else(|| {
                    let ids: Vec<&str> = Preset::ALL.iter().map(|p| p.id()).collect();
                    Failure::input(format!(
                        "there is no preset called \u{201c}{id}\u{201d}; choose one of: {}",
                        ids.join(", ")
                    ))
                })?,
        ),
        None => None,
    };
    if let Some(preset) = preset {
        state.query = preset.query();
    } else if complete {
        let missing: Vec<&str> = [
            ("--eye", args.eye.is_none()),
            ("--dir", args.dir.is_none()),
            ("--center", args.center.is_none()),
            ("--radius", args.radius.is_none()),
        ]
        .into_iter()
        .filter_map(|(name, absent)| absent.then_some(name))
        .collect();
        if !missing.is_empty() {
            return Err(Failure::input(format!(
                "the ray and sphere need {} (or --preset NAME)",
                missing.join(", ")
            )));
        }
    }
    if let Some(eye) = args.eye {
        state.query.eye = eye;
    }
    if let Some(dir) = args.dir {
        state.query.direction = dir;
    }
    if let Some(center) = args.center {
        state.query.centre = center;
    }
    if let Some(radius) = args.radius {
        state.query.radius = radius;
    }
    state
        .query
        .validate()
        .map_err(|e| Failure::input(e.to_string()))?;
    state.solver = match args.solver {
        Some(SolverArg::Textbook) => Solver::Textbook,
        Some(SolverArg::Stable) | None => Solver::Stable,
    };
    state.precision = match args.float {
        Some(FloatArg::F32) => Precision::F32,
        Some(FloatArg::F64) | None => Precision::F64,
    };
    Ok(state)
}

fn ray(args: &RayArgs) -> Result<(), Failure> {
    use gfxlab_core::ray_sphere::intersect;
    let state = ray_state(&args.scene, true)?;
    let result = intersect(&state.query, state.solver, state.precision)
        .map_err(|e| Failure::input(e.to_string()))?;
    if args.json {
        println!("{}", ray_json(&result));
    } else {
        print!("{}", ray_explanation(&state.query, &result));
    }
    Ok(())
}

/// The `ray --json` object; field names are a contract.
pub fn ray_json(result: &gfxlab_core::ray_sphere::Intersection) -> serde_json::Value {
    let q = result.quadratic;
    serde_json::json!({
        "a": q.a,
        "b": q.b,
        "c": q.c,
        "discriminant": q.discriminant,
        "roots": result.roots.map_or_else(Vec::new, |(t1, t2)| vec![t1, t2]),
        "case": result.case.id(),
        "tangent": result.tangent,
        "hit": result.hit.map(|h| serde_json::json!({
            "t": h.t,
            "point": [h.point.x, h.point.y, h.point.z],
            "normal": [h.normal.x, h.normal.y, h.normal.z],
        })),
        "solver": result.solver.id(),
        "float": result.precision.id(),
    })
}

/// The readable explanation `ray` prints without `--json`.
pub fn ray_explanation(
    query: &gfxlab_core::ray_sphere::RaySphereQuery,
    result: &gfxlab_core::ray_sphere::Intersection,
) -> String {
    use std::fmt::Write as _;
    let v = |p: glam::DVec3| format!("({}, {}, {})", p.x, p.y, p.z);
    let q = result.quadratic;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "ray     P(t) = E + tD, E = {}, D = {}",
        v(query.eye),
        v(query.direction)
    );
    let _ = writeln!(
        out,
        "sphere  |P - C| = r, C = {}, r = {}",
        v(query.centre),
        query.radius
    );
    let _ = writeln!(
        out,
        "solver  {} in {}",
        result.solver.id(),
        result.precision.id()
    );
    let _ = writeln!(out);
    let _ = writeln!(out, "a t^2 + b t + c = 0 with");
    let _ = writeln!(out, "  a = D.D             = {}", q.a);
    let _ = writeln!(out, "  b = 2(E - C).D      = {}", q.b);
    let _ = writeln!(out, "  c = |E - C|^2 - r^2 = {}", q.c);
    let _ = writeln!(out, "  discriminant        = {}", q.discriminant);
    match result.roots {
        Some((t1, t2)) => {
            let _ = writeln!(out, "  roots               t1 = {t1}, t2 = {t2}");
        }
        None => {
            let _ = writeln!(
                out,
                "  roots               none (the discriminant is negative)"
            );
        }
    }
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "case    {}: {}",
        result.case.id(),
        result.case.describe()
    );
    if result.tangent {
        let _ = writeln!(
            out,
            "        the discriminant is exactly 0: a double root, the ray grazes the sphere"
        );
    }
    if let Some(hit) = result.hit {
        let _ = writeln!(out, "hit     t = {}, P = {}", hit.t, v(hit.point));
        let _ = writeln!(
            out,
            "normal  N = {} (unit, {})",
            v(hit.normal),
            if result.case == gfxlab_core::ray_sphere::Case::Inside {
                "inward: C - P, facing the eye inside"
            } else {
                "outward: P - C"
            }
        );
    }
    out
}

/// What the sphere options ask for: a budget to plan for, or an explicit spec.
pub enum SphereRequest {
    Budget {
        method: gfxlab_core::tessellation::Method,
        budget: u64,
        fit: gfxlab_core::tessellation::Fit,
    },
    Spec(gfxlab_core::tessellation::SphereSpec),
}

/// Read the sphere options. `None` when no method was given.
pub fn sphere_request(args: &SphereSpecArgs) -> Result<Option<SphereRequest>, Failure> {
    use gfxlab_core::tessellation::{Fit, Method, SphereSpec};
    let Some(id) = &args.method else {
        let given = args.budget.is_some()
            || args.level.is_some()
            || args.frequency.is_some()
            || args.rings.is_some()
            || args.subdivisions.is_some();
        if given {
            return Err(Failure::input("say which method with --method NAME"));
        }
        return Ok(None);
    };
    let method = Method::from_id(id).ok_or_else(|| {
        let ids: Vec<&str> = Method::ALL.iter().map(|m| m.id()).collect();
        Failure::input(format!(
            "there is no method called \u{201c}{id}\u{201d}; choose one of: {}",
            ids.join(", ")
        ))
    })?;
    let wrong = |flag: &str, fits: &str| {
        Failure::input(format!(
            "{flag} does not apply to {}; it is for {fits}",
            method.id()
        ))
    };
    let spec = if let Some(budget) = args.budget {
        let fit = match args.fit {
            Some(FitArg::Nearest) => Fit::Nearest,
            Some(FitArg::Under) | None => Fit::Under,
        };
        return Ok(Some(SphereRequest::Budget {
            method,
            budget,
            fit,
        }));
    } else if let Some(level) = args.level {
        let Method::Split(base) = method else {
            return Err(wrong("--level", "tetrahedron, octahedron and icosahedron"));
        };
        SphereSpec::Split { base, level }
    } else if let Some(frequency) = args.frequency.or(args.subdivisions) {
        match method {
            Method::Geodesic(base) => SphereSpec::Geodesic { base, frequency },
            Method::NormalizedCube => SphereSpec::NormalizedCube {
                subdivisions: frequency,
            },
            Method::SpherifiedCube => SphereSpec::SpherifiedCube {
                subdivisions: frequency,
            },
            _ => return Err(wrong("--frequency", "the geodesic and cube methods")),
        }
    } else if let (Some(rings), Some(segments)) = (args.rings, args.segments) {
        if method != Method::Uv {
            return Err(wrong("--rings/--segments", "uv"));
        }
        SphereSpec::Uv { rings, segments }
    } else {
        return Err(Failure::input(
            "give --budget D, --level N, --frequency F or --rings N --segments M",
        ));
    };
    spec.validate().map_err(|e| Failure::input(e.to_string()))?;
    Ok(Some(SphereRequest::Spec(spec)))
}

/// The sphere topic's state from the command line (screenshots).
pub fn sphere_state(args: &SphereSpecArgs) -> Result<SphereState, Failure> {
    let mut state = SphereState::default();
    match sphere_request(args)? {
        None => {}
        Some(SphereRequest::Budget {
            method,
            budget,
            fit,
        }) => {
            gfxlab_core::tessellation::plan(method, budget, fit)
                .map_err(|e| Failure::input(e.to_string()))?;
            state.method = method;
            state.budget = budget;
            state.fit = fit;
        }
        Some(SphereRequest::Spec(spec)) => {
            // Show exactly this mesh: its own count is the budget.
            state.method = spec.method();
            state.budget = spec.triangle_count();
            state.fit = gfxlab_core::tessellation::Fit::Under;
            let planned = gfxlab_core::tessellation::plan(state.method, state.budget, state.fit)
                .map_err(|e| Failure::input(e.to_string()))?;
            if planned != spec {
                return Err(Failure::input(format!(
                    "the topic shows the largest {} mesh within a budget; {} is not that mesh for its own count, so pass --budget {} instead",
                    spec.method().id(),
                    spec.label(),
                    spec.triangle_count()
                )));
            }
        }
    }
    Ok(state)
}

fn sphere(args: &SphereArgs) -> Result<(), Failure> {
    use gfxlab_core::tessellation::{generate, metrics, plan};
    if !(args.radius.is_finite() && args.radius > 0.0) {
        return Err(Failure::input(format!(
            "the radius must be a positive number, not {}",
            args.radius
        )));
    }
    let request = sphere_request(&args.spec)?
        .ok_or_else(|| Failure::input("say which method with --method NAME"))?;
    let (spec, budget) = match request {
        SphereRequest::Budget {
            method,
            budget,
            fit,
        } => (
            plan(method, budget, fit).map_err(|e| Failure::input(e.to_string()))?,
            Some(budget),
        ),
        SphereRequest::Spec(spec) => (spec, None),
    };
    let mesh = generate(&spec, args.radius).map_err(|e| Failure::input(e.to_string()))?;
    let m = metrics(&mesh, args.radius);
    if let Some(out) = &args.out {
        let format =
            gfxlab_core::MeshFormat::detect(&out.to_string_lossy(), &[]).ok_or_else(|| {
                Failure::input(format!(
                    "{}: the output must end in .glb, .gltf or .obj",
                    out.display()
                ))
            })?;
        let polygon_mesh = mesh.to_mesh().map_err(|e| Failure::other(e.to_string()))?;
        let bytes = gfxlab_core::io::encode_mesh(&polygon_mesh, format);
        write_atomically(out, &bytes)
            .map_err(|e| Failure::input(format!("could not write {}: {e}", out.display())))?;
    }
    let (level, frequency, rings, segments) = match spec {
        gfxlab_core::tessellation::SphereSpec::Split { level, .. } => {
            (Some(level), None, None, None)
        }
        gfxlab_core::tessellation::SphereSpec::Geodesic { frequency, .. }
        | gfxlab_core::tessellation::SphereSpec::NormalizedCube {
            subdivisions: frequency,
        }
        | gfxlab_core::tessellation::SphereSpec::SpherifiedCube {
            subdivisions: frequency,
        } => (None, Some(frequency), None, None),
        gfxlab_core::tessellation::SphereSpec::Uv { rings, segments } => {
            (None, None, Some(rings), Some(segments))
        }
    };
    let json = serde_json::json!({
        "method": spec.method().id(),
        "level": level,
        "frequency": frequency,
        "rings": rings,
        "segments": segments,
        "budget": budget,
        "triangles": m.faces,
        "vertices": m.vertices,
        "edges": m.edges,
        "euler": m.euler,
        "max_deviation": m.max_deviation,
        "mean_deviation": m.mean_deviation,
        "area_error": m.area_error,
        "volume_error": m.volume_error,
        "area_ratio": m.area_ratio,
        "min_angle_deg": m.min_angle_deg,
        "max_angle_deg": m.max_angle_deg,
    });
    if args.json {
        println!("{json}");
    } else {
        use std::fmt::Write as _;
        let mut out = String::new();
        let _ = writeln!(out, "mesh                {}", spec.label());
        if let Some(budget) = budget {
            let _ = writeln!(
                out,
                "budget              {budget} triangles ({:.1}% used)",
                m.faces as f64 / budget as f64 * 100.0
            );
        }
        let _ = writeln!(out, "triangles           {}", m.faces);
        let _ = writeln!(out, "vertices            {}", m.vertices);
        let _ = writeln!(out, "edges               {}", m.edges);
        let _ = writeln!(out, "euler               {}", m.euler);
        let _ = writeln!(out, "max deviation       {:.6} r", m.max_deviation);
        let _ = writeln!(out, "mean deviation      {:.6} r", m.mean_deviation);
        let _ = writeln!(out, "area error          {:+.4}%", m.area_error * 100.0);
        let _ = writeln!(out, "volume error        {:+.4}%", m.volume_error * 100.0);
        let _ = writeln!(out, "area ratio          {:.4}", m.area_ratio);
        let _ = writeln!(
            out,
            "angles              {:.2} .. {:.2} degrees",
            m.min_angle_deg, m.max_angle_deg
        );
        print!("{out}");
    }
    Ok(())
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
}
