//! Practice questions of part (b): `sphere.level`, `sphere.uv` and
//! `sphere.counts`.
//!
//! The working uses [`plan`] (the budget rules of `gfxlab sphere`) and the
//! closed-form counts of [`SphereSpec`]: `F = N0·4ⁿ`, `F = 2m(n − 2)`,
//! `E = 3F/2`, `V = F/2 + 2`.

use rand::Rng;

use super::{Base, MAX_TRIANGLES, Method, SphereSpec, TessError, plan};
use crate::practice::{Difficulty, Draw, Field, Given, Kind, PracticeError, Shape, Solution, Step};
use crate::practice::{Value, value::superscript};

/// Highest split level a `sphere.counts` question may give: `20·4²⁰`
/// triangles is still a whole number that JSON and `f64` hold exactly.
pub const MAX_PRACTICE_LEVEL: u32 = 20;

/// The fields of `sphere.level`.
pub const LEVEL_FIELDS: &[Field] = &[
    Field {
        name: "level",
        shape: Shape::Count,
        label: "level n (largest with N0·4^n ≤ D)",
    },
    Field {
        name: "triangles",
        shape: Shape::Count,
        label: "triangles N0·4^n",
    },
];

/// The fields of `sphere.uv`.
pub const UV_FIELDS: &[Field] = &[
    Field {
        name: "segments",
        shape: Shape::Count,
        label: "segments m = floor(√D)",
    },
    Field {
        name: "rings",
        shape: Shape::Count,
        label: "rings n = 2 + floor(D/2m)",
    },
    Field {
        name: "triangles",
        shape: Shape::Count,
        label: "triangles 2m(n − 2)",
    },
];

/// The fields of `sphere.counts`.
pub const COUNT_FIELDS: &[Field] = &[
    Field {
        name: "vertices",
        shape: Shape::Count,
        label: "vertices V",
    },
    Field {
        name: "edges",
        shape: Shape::Count,
        label: "edges E",
    },
    Field {
        name: "triangles",
        shape: Shape::Count,
        label: "triangles F",
    },
];

/// Refuses a budget above the cap (and, for a UV sphere, below the
/// smallest one), as the sphere topic does.
pub fn validate_budget(kind: Kind, budget: u64) -> Result<(), PracticeError> {
    if budget > MAX_TRIANGLES {
        return Err(PracticeError::new(
            "given.budget",
            TessError::BudgetTooLarge {
                budget,
                maximum: MAX_TRIANGLES,
            }
            .to_string(),
        ));
    }
    let minimum = Method::Uv.min_triangles();
    if kind == Kind::SphereUv && budget < minimum {
        return Err(PracticeError::new(
            "given.budget",
            TessError::BudgetTooSmall {
                method: Method::Uv,
                budget,
                minimum,
            }
            .to_string(),
        ));
    }
    Ok(())
}

/// Refuses a level above [`MAX_PRACTICE_LEVEL`].
pub fn validate_level(level: u32) -> Result<(), PracticeError> {
    if level > MAX_PRACTICE_LEVEL {
        return Err(PracticeError::new(
            "given.level",
            format!("the level must be 0 to {MAX_PRACTICE_LEVEL} (got {level})"),
        ));
    }
    Ok(())
}

/// The `sphere.level` question in words.
pub fn level_prompt(base: Base, budget: u64) -> String {
    format!(
        "A sphere is made from the {base} ({} faces) by 1-to-4 splits. The budget is D = {budget} \
         triangles. Which level n (the number of splits) fits the budget best without going over, \
         and how many triangles does it have? (\"no value\" if even the {base} is over the \
         budget.)",
        base.faces()
    )
}

/// The `sphere.uv` question in words.
pub fn uv_prompt(budget: u64) -> String {
    format!(
        "A latitude/longitude (UV) sphere must have at most D = {budget} triangles. With m = floor(√D) \
         lines of longitude (segments), how many lines of latitude n (rings, counting both poles) \
         fit, and how many triangles does the sphere have?"
    )
}

