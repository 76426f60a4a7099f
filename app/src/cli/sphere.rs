//! `gfxlab sphere` and the sphere topic's screenshot options (exam part b).

use std::path::PathBuf;

use gfxlab_core::tessellation::{Fit, Method, SphereSpec, generate, metrics, plan};

use super::{Failure, choice};
use crate::files;
use crate::state::sphere::SphereState;

/// A sphere tessellation, as `sphere` and `screenshot --topic sphere` take it.
#[derive(clap::Args, Debug, Default)]
#[group(id = "SphereSpecArgs", multiple = true)]
pub struct SphereSpecArgs {
    /// tetrahedron, octahedron, icosahedron, uv, geodesic-tetrahedron,
    /// geodesic-octahedron, geodesic-icosahedron, normalized-cube or spherified-cube.
    #[arg(long)]
    pub method: Option<String>,
    /// Triangle budget D: the method's largest mesh within it (or nearest, with --fit).
    #[arg(long, conflicts_with_all = ["level", "frequency", "rings", "segments", "subdivisions"])]
    pub budget: Option<u64>,
    /// With --budget: the largest mesh within it (under) or the nearest count.
    #[arg(long, value_parser = choice::<Fit>(), requires = "budget")]
    pub fit: Option<Fit>,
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

/// What the sphere options ask for: a budget to plan for, or an explicit spec.
pub enum SphereRequest {
    Budget {
        method: Method,
        budget: u64,
        fit: Fit,
    },
    Spec(SphereSpec),
}

/// Read the sphere options. `None` when no method was given.
pub fn sphere_request(args: &SphereSpecArgs) -> Result<Option<SphereRequest>, Failure> {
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
        let fit = args.fit.unwrap_or(Fit::Under);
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
            plan(method, budget, fit).map_err(|e| Failure::input(e.to_string()))?;
            state.method = method;
            state.budget = budget;
            state.fit = fit;
        }
        Some(SphereRequest::Spec(spec)) => {
            // Show exactly this mesh: its own count is the budget.
            state.method = spec.method();
            state.budget = spec.triangle_count();
            state.fit = Fit::Under;
            let planned = plan(state.method, state.budget, state.fit)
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

pub fn sphere(args: &SphereArgs) -> Result<(), Failure> {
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
        let format = files::mesh_format(out).map_err(Failure::input)?;
        let polygon_mesh = mesh.to_mesh().map_err(|e| Failure::other(e.to_string()))?;
        files::write_mesh(&polygon_mesh, format, out).map_err(Failure::input)?;
    }
    let (level, frequency, rings, segments) = match spec {
        SphereSpec::Split { level, .. } => (Some(level), None, None, None),
        SphereSpec::Geodesic { frequency, .. }
        | SphereSpec::NormalizedCube {
            subdivisions: frequency,
        }
        | SphereSpec::SpherifiedCube {
            subdivisions: frequency,
        } => (None, Some(frequency), None, None),
        SphereSpec::Uv { rings, segments } => (None, None, Some(rings), Some(segments)),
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
