//! `gfxlab stencil`: the local subdivision matrix of an extraordinary vertex,
//! its spectrum and Reif's conditions for a C1 surface there.

use gfxlab_core::subdivision::analysis::{
    self, AnalysisError, EigenGroup, MAX_VALENCE, MIN_VALENCE, StencilAnalysis,
};
use gfxlab_core::subdivision::{Params, Scheme};

use super::{Failure, SchemeArgs};

#[derive(clap::Args, Debug)]
pub struct StencilArgs {
    /// Valence of the vertex (3 … 16; 4 is the regular case).
    #[arg(long)]
    pub valence: usize,
    #[command(flatten)]
    pub scheme: SchemeArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Groups shown in the table before the rest is summed up.
const TABLE_ROWS: usize = 14;

pub fn stencil(args: &StencilArgs) -> Result<(), Failure> {
    if !(MIN_VALENCE..=MAX_VALENCE).contains(&args.valence) {
        return Err(Failure::input(format!(
            "the valence must be {MIN_VALENCE} to {MAX_VALENCE}, not {}",
            args.valence
        )));
    }
    let params = args.scheme.params()?;
    let failure = |e: AnalysisError| match e {
        AnalysisError::Valence(_) | AnalysisError::Params(_) | AnalysisError::Rings { .. } => {
            Failure::input(e.to_string())
        }
        _ => Failure::other(e.to_string()),
    };
    // One local matrix for the analysis and the ring's curvature.
    let m = analysis::local_matrix(args.valence, &params).map_err(failure)?;
    let report = analysis::analyse_matrix(&m, &params).map_err(failure)?;
    let levels = analysis::by_level(&m, analysis::LEVELS).map_err(failure)?;
    if args.json {
        let mut json = to_json(&report);
        if let Some(object) = json.as_object_mut() {
            object.insert(
                "ring_curvature".to_owned(),
                serde_json::to_value(&levels).map_err(|e| Failure::other(e.to_string()))?,
            );
        }
        println!(
            "{}",
            serde_json::to_string_pretty(&json).map_err(|e| Failure::other(e.to_string()))?
        );
    } else {
        print_table(&report, &params);
        print_levels(&report, &levels);
    }
    Ok(())
}

fn to_json(r: &StencilAnalysis) -> serde_json::Value {
    let s = &r.subdominant;
    let groups: Vec<serde_json::Value> = r
        .spectrum
        .groups
        .iter()
        .map(|g| {
            serde_json::json!({
                "value": [g.re, g.im],
                "modulus": g.modulus,
                "multiplicity": g.multiplicity,
                "modes": g.frequencies,
            })
        })
        .collect();
    serde_json::json!({
        "valence": r.valence,
        "scheme": r.scheme.id(),
        "rules": r.rules,
        "tension": r.tension,
        "rings": r.rings,
        "size": r.size,
        "eigenvalues": r.spectrum.eigenvalues.iter().map(|e| e.pair()).collect::<Vec<_>>(),
        "modes": r.spectrum.eigenvalues.iter().map(|e| e.frequency).collect::<Vec<_>>(),
        "groups": groups,
        "subdominant": s.lambda1.pair(),
        "lambda2": s.lambda2.pair(),
        "lambda3_modulus": s.lambda3.modulus,
        "row_sum_error": r.row_sum_error,
        "conditions": r.verdict.conditions(),
        "explanations": r.verdict.explanations(),
        "c1": r.c1(),
        "verdict": r.verdict.to_string(),
        "curvature": r.curvature,
    })
}

/// The ring's Gaussian curvature level by level, after the table.
fn print_levels(r: &StencilAnalysis, levels: &analysis::CurvatureByLevel) {
    println!();
    println!(
        "Gaussian curvature of the net around the vertex (ring 1), starting on y = 0.3x² + 0.2z²"
    );
    println!("  level   largest |K|   min K        max K");
    for l in &levels.levels {
        println!(
            "  {:>5}   {:>11.6}   {:>+10.6}   {:>+10.6}",
            l.level, l.max_abs, l.min, l.max
        );
    }
    println!(
        "  {} (×{:.4} a level over levels 3–6), {}",
        levels.trend.id(),
        levels.last_ratio,
        if levels.trend.agrees_with(r.curvature.verdict) {
            "as the verdict says"
        } else {
            "not yet what the verdict says"
        }
    );
}

fn complex(re: f64, im: f64) -> String {
    if im.abs() < analysis::TOLERANCE {
        format!("{re:+.6}")
    } else {
        let sign = if im < 0.0 { '-' } else { '+' };
        format!("{re:+.6} {sign} {:.6}i", im.abs())
    }
}

fn modes(g: &EigenGroup) -> String {
    let mut m = g.frequencies.clone();
    m.dedup();
    m.iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Breaks `text` into lines of at most `width` characters.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

fn print_table(r: &StencilAnalysis, params: &Params) {
    let rules = if r.scheme == Scheme::Interpolating {
        format!(", rules {}, tension w = {}", r.rules, params.tension)
    } else {
        String::new()
    };
    println!("Valence {}, {}{rules}", r.valence, r.scheme.title());
    println!(
        "Local subdivision matrix S: {0} × {0} ({1} rings around the vertex)",
        r.size, r.rings
    );
    println!();
    println!(
        "  {:<8} {:<28} {:>10}  {:>4}  modes",
        "", "eigenvalue", "|λ|", "mult"
    );
    let mut index = 0;
    for (row, g) in r.spectrum.groups.iter().enumerate() {
        if row == TABLE_ROWS {
            let rest: usize = r.spectrum.groups[row..]
                .iter()
                .map(|g| g.multiplicity)
                .sum();
            println!("  … {rest} more, all with |λ| ≤ {:.6}", g.modulus);
            break;
        }
        let label = if g.multiplicity == 1 {
            format!("λ{index}")
        } else {
            format!("λ{index}–λ{}", index + g.multiplicity - 1)
        };
        println!(
            "  {label:<8} {:<28} {:>10.6}  {:>4}  {}",
            complex(g.re, g.im),
            g.modulus,
            g.multiplicity,
            modes(g)
        );
        index += g.multiplicity;
    }
    println!();
    println!("Conditions (Reif 1995)");
    let c = &r.verdict.conditions();
    let e = &r.verdict.explanations();
    for (holds, name, text) in [
        (c.affine, "affine", &e.affine),
        (
            c.subdominant_real_double,
            "subdominant real double",
            &e.subdominant_real_double,
        ),
        (c.dominant_gap, "dominant gap", &e.dominant_gap),
        (
            c.characteristic_map_regular,
            "characteristic map regular",
            &e.characteristic_map_regular,
        ),
    ] {
        println!("  [{}] {name}", if holds { "yes" } else { "no " });
        for line in wrap(text, 72) {
            println!("        {line}");
        }
    }
    println!();
    for line in wrap(&r.verdict.to_string(), 78) {
        println!("{line}");
    }
    println!();
    let c = &r.curvature;
    println!("Curvature (Peters & Reif 2008, ch. 7)");
    println!(
        "  μ = {:.6} (the largest |λ| after 1 and the subdominant pair, modes {}), λ² = {:.6}, μ/λ² = {:.6}",
        c.mu,
        c.mu_modes
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(", "),
        c.lambda_squared,
        c.ratio
    );
    for line in wrap(c.verdict.sentence(), 76) {
        println!("  {line}");
    }
}
