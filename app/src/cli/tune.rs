//! `gfxlab tune`: extraordinary-vertex weights found by optimisation
//! against a spectral target (core's `analysis::tune`).

use std::path::{Path, PathBuf};

use gfxlab_core::subdivision::analysis::tune::{
    self, Control, Symmetry, Target, TuneError, Tuned, Tuning,
};
use gfxlab_core::subdivision::analysis::{MAX_VALENCE, MIN_VALENCE, StencilAnalysis};
use gfxlab_core::subdivision::{Params, Preset, RuleSet, Scheme};

use super::{Failure, choice};
use crate::files;

#[derive(clap::Args, Debug)]
pub struct TuneArgs {
    /// Valence of the vertex whose rule is tuned (3 or 5 … 16).
    #[arg(long)]
    pub valence: usize,
    /// Subdivision scheme: the interpolating scheme's straight and diagonal
    /// stencils are free, or Catmull–Clark's vertex rule.
    #[arg(long, value_parser = choice::<Scheme>())]
    pub scheme: Option<Scheme>,
    /// Where the weights start: a preset or a rule-set file saved by gfxlab.
    #[arg(long, value_name = "exam|kobbelt|opposite|li-ma-bao|FILE")]
    pub start: Option<String>,
    /// What to aim at: regular (λ = ½ double, the rest at most ¼),
    /// bounded-curvature (μ = λ²), lambda=X (λ = X double) or
    /// curvature-variation (the least spread of Gaussian curvature around
    /// the vertex over six levels); C1 always.
    #[arg(
        long,
        value_name = "regular|bounded-curvature|lambda=X|curvature-variation"
    )]
    pub target: String,
    /// Keep the weights mirror-symmetric (as the stencil editor does) or let every one move.
    #[arg(long, value_name = "mirror|free", default_value = "mirror")]
    pub symmetry: String,
    /// Write the tuned rules as a rule-set file (JSON) that `stencil`,
    /// `subdivide`, `screenshot` and the app load with --rules FILE.
    #[arg(long, value_name = "RULES.json")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The starting rules: a preset's table or a file's.
fn start_rules(start: Option<&str>) -> Result<RuleSet, Failure> {
    let Some(start) = start else {
        return Ok(RuleSet::preset(Preset::Exam));
    };
    if let Some(preset) = Preset::from_id(start) {
        return Ok(RuleSet::preset(preset));
    }
    let path = Path::new(start);
    if !path.exists() && !start.contains(['/', '\\', '.']) {
        return Err(Failure::input(format!(
            "there is no preset called \u{201c}{start}\u{201d}; choose {}, or give a rule-set file",
            Preset::ids()
        )));
    }
    files::read_rules(path).map_err(Failure::input)
}

/// The tuning the arguments ask for; bad values are input errors.
fn tuning(args: &TuneArgs) -> Result<Tuning, Failure> {
    let n = args.valence;
    if !(MIN_VALENCE..=MAX_VALENCE).contains(&n) || n == 4 {
        return Err(Failure::input(TuneError::Valence(n).to_string()));
    }
    let target = Target::parse(&args.target).map_err(|e| Failure::input(e.to_string()))?;
    let symmetry = match args.symmetry.as_str() {
        "mirror" => Symmetry::Mirror,
        "free" => Symmetry::Free,
        other => {
            return Err(Failure::input(format!(
                "there is no symmetry called \u{201c}{other}\u{201d}; choose mirror or free"
            )));
        }
    };
    let start = Params {
        scheme: args.scheme.unwrap_or(Scheme::Interpolating),
        rules: start_rules(args.start.as_deref())?,
        ..Params::default()
    };
    start
        .validate()
        .map_err(|e| Failure::input(e.to_string()))?;
    Ok(Tuning {
        valence: n,
        start,
        target,
        symmetry,
    })
}

pub fn tune_command(args: &TuneArgs) -> Result<(), Failure> {
    let tuning = tuning(args)?;
    let clock = web_time::Instant::now();
    let tuned = tune::tune(&tuning, &mut |_| Control::Continue).map_err(|e| match e {
        TuneError::UnknownTarget(_)
        | TuneError::LambdaOutOfRange(_)
        | TuneError::Valence(_)
        | TuneError::Start(_) => Failure::input(e.to_string()),
        TuneError::Cancelled | TuneError::Optimiser(_) => Failure::other(e.to_string()),
    })?;
    let seconds = clock.elapsed().as_secs_f64();
    if let Some(path) = &args.out {
        files::write_atomically(path, tuned.params.rules.to_json().as_bytes())
            .map_err(|e| Failure::other(format!("cannot write {}: {e}", path.display())))?;
    }
    if args.json {
        let json = to_json(&tuning, &tuned, seconds);
        println!(
            "{}",
            serde_json::to_string_pretty(&json).map_err(|e| Failure::other(e.to_string()))?
        );
    } else {
        print_text(&tuning, &tuned, seconds, args.out.as_deref());
    }
    if tuned.reached {
        Ok(())
    } else {
        Err(Failure::other(format!(
            "the target {} was not reached: {}",
            tuning.target.id(),
            limits(&tuned)
        )))
    }
}