/// The `sphere.counts` question in words.
pub fn counts_prompt(base: Base, level: u32) -> String {
    format!(
        "The {base} ({} faces) is split 1-to-4 {level} time{}. How many vertices, edges and \
         triangles does the sphere have?",
        base.faces(),
        if level == 1 { "" } else { "s" }
    )
}

/// `N0 = 20, the faces of the icosahedron`.
fn base_step(base: Base) -> Step {
    Step::new(
        "N0",
        format!("N0 = {}, the faces of the {base}", base.faces()),
        Value::Count(base.faces()),
        &[],
    )
}

/// The worked answer of `sphere.level`.
pub fn solve_level(base: Base, budget: u64) -> Result<Solution, PracticeError> {
    let n0 = base.faces();
    let (level, triangles, level_text, count_text) =
        match plan(Method::Split(base), budget, super::Fit::Under) {
            Ok(spec @ SphereSpec::Split { level, .. }) => {
                let f = spec.triangle_count();
                let next = SphereSpec::Split {
                    base,
                    level: level + 1,
                }
                .triangle_count();
                (
                    Value::Count(u64::from(level)),
                    Value::Count(f),
                    format!(
                        "the largest n with N0·4^n ≤ D: {n0}·4{} = {f} ≤ {budget} < {n0}·4{} = \
                         {next}, so n = {level}",
                        superscript(level),
                        superscript(level + 1)
                    ),
                    format!("F = N0·4^n = {n0}·4{} = {f}", superscript(level)),
                )
            }
            Err(TessError::BudgetTooSmall { .. }) => (
                Value::Nothing,
                Value::Nothing,
                format!(
                    "D = {budget} < N0 = {n0}: the {base} itself is over the budget, so no level \
                     fits"
                ),
                "no level, so no triangle count".to_owned(),
            ),
            Ok(_) => {
                return Err(PracticeError::new(
                    "given",
                    "the planner gave a sphere that is not a split",
                ));
            }
            Err(e) => return Err(PracticeError::new("given.budget", e.to_string())),
        };
    Ok(Solution {
        steps: vec![
            base_step(base),
            Step::new(
                "n = floor(log₄(D/N0))",
                level_text,
                level.clone(),
                &["level"],
            ),
            Step::new("F = N0·4^n", count_text, triangles.clone(), &["triangles"]),
        ],
        answer: LEVEL_FIELDS
            .iter()
            .copied()
            .zip([level, triangles])
            .collect(),
    })
}

/// The worked answer of `sphere.uv`.
pub fn solve_uv(budget: u64) -> Result<Solution, PracticeError> {
    let spec = plan(Method::Uv, budget, super::Fit::Under)
        .map_err(|e| PracticeError::new("given.budget", e.to_string()))?;
    let SphereSpec::Uv { rings, segments } = spec else {
        return Err(PracticeError::new(
            "given",
            "the planner gave a sphere that is not a UV sphere",
        ));
    };
    let f = spec.triangle_count();
    let root = budget.isqrt();
    let m_text = if u64::from(segments) == root {
        format!("m = floor(√D) = floor(√{budget}) = {segments}")
    } else {
        format!(
            "m = floor(√D) = floor(√{budget}) = {root}, raised to {segments}, the fewest segments a UV \
             sphere has"
        )
    };
    let quotient = budget as f64 / (2.0 * f64::from(segments));
    Ok(Solution {
        steps: vec![
            Step::new(
                "m = floor(√D)",
                m_text,
                Value::Count(u64::from(segments)),
                &["segments"],
            ),
            Step::new(
                "n = 2 + floor(D/2m)",
                format!(
                    "n = 2 + floor(D/2m) = 2 + floor({budget}/(2·{segments})) = 2 + floor({:.2}…) = {rings}",
                    (quotient * 100.0).floor() / 100.0
                ),
                Value::Count(u64::from(rings)),
                &["rings"],
            ),
            Step::new(
                "F = 2m(n − 2)",
                format!("F = 2m(n − 2) = 2·{segments}·({rings} − 2) = {f} ≤ {budget}"),
                Value::Count(f),
                &["triangles"],
            ),
        ],
        answer: UV_FIELDS
            .iter()
            .copied()
            .zip([
                Value::Count(u64::from(segments)),
                Value::Count(u64::from(rings)),
                Value::Count(f),
            ])
            .collect(),
    })
}

