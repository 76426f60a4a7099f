//! Practice questions of part (b): `sphere.level`, `sphere.uv` and
//! `sphere.counts`.
//!
//! The working uses [`plan`] (the budget rules of `gfxlab sphere`) and the
//! closed-form counts of [`SphereSpec`]: `F = N0·4ⁿ`, `F = 2m(n − 2)`,
//! `E = 3F/2`, `V = F/2 + 2`.

use rand::Rng;

use super::{Base, MAX_TRIANGLES, Method, SphereSpec, TessError, plan, uv_rings};
use crate::practice::marking::{Anticipated, Carried, Rework};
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
        marks: 2,
    },
    Field {
        name: "triangles",
        shape: Shape::Count,
        label: "triangles N0·4^n",
        marks: 1,
    },
];

/// The fields of `sphere.uv`.
pub const UV_FIELDS: &[Field] = &[
    Field {
        name: "segments",
        shape: Shape::Count,
        label: "segments m = floor(√D)",
        marks: 1,
    },
    Field {
        name: "rings",
        shape: Shape::Count,
        label: "rings n = 2 + floor(D/2m)",
        marks: 2,
    },
    Field {
        name: "triangles",
        shape: Shape::Count,
        label: "triangles 2m(n − 2)",
        marks: 1,
    },
];