/// What the result misses and what limits it, in one sentence.
fn limits(t: &Tuned) -> String {
    t.misses
        .iter()
        .map(|m| {
            let why = if m.unmoved {
                "the free weights cannot move it"
            } else {
                "the best the optimiser found"
            };
            format!("{} (off by {:.3e}; {why})", m.what, m.by)
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The tuned weights at the valence, as JSON.
fn weights_json(tuning: &Tuning, t: &Tuned) -> serde_json::Value {
    let n = tuning.valence;
    match tuning.start.scheme {
        Scheme::CatmullClark => {
            let v = t.params.rules.catmull_clark_vertex(n);
            serde_json::json!({"centre": v.centre, "neighbour": v.neighbour, "face": v.face})
        }
        Scheme::Interpolating => {
            let rule = t.params.rules.rule(n);
            serde_json::json!({"straight": rule.straight, "diagonal": rule.diagonal})
        }
    }
}

fn to_json(tuning: &Tuning, t: &Tuned, seconds: f64) -> serde_json::Value {
    let a = &t.analysis;
    serde_json::json!({
        "valence": tuning.valence,
        "scheme": tuning.start.scheme.id(),
        "target": tuning.target.id(),
        "reached": t.reached,
        "lambda": a.subdominant.lambda1.pair(),
        "lambda2": a.subdominant.lambda2.pair(),
        "mu": a.curvature.mu,
        "c1": a.c1(),
        "curvature": a.curvature,
        "iterations": t.iterations,
        "evaluations": t.evaluations,
        "objective": t.objective,
        "weights": weights_json(tuning, t),
        "misses": t.misses,
        "variation": t.variation,
        "start": {
            "variation": t.start_variation,
            "lambda": t.start.subdominant.lambda1.pair(),
            "mu": t.start.curvature.mu,
            "c1": t.start.c1(),
            "curvature": t.start.curvature,
        },
        "time_s": seconds,
    })
}

fn list(weights: &[f64]) -> String {
    weights
        .iter()
        .map(|w| format!("{w:+.6}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn print_text(tuning: &Tuning, t: &Tuned, seconds: f64, out: Option<&Path>) {
    let n = tuning.valence;
    let a = &t.analysis;
    println!(
        "Tuned valence {n}, {}, target {}: {}",
        tuning.start.scheme.title(),
        tuning.target.id(),
        if t.reached { "reached" } else { "not reached" }
    );
    match tuning.start.scheme {
        Scheme::CatmullClark => {
            let v = t.params.rules.catmull_clark_vertex(n);
            println!(
                "  vertex rule: {:+.9} on the vertex, {:+.9} on each neighbour, {:+.9} on each face point",
                v.centre, v.neighbour, v.face
            );
        }
        Scheme::Interpolating => {
            let rule = t.params.rules.rule(n);
            for (name, s) in [("straight", &rule.straight), ("diagonal", &rule.diagonal)] {
                println!("  {name:<8}  p {:+.6}", s.centre);
                println!("            q {}", list(&s.q));
                println!("            r {}", list(&s.r));
            }
        }
    }
    let row = |label: &str, a: &StencilAnalysis| {
        println!(
            "  {label:<6} λ = {:.9}{}  μ = {:.9}  λ² = {:.9}  {}  C1 {}",
            a.subdominant.lambda1.re,
            if a.subdominant.lambda1.is_real() {
                String::new()
            } else {
                format!(" {:+.9}i", a.subdominant.lambda1.im)
            },
            a.curvature.mu,
            a.curvature.lambda_squared,
            a.curvature.verdict.id(),
            if a.c1() { "holds" } else { "fails" },
        );
    };
    row("start", &t.start);
    row("tuned", a);
    if tuning.target == Target::CurvatureVariation {
        println!(
            "  curvature variation over {} levels: {:.6e} at the start, {:.6e} tuned",
            gfxlab_core::subdivision::analysis::VARIATION_LEVELS,
            t.start_variation,
            t.variation
        );
    }
    println!(
        "  {} iterations, {} analyses, objective {:.3e}, {seconds:.2} s",
        t.iterations, t.evaluations, t.objective
    );
    if !t.reached {
        println!("  missed: {}", limits(t));
    }
    if let Some(path) = out {
        println!("  rules written to {}", path.display());
    }
}