/// The worked answer of `sphere.counts`.
pub fn solve_counts(base: Base, level: u32) -> Solution {
    let spec = SphereSpec::Split { base, level };
    let (f, e, v) = (
        spec.triangle_count(),
        spec.edge_count(),
        spec.vertex_count(),
    );
    Solution {
        steps: vec![
            base_step(base),
            Step::new(
                "F = N0·4^n",
                format!(
                    "F = N0·4^n = {}·4{} = {f}",
                    base.faces(),
                    superscript(level)
                ),
                Value::Count(f),
                &["triangles"],
            ),
            Step::new(
                "E = 3F/2",
                format!("E = 3F/2 = 3·{f}/2 = {e} (each edge borders two triangles)"),
                Value::Count(e),
                &["edges"],
            ),
            Step::new(
                "V = F/2 + 2",
                format!("V = F/2 + 2 = {f}/2 + 2 = {v} (Euler: V − E + F = {v} − {e} + {f} = 2)"),
                Value::Count(v),
                &["vertices"],
            ),
        ],
        answer: COUNT_FIELDS
            .iter()
            .copied()
            .zip([Value::Count(v), Value::Count(e), Value::Count(f)])
            .collect(),
    }
}

/// One of the three bases.
fn draw_base(draw: &mut Draw) -> Base {
    *Base::ALL
        .get(draw.random_range(0..Base::ALL.len()))
        .unwrap_or(&Base::Icosahedron)
}

/// A budget from 10^low to 10^high, evenly spread in its logarithm.
fn draw_log_budget(draw: &mut Draw, low: f64, high: f64) -> u64 {
    10f64.powf(draw.random_range(low..high)).floor() as u64
}

/// A `sphere.level` question. Exam: a budget between ¾ and 4 times
/// `N0·4ⁿ` for n from 1 to 6 (rounded to tens above 100), now and then
/// below `N0`. Harder: any budget from 1 to 10⁷.
pub fn draw_level(difficulty: Difficulty, draw: &mut Draw) -> Given {
    let base = draw_base(draw);
    let budget = match difficulty {
        Difficulty::Exam if draw.random_range(0..16) == 0 => draw.random_range(1..base.faces()),
        Difficulty::Exam => {
            let exact = base.faces() << (2 * draw.random_range(1..=6u32));
            let budget = draw.random_range(exact * 3 / 4..=exact * 4);
            if budget >= 100 {
                budget.div_ceil(10) * 10
            } else {
                budget
            }
        }
        Difficulty::Harder => draw_log_budget(draw, 0.0, 7.0),
    };
    Given::SphereLevel { base, budget }
}

/// A `sphere.uv` question. Exam: a multiple of 50 from 100 to 5000.
/// Harder: any budget from 10 to 10⁷.
pub fn draw_uv(difficulty: Difficulty, draw: &mut Draw) -> Given {
    let budget = match difficulty {
        Difficulty::Exam => 50 * draw.random_range(2..=100u64),
        Difficulty::Harder => draw_log_budget(draw, 1.0, 7.0),
    };
    Given::SphereUv { budget }
}

/// A `sphere.counts` question: level 0–4 for the exam, 0–10 harder.
pub fn draw_counts(difficulty: Difficulty, draw: &mut Draw) -> Given {
    let base = draw_base(draw);
    let level = match difficulty {
        Difficulty::Exam => draw.random_range(0..=4),
        Difficulty::Harder => draw.random_range(0..=10),
    };
    Given::SphereCounts { base, level }
}
