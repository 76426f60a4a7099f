//! The numbers every build of gfxlab must agree on: what `gfxlab_core`
//! answers for a fixed set of scenes of each topic. `gfxlab self-check`
//! prints them as JSON; the browser build returns the same JSON from its
//! exported `self_check()`, and the browser test compares the two.
//!
//! How two reports are compared (`scripts/browser_test.py`): booleans,
//! strings, cases and counts exactly; real numbers to a relative 1e-9 (f64)
//! — the browser's `sin`, `cos` and `sqrt`-free transcendental functions are
//! Rust's own `libm` there and the C library's natively, which may differ in
//! the last bit. A number computed in `f32` and reported in `f64` keeps its
//! f32 rounding, so the same tolerance holds them to within an f32 ulp only
//! where their inputs agree.

use gfxlab_core::ray_sphere::{self, Precision, Solver, precision_sweep, render_eye_view};
use gfxlab_core::subdivision::{self, Params, Preset, RuleSet, Scheme, analyse};
use gfxlab_core::tessellation::{self, Fit, Method};
use serde_json::{Value, json};

/// Budgets the tessellation part plans every method for.
const BUDGETS: [u64; 3] = [20, 1_000, 20_000];
/// Valences whose local subdivision matrix is analysed.
const VALENCES: [usize; 4] = [3, 5, 6, 8];
/// Subdivision levels of the cube.
const LEVELS: u32 = 3;

/// The whole report: one section per topic.
pub fn report() -> Value {
    json!({
        "format": 1,
        "ray": ray(),
        "tessellation": tessellation(),
        "subdivision": subdivision(),
    })
}

/// [`report`] as the text `gfxlab self-check` prints.
#[expect(
    clippy::expect_used,
    reason = "a JSON value of maps, arrays, strings, booleans and numbers always serialises"
)]
pub fn report_text() -> String {
    serde_json::to_string_pretty(&report()).expect("a JSON value serialises")
}

fn to_value(what: &impl serde::Serialize) -> Value {
    serde_json::to_value(what).unwrap_or_else(|e| json!({ "error": e.to_string() }))
}

fn error(e: &impl std::fmt::Display) -> Value {
    json!({ "error": e.to_string() })
}

/// Every preset with each solver and precision, the eye view of the first
/// preset, and the precision sweep.
fn ray() -> Value {
    let mut presets = serde_json::Map::new();
    for preset in ray_sphere::Preset::ALL {
        let query = preset.query();
        let mut answers = serde_json::Map::new();
        for solver in Solver::ALL {
            for precision in Precision::ALL {
                let answer = ray_sphere::intersect(&query, solver, precision)
                    .map_or_else(|e| error(&e), |i| to_value(&i));
                answers.insert(format!("{}-{}", solver.id(), precision.id()), answer);
            }
        }
        presets.insert(preset.id().to_owned(), Value::Object(answers));
    }
    let query = ray_sphere::Preset::OutsideHit.query();
    let light = glam::DVec3::new(-0.4, 0.7, -0.6).normalize();
    let eye_view = render_eye_view(
        &query,
        50f64.to_radians(),
        64,
        48,
        light,
        Solver::Stable,
        Precision::F64,
    )
    .map_or_else(
        |e| error(&e),
        |image| {
            let count = |case| image.samples.iter().filter(|s| s.case == case).count();
            let shade: f64 = image.samples.iter().map(|s| f64::from(s.shade)).sum();
            json!({
                "outside": count(ray_sphere::Case::Outside),
                "inside": count(ray_sphere::Case::Inside),
                "behind": count(ray_sphere::Case::Behind),
                "miss": count(ray_sphere::Case::Miss),
                "shade_sum": shade,
            })
        },
    );
    let sweep = precision_sweep(&[10.0, 100.0, 1_000.0, 4_100.0, 100_000.0]);
    json!({
        "presets": presets,
        "eye_view_64x48": eye_view,
        "precision_sweep": to_value(&sweep),
    })
}

