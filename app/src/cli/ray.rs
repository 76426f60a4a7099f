//! `gfxlab ray` and the ray topic's screenshot options (exam part a).

use gfxlab_core::ray_sphere::{Precision, Preset, Solver, intersect};

use super::{Failure, choice};
use crate::state::ray::RayState;

/// A ray and a sphere, as the `ray` command and `screenshot --topic ray` take them.
#[derive(clap::Args, Debug, Default)]
#[group(id = "RaySceneArgs", multiple = true)]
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
    /// Which formula solves the quadratic.
    #[arg(long, value_parser = choice::<Solver>())]
    pub solver: Option<Solver>,
    /// Floating-point precision of the arithmetic.
    #[arg(long = "float", value_parser = choice::<Precision>())]
    pub float: Option<Precision>,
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

/// The ray topic's state from the command line. With `complete`, E, D, C and
/// r must each come from a preset or a flag.
pub fn ray_state(args: &RaySceneArgs, complete: bool) -> Result<RayState, Failure> {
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
    state.solver = args.solver.unwrap_or(Solver::Stable);
    state.precision = args.float.unwrap_or(Precision::F64);
    Ok(state)
}

pub fn ray(args: &RayArgs) -> Result<(), Failure> {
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