/// The fields of `sphere.counts`.
pub const COUNT_FIELDS: &[Field] = &[
    Field {
        name: "vertices",
        shape: Shape::Count,
        label: "vertices V",
        marks: 1,
    },
    Field {
        name: "edges",
        shape: Shape::Count,
        label: "edges E",
        marks: 1,
    },
    Field {
        name: "triangles",
        shape: Shape::Count,
        label: "triangles F",
        marks: 1,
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

/// `N0·4ⁿ`, or `None` past what a count holds.
fn split_triangles(base: Base, level: u64) -> Option<u64> {
    4u64.checked_pow(u32::try_from(level).ok()?)?
        .checked_mul(base.faces())
}

/// `sphere.level` worked again from the student's level (see
/// [`crate::practice::marking`]): the triangles `N0·4ⁿ` of their `n`.
pub fn rework_level(base: Base, field: &str, carried: &Carried) -> Option<Rework> {
    if field != "triangles" {
        return None;
    }
    match carried.get("level")? {
        Value::Count(n) => split_triangles(base, *n).map(|f| Rework::Value(Value::Count(f))),
        Value::Nothing if carried.working_has("triangles") => Some(Rework::Degenerate(
            "With no level there is no count to work out, where the working has a level, so it \
             earns no follow-through."
                .to_owned(),
        )),
        _ => None,
    }
}

/// `sphere.uv` worked again from the student's segments and rings:
/// `n = 2 + floor(D/2m)` from their `m`, `2m(n − 2)` from their `m` and
/// `n`.
pub fn rework_uv(budget: u64, field: &str, carried: &Carried) -> Option<Rework> {
    let m = carried.count("segments")?;
    if m == 0 {
        return Some(Rework::Degenerate(
            "With m = 0 segments there is no sphere to count, so the later steps earn no \
             follow-through."
                .to_owned(),
        ));
    }
    let value = match field {
        "rings" => uv_rings(budget, m),
        "triangles" => {
            let n = carried.count("rings")?;
            if n < 3 {
                return Some(Rework::Degenerate(
                    "With fewer than 3 rings (the two poles and one between) there are no \
                     triangles to count, so it earns no follow-through."
                        .to_owned(),
                ));
            }
            2u64.checked_mul(m)?.checked_mul(n - 2)?
        }
        _ => return None,
    };
    Some(Rework::Value(Value::Count(value)))
}

/// `sphere.counts` worked again from the student's triangle count: `E =
/// 3F/2` and `V = F/2 + 2` from their `F`.
pub fn rework_counts(field: &str, carried: &Carried) -> Option<Rework> {
    if !matches!(field, "edges" | "vertices") {
        return None;
    }
    let f = carried.count("triangles")?;
    if f % 2 == 1 {
        return Some(Rework::Degenerate(
            "A closed triangle mesh has an even number of triangles (3F/2 edges must be whole), \
             so an odd F earns no follow-through."
                .to_owned(),
        ));
    }
    let value = if field == "edges" {
        f.checked_mul(3)? / 2
    } else {
        f / 2 + 2
    };
    Some(Rework::Value(Value::Count(value)))
}

/// The common slips of `sphere.level`: one level too many or too few.
pub fn level_mistakes(base: Base, carried: &Carried) -> Vec<Anticipated> {
    let Some(Value::Count(n)) = carried.working("level") else {
        return Vec::new();
    };
    let mut slips = vec![Anticipated::new(
        "sphere.level_off_by_one",
        "level",
        Value::Count(n + 1),
        format!(
            "n is the largest level with N0·4^n ≤ D: level {} has {} triangles, over the budget.",
            n + 1,
            split_triangles(base, n + 1).map_or("too many".to_owned(), |f| f.to_string())
        ),
    )];
    if *n > 0 {
        slips.push(Anticipated::new(
            "sphere.level_off_by_one",
            "level",
            Value::Count(n - 1),
            format!(
                "n is the largest level with N0·4^n ≤ D: level {n} still fits, so {} leaves a \
                 level unused.",
                n - 1
            ),
        ));
    }
    slips
}

/// The common slips of `sphere.uv` (on the student's own `m` and `n`):
/// `m(n − 2)` (the quads not split), `2mn` (the poles as bands of quads),
/// `n = floor(D/2m)` (the poles not counted).
pub fn uv_mistakes(budget: u64, carried: &Carried) -> Vec<Anticipated> {
    let mut slips = Vec::new();
    let Some(m) = carried.count("segments").filter(|m| *m > 0) else {
        return slips;
    };
    slips.push(Anticipated::new(
        "sphere.uv_rings_poles",
        "rings",
        Value::Count(budget / (2 * m)),
        "n counts both poles: the bands of quads between them number n − 2, so n = 2 + \
         floor(D/2m).",
    ));
    if let Some(n) = carried.count("rings").filter(|n| *n >= 2) {
        if let Some(f) = m.checked_mul(n - 2) {
            slips.push(Anticipated::new(
                "sphere.uv_factor",
                "triangles",
                Value::Count(f),
                "Each of the m(n − 2) faces between the rings gives two triangles (the caps' \
                 fans count the same way): F = 2m(n − 2).",
            ));
        }
        if let Some(f) = m.checked_mul(n).and_then(|x| x.checked_mul(2)) {
            slips.push(Anticipated::new(
                "sphere.uv_poles",
                "triangles",
                Value::Count(f),
                "The poles are points, not rings of quads: n rings bound n − 2 bands, so F = \
                 2m(n − 2), not 2mn.",
            ));
        }
    }
    slips
}

/// The common slips of `sphere.counts` (on the student's own `F`): `E =
/// 3F` (each edge counted by both its triangles), `V = F/2` (Euler's 2
/// dropped).
pub fn counts_mistakes(carried: &Carried) -> Vec<Anticipated> {
    let Some(f) = carried.count("triangles") else {
        return Vec::new();
    };
    let mut slips = Vec::new();
    if let Some(e) = f.checked_mul(3) {
        slips.push(Anticipated::new(
            "sphere.edges_not_halved",
            "edges",
            Value::Count(e),
            "Each triangle has 3 edges but each edge borders two triangles: E = 3F/2.",
        ));
    }
    slips.push(Anticipated::new(
        "sphere.vertices_euler",
        "vertices",
        Value::Count(f / 2),
        "Euler's formula V − E + F = 2 with E = 3F/2 gives V = F/2 + 2: the 2 matters.",
    ));
    slips
}