/// Every method planned for each budget, with its counts and error measures.
fn tessellation() -> Value {
    let mut methods = serde_json::Map::new();
    for method in Method::ALL {
        let mut budgets = serde_json::Map::new();
        for budget in BUDGETS {
            let answer = tessellation::plan(method, budget, Fit::Under).map_or_else(
                |e| error(&e),
                |spec| match tessellation::generate(&spec, 1.0) {
                    Ok(mesh) => json!({
                        "spec": spec.label(),
                        "metrics": to_value(&tessellation::metrics(&mesh, 1.0)),
                    }),
                    Err(e) => error(&e),
                },
            );
            budgets.insert(budget.to_string(), answer);
        }
        methods.insert(method.id().to_owned(), Value::Object(budgets));
    }
    Value::Object(methods)
}

/// The cube subdivided by each scheme (and rule set), and the spectrum of
/// each rule set's local subdivision matrix at a few valences.
fn subdivision() -> Value {
    let rule_sets = [
        ("exam", RuleSet::preset(Preset::Exam)),
        ("kobbelt", RuleSet::preset(Preset::Kobbelt { omega: 1.0 })),
    ];
    let cube = gfxlab_core::shapes::cube();
    let mut surfaces = serde_json::Map::new();
    let mut spectra = serde_json::Map::new();
    for (name, rules) in &rule_sets {
        let params = Params {
            scheme: Scheme::Interpolating,
            rules: rules.clone(),
            ..Params::default()
        };
        surfaces.insert(format!("interpolating-{name}"), surface(&cube, &params));
        let mut by_valence = serde_json::Map::new();
        for valence in VALENCES {
            let answer = analyse(valence, &params).map_or_else(
                |e| error(&e),
                |analysis| {
                    let lambdas: Vec<Value> = analysis
                        .spectrum
                        .eigenvalues
                        .iter()
                        .take(6)
                        .map(to_value)
                        .collect();
                    json!({ "lambdas": lambdas, "c1": analysis.c1() })
                },
            );
            by_valence.insert(valence.to_string(), answer);
        }
        spectra.insert((*name).to_owned(), Value::Object(by_valence));
    }
    let catmull_clark = Params {
        scheme: Scheme::CatmullClark,
        ..Params::default()
    };
    surfaces.insert("catmull-clark".to_owned(), surface(&cube, &catmull_clark));
    json!({ "cube": surfaces, "spectra": spectra })
}

/// Counts and moments of each level's positions (their sum and the sum of
/// their squares), which move if any point does.
fn surface(mesh: &gfxlab_core::Mesh, params: &Params) -> Value {
    let levels: Vec<Value> = (1..=LEVELS)
        .map(|level| {
            subdivision::subdivide(mesh, params, level).map_or_else(
                |e| error(&e),
                |result| {
                    let positions = result.mesh.positions();
                    let sum = positions
                        .iter()
                        .fold(glam::DVec3::ZERO, |s, p| s + p.as_dvec3());
                    let squares: f64 = positions
                        .iter()
                        .map(|p| f64::from(p.length_squared()))
                        .sum();
                    json!({
                        "level": level,
                        "vertices": result.mesh.vertex_count(),
                        "faces": result.mesh.face_count(),
                        "position_sum": [sum.x, sum.y, sum.z],
                        "square_sum": squares,
                    })
                },
            )
        })
        .collect();
    Value::Array(levels)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_has_every_topic_and_no_errors() {
        let text = report_text();
        let report: Value = serde_json::from_str(&text).expect("JSON");
        assert_eq!(
            report["ray"]["presets"]
                .as_object()
                .map(serde_json::Map::len),
            Some(6)
        );
        assert_eq!(
            report["tessellation"].as_object().map(serde_json::Map::len),
            Some(9)
        );
        // The numbers the exam states.
        let outside = &report["ray"]["presets"]["outside"]["stable-f64"];
        assert_eq!(outside["roots"], json!([3.0, 7.0]), "{outside}");
        assert_eq!(outside["case"], json!("Outside"));
        let icosa = &report["tessellation"]["icosahedron"]["1000"];
        assert_eq!(icosa["metrics"]["faces"], json!(320), "{icosa}");
        let cube = &report["subdivision"]["cube"]["catmull-clark"][0];
        assert_eq!(cube["faces"], json!(24), "{cube}");
        assert!(!text.contains("\"error\""), "{text}");
    }
}
