//! Practice questions of part (a): `ray.solve`, a ray against a sphere.
//!
//! The working is the exam's: `a`, `b`, `c`, the discriminant, the sorted
//! roots, the case, the hit point and the normal, each computed by
//! [`intersect`] (the stable solver in `f64`, which agrees with the
//! textbook formula in exact arithmetic) and [`exam_normal`].

use glam::DVec3;

use super::{Case, Precision, Quadratic, RayError, RaySphereQuery, Solver, exam_normal, intersect};
use crate::practice::marking::{Anticipated, Carried, Rework};
use crate::practice::value::{format_number, format_vector};
use crate::practice::{Difficulty, Draw, Field, PracticeError, Shape, Solution, Step, Value};
use crate::practice::{draw_number, draw_vector};

/// The case names a student may give.
pub const CASE_NAMES: &[&str] = &["miss", "behind", "outside", "inside"];

/// The fields of `ray.solve`, in the order the question asks them.
pub const FIELDS: &[Field] = &[
    Field {
        name: "a",
        shape: Shape::Number,
        label: "a = D·D",
        marks: 1,
    },
    Field {
        name: "b",
        shape: Shape::Number,
        label: "b = 2(E − C)·D",
        marks: 2,
    },
    Field {
        name: "c",
        shape: Shape::Number,
        label: "c = |E − C|² − r²",
        marks: 2,
    },
    Field {
        name: "discriminant",
        shape: Shape::Number,
        label: "discriminant b² − 4ac",
        marks: 1,
    },
    Field {
        name: "t1",
        shape: Shape::Number,
        label: "t1, the smaller root",
        marks: 1,
    },
    Field {
        name: "t2",
        shape: Shape::Number,
        label: "t2, the larger root",
        marks: 1,
    },
    Field {
        name: "case",
        shape: Shape::Name(CASE_NAMES),
        label: "case",
        marks: 1,
    },
    Field {
        name: "point",
        shape: Shape::Point,
        label: "hit point P",
        marks: 2,
    },
    Field {
        name: "normal",
        shape: Shape::Direction,
        label: "normal N (any positive multiple)",
        marks: 2,
    },
];

/// Refuses what the ray topic refuses when typed, naming the field of
/// `given`.
pub fn validate(query: &RaySphereQuery) -> Result<(), PracticeError> {
    query.validate().map_err(|e| {
        let at = match e {
            RayError::NonFinite { what: "eye point" } => "given.eye",
            RayError::NonFinite { what: "centre" } => "given.center",
            RayError::NonFinite { what: "radius" } | RayError::NonPositiveRadius { .. } => {
                "given.radius"
            }
            _ => "given.dir",
        };
        PracticeError::new(at, e.to_string())
    })
}

/// The question in words.
pub fn prompt(q: &RaySphereQuery) -> String {
    format!(
        "A ray starts at the eye E = {} with direction D = {}. A sphere has centre C = {} and \
         radius r = {}. Find a, b and c of a t² + b t + c = 0, the discriminant b² − 4ac, the \
         roots t1 ≤ t2, the case (miss, behind, outside or inside), the hit point P and the \
         normal N the exam's algorithm gives (\"no value\" where there is none).",
        vec3(q.eye),
        vec3(q.direction),
        vec3(q.centre),
        format_number(q.radius)
    )
}

/// `(x, y, z)`.
fn vec3(v: DVec3) -> String {
    format_vector(v.to_array())
}

/// A number, in brackets when negative, for substituting into a formula.
fn sub(x: f64) -> String {
    let text = format_number(x);
    if x < 0.0 { format!("({text})") } else { text }
}

/// The worked answer.
pub fn solve(q: &RaySphereQuery) -> Result<Solution, PracticeError> {
    let found = intersect(q, Solver::Stable, Precision::F64)
        .map_err(|e| PracticeError::new("given", e.to_string()))?;
    let quad = found.quadratic;
    let (a, b, c, disc) = (quad.a, quad.b, quad.c, quad.discriminant);
    let f = q.eye - q.centre;
    let mut steps = vec![
        Step::new(
            "a = D·D",
            format!(
                "a = D·D = {}·{} = {}",
                vec3(q.direction),
                vec3(q.direction),
                format_number(a)
            ),
            Value::Number(a),
            &["a"],
        ),
        Step::new(
            "b = 2(E − C)·D",
            format!(
                "b = 2(E − C)·D = 2 {}·{} = {}",
                vec3(f),
                vec3(q.direction),
                format_number(b)
            ),
            Value::Number(b),
            &["b"],
        ),
        Step::new(
            "c = |E − C|² − r²",
            format!(
                "c = |E − C|² − r² = |{}|² − {}² = {}",
                vec3(f),
                format_number(q.radius),
                format_number(c)
            ),
            Value::Number(c),
            &["c"],
        ),
        Step::new(
            "b² − 4ac",
            format!(
                "b² − 4ac = {}² − 4·{}·{} = {}{}",
                sub(b),
                format_number(a),
                sub(c),
                format_number(disc),
                if disc < 0.0 {
                    ": negative, so there are no real roots"
                } else if disc == 0.0 {
                    ": zero, a double root (the ray grazes the sphere)"
                } else {
                    ""
                }
            ),
            Value::Number(disc),
            &["discriminant"],
        ),
    ];
    let (t1, t2) = if let Some((t1, t2)) = found.roots {
        {
            let root = |name: &'static str, sign: &str, t: f64| {
                Step::new(
                    format!("{name} = (−b {sign} √(b² − 4ac))/2a"),
                    format!(
                        "{name} = (−b {sign} √(b² − 4ac))/2a = ({} {sign} √{})/(2·{}) = {}",
                        format_number(-b),
                        format_number(disc),
                        format_number(a),
                        format_number(t)
                    ),
                    Value::Number(t),
                    &[name],
                )
            };
            steps.push(root("t1", "−", t1));
            steps.push(root("t2", "+", t2));
            (Value::Number(t1), Value::Number(t2))
        }
    } else {
        {
            for name in ["t1", "t2"] {
                steps.push(Step::new(
                    format!("{name} = (−b ± √(b² − 4ac))/2a"),
                    format!("b² − 4ac < 0: no real roots, so {name} has no value"),
                    Value::Nothing,
                    &[name],
                ));
            }
            (Value::Nothing, Value::Nothing)
        }
    };
    let case = found.case;
    let why = match (case, found.roots) {
        (Case::Miss, _) | (_, None) => "no real roots".to_owned(),
        (Case::Behind, Some((t1, t2))) => format!(
            "t1 = {} ≤ t2 = {} < 0",
            format_number(t1),
            format_number(t2)
        ),
        (Case::Outside, Some((t1, t2))) => format!(
            "0 ≤ t1 = {} ≤ t2 = {}",
            format_number(t1),
            format_number(t2)
        ),
        (Case::Inside, Some((t1, t2))) => format!(
            "t1 = {} < 0 ≤ t2 = {}",
            format_number(t1),
            format_number(t2)
        ),
    };
    steps.push(Step::new(
        "the case from the signs of t1 and t2",
        format!("{why}: {}. {}", case.id(), case.describe()),
        Value::Name(case.id().to_owned()),
        &["case"],
    ));
    let (point, normal) = if let Some(hit) = found.hit {
        {
            let outside = case == Case::Outside;
            let root = if outside { "t1" } else { "t2" };
            let normal = exam_normal(q, hit.point, outside);
            steps.push(Step::new(
                format!("P = E + {root}·D"),
                format!(
                    "P = E + {root}·D = {} + {}·{} = {}",
                    vec3(q.eye),
                    sub(hit.t),
                    vec3(q.direction),
                    vec3(hit.point)
                ),
                Value::Vector(hit.point.to_array()),
                &["point"],
            ));
            let (formula, a, b, facing) = if outside {
                ("N = P − C", hit.point, q.centre, "outward")
            } else {
                ("N = C − P", q.centre, hit.point, "inward, facing the eye")
            };
            steps.push(Step::new(
                formula,
                format!(
                    "{formula} = {} − {} = {} ({facing}; any positive multiple points the same way)",
                    vec3(a),
                    vec3(b),
                    vec3(normal)
                ),
                Value::Vector(normal.to_array()),
                &["normal"],
            ));
            (
                Value::Vector(hit.point.to_array()),
                Value::Vector(normal.to_array()),
            )
        }
    } else {
        {
            steps.push(Step::new(
                "P = E + t·D",
                format!("{}: the ray hits nothing, so there is no point", case.id()),
                Value::Nothing,
                &["point"],
            ));
            steps.push(Step::new(
                "N = P − C outside, C − P inside",
                "no hit, so there is no normal",
                Value::Nothing,
                &["normal"],
            ));
            (Value::Nothing, Value::Nothing)
        }
    };
    // In the order of FIELDS: a, b, c, discriminant, t1, t2, case, point, normal.
    let values = [
        Value::Number(a),
        Value::Number(b),
        Value::Number(c),
        Value::Number(disc),
        t1,
        t2,
        Value::Name(case.id().to_owned()),
        point,
        normal,
    ];
    let answer = FIELDS.iter().copied().zip(values).collect();
    Ok(Solution { answer, steps })
}

/// Tries of the draw before it gives a fixed scene of the case (never
/// reached in practice: about one exam draw in 300 is an inside hit).
const MAX_TRIES: usize = 200_000;

/// A ray and a sphere drawn at `difficulty`, each of the four cases equally
/// likely. For the exam: whole numbers (eye within ±6, direction within ±2,
/// centre within ±3, radius 1–5) with a perfect-square discriminant and
/// roots that are whole or halves. Harder: two decimals (eye and centre
/// within ±10, direction within ±3, radius 0.5–5).
pub fn draw(difficulty: Difficulty, draw: &mut Draw) -> RaySphereQuery {
    use rand::Rng;
    let case = *CASES
        .get(draw.random_range(0..CASES.len()))
        .unwrap_or(&Case::Outside);
    for _ in 0..MAX_TRIES {
        let query = match difficulty {
            Difficulty::Exam => RaySphereQuery {
                eye: draw_vector(difficulty, draw, -6, 6),
                direction: draw_vector(difficulty, draw, -2, 2),
                centre: draw_vector(difficulty, draw, -3, 3),
                radius: draw_number(difficulty, draw, 1, 5),
            },
            Difficulty::Harder => RaySphereQuery {
                eye: draw_vector(difficulty, draw, -10, 10),
                direction: draw_vector(difficulty, draw, -3, 3),
                centre: draw_vector(difficulty, draw, -10, 10),
                radius: draw_number(difficulty, draw, 1, 10) / 2.0,
            },
        };
        if query.validate().is_err() {
            continue;
        }
        let Ok(found) = intersect(&query, Solver::Stable, Precision::F64) else {
            continue;
        };
        // An eye on the sphere itself (c = 0) is left out: a root of 0 is
        // a corner case, not an exam question.
        let on_sphere = found.quadratic.c == 0.0;
        if found.case == case
            && !on_sphere
            && (difficulty == Difficulty::Harder || by_hand(&found.quadratic))
        {
            return query;
        }
    }
    fallback(case)
}

/// The four cases, in the exam's order.
const CASES: [Case; 4] = Case::ALL;

/// The quadratic of a whole-number scene, as the solver gave it (exact in
/// `f64` for numbers this small), has a perfect-square discriminant and
/// roots that are whole numbers or halves (`−b ± √disc` divisible by `a`),
/// or no roots at all.
fn by_hand(quadratic: &Quadratic) -> bool {
    let Quadratic {
        a, b, discriminant, ..
    } = *quadratic;
    if discriminant < 0.0 {
        return true;
    }
    let s = discriminant.sqrt();
    s.fract() == 0.0 && ((-b - s) % a) == 0.0 && ((-b + s) % a) == 0.0
}

/// A fixed scene of `case`, along the z axis.
fn fallback(case: Case) -> RaySphereQuery {
    let (eye, dz) = match case {
        Case::Miss => (DVec3::new(4.0, 0.0, -5.0), 1.0),
        Case::Behind => (DVec3::new(0.0, 0.0, -5.0), -1.0),
        Case::Outside => (DVec3::new(0.0, 0.0, -5.0), 1.0),
        Case::Inside => (DVec3::new(0.0, 0.0, 1.0), 1.0),
    };
    RaySphereQuery {
        eye,
        direction: DVec3::new(0.0, 0.0, dz),
        centre: DVec3::ZERO,
        radius: 3.0,
    }
}

/// `E + t·D`.
fn along(q: &RaySphereQuery, t: f64) -> Value {
    Value::Vector((q.eye + t * q.direction).to_array())
}

/// The roots `(−b ± √disc)/(2a)` sorted, from the student's `a`, `b` and
/// discriminant (`None` for a negative discriminant).
fn roots_from(a: f64, b: f64, disc: f64) -> Option<(f64, f64)> {
    if disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    let (r1, r2) = ((-b - s) / (2.0 * a), (-b + s) / (2.0 * a));
    Some((r1.min(r2), r1.max(r2)))
}

/// Field `field` of `ray.solve` worked again from the student's own
/// earlier values (see [`crate::practice::marking`]): the discriminant
/// from their a, b, c; the roots from their a, b and discriminant; the
/// case from their roots; the point from their case and roots; the normal
/// from their case and point. A value that leaves no work — a = 0 (no
/// quadratic), c = 0 (the eye on the sphere, a root of 0), no roots, no
/// case with a hit, where the working has them — earns no follow-through.
pub fn rework(q: &RaySphereQuery, field: &str, carried: &Carried) -> Option<Rework> {
    let degenerate = |why: &str| Some(Rework::Degenerate(why.to_owned()));
    let quadratic = || -> Option<Result<(f64, f64, f64), Rework>> {
        let (a, b, c) = (
            carried.number("a")?,
            carried.number("b")?,
            carried.number("c")?,
        );
        if a == 0.0 {
            return Some(Err(Rework::Degenerate(
                "With a = 0 there is no quadratic left to solve (a = D·D is never 0 for a ray), \
                 so the later steps earn no follow-through."
                    .to_owned(),
            )));
        }
        let working_off_sphere = carried
            .working("c")
            .is_some_and(|w| *w != Value::Number(0.0));
        if c == 0.0 && working_off_sphere {
            return Some(Err(Rework::Degenerate(
                "With c = 0 the eye would be on the sphere and a root is simply 0, so the later \
                 steps earn no follow-through."
                    .to_owned(),
            )));
        }
        Some(Ok((a, b, c)))
    };
    let no_roots = "Your discriminant is negative, which leaves no roots to find where the \
                    working has two, so the later steps earn no follow-through.";
    let no_hit = "Your case has no hit, which leaves nothing to find where the working has a hit \
                  point, so it earns no follow-through.";
    match field {
        "discriminant" => match quadratic()? {
            Ok((a, b, c)) => Some(Rework::Value(Value::Number(b * b - 4.0 * a * c))),
            Err(why) => Some(why),
        },
        "t1" | "t2" => {
            let (a, b, _) = match quadratic()? {
                Ok(abc) => abc,
                Err(why) => return Some(why),
            };
            let disc = carried.number("discriminant")?;
            match roots_from(a, b, disc) {
                None if carried.working_has(field) => degenerate(no_roots),
                None => Some(Rework::Value(Value::Nothing)),
                Some((t1, t2)) => Some(Rework::Value(Value::Number(if field == "t1" {
                    t1
                } else {
                    t2
                }))),
            }
        }
        "case" => {
            let roots = match (carried.get("t1")?, carried.get("t2")?) {
                (Value::Number(t1), Value::Number(t2)) => Some((t1.min(*t2), t1.max(*t2))),
                (Value::Nothing, Value::Nothing) => None,
                _ => return None,
            };
            let working_roots = carried.working_has("t1");
            if roots.is_none() && working_roots {
                return degenerate(
                    "With no roots the case can only be a miss, where the working has roots, so \
                     it earns no follow-through.",
                );
            }
            Some(Rework::Value(Value::Name(
                super::classify(roots).id().to_owned(),
            )))
        }
        "point" => {
            let t = match carried.name("case")? {
                "outside" => carried.number("t1")?,
                "inside" => carried.number("t2")?,
                _ if carried.working_has("point") => return degenerate(no_hit),
                _ => return Some(Rework::Value(Value::Nothing)),
            };
            Some(Rework::Value(along(q, t)))
        }
        "normal" => {
            let p = DVec3::from_array(match carried.name("case")? {
                "outside" | "inside" => carried.vector("point")?,
                _ if carried.working_has("normal") => return degenerate(no_hit),
                _ => return Some(Rework::Value(Value::Nothing)),
            });
            let n = if carried.name("case")? == "outside" {
                p - q.centre
            } else {
                q.centre - p
            };
            Some(Rework::Value(Value::Vector(n.to_array())))
        }
        _ => None,
    }
}

/// The common slips of `ray.solve`, worked out for `q` (the later ones on
/// the student's own earlier values in `carried`).
pub fn mistakes(q: &RaySphereQuery, carried: &Carried) -> Vec<Anticipated> {
    let f = q.eye - q.centre;
    let b = 2.0 * f.dot(q.direction);
    let mut slips = vec![
        Anticipated::new(
            "ray.b_sign",
            "b",
            Value::Number(-b),
            "b = 2(E − C)·D, from the ray's start minus the centre: C − E flips b's sign (and the \
             signs of the roots).",
        ),
        Anticipated::new(
            "ray.b_factor",
            "b",
            Value::Number(b / 2.0),
            "b = 2(E − C)·D: the 2 comes from expanding |E − C + tD|², so b is twice (E − C)·D.",
        ),
        Anticipated::new(
            "ray.c_radius",
            "c",
            Value::Number(f.dot(f) - q.radius),
            "c = |E − C|² − r²: it subtracts the radius squared, not the radius.",
        ),
    ];
    if let (Some(a), Some(b), Some(disc)) = (
        carried.number("a"),
        carried.number("b"),
        carried.number("discriminant"),
    ) && disc >= 0.0
        && a != 0.0
    {
        let s = disc.sqrt();
        let (r1, r2) = ((-b - s) / a, (-b + s) / a);
        for (field, t) in [("t1", r1.min(r2)), ("t2", r1.max(r2))] {
            slips.push(Anticipated::new(
                "ray.roots_over_a",
                field,
                Value::Number(t),
                "The roots are (−b ± √(b² − 4ac))/2a: the division is by 2a, not a.",
            ));
        }
        if let Some((t1, t2)) = roots_from(a, b, disc) {
            for (field, t) in [("t1", t2), ("t2", t1)] {
                slips.push(Anticipated::new(
                    "ray.roots_unsorted",
                    field,
                    Value::Number(t),
                    "Sort the roots: t1 is the smaller and t2 the larger (t1 ≤ t2), which the \
                     case and the hit point rely on.",
                ));
            }
        }
    }
    let (t1, t2) = (carried.number("t1"), carried.number("t2"));
    match carried.name("case") {
        Some("outside") => {
            if let Some(t2) = t2 {
                slips.push(Anticipated::new(
                    "ray.root_choice",
                    "point",
                    along(q, t2),
                    "From outside, the ray meets the sphere first at the smaller root: P = E + \
                     t1·D (E + t2·D is where it leaves).",
                ));
            }
        }
        Some("inside") => {
            if let Some(t1) = t1 {
                slips.push(Anticipated::new(
                    "ray.root_choice",
                    "point",
                    along(q, t1),
                    "From inside, t1 < 0 is behind the eye: the hit ahead is P = E + t2·D.",
                ));
            }
            if let Some(p) = carried.vector("point") {
                let outward = DVec3::from_array(p) - q.centre;
                slips.push(Anticipated::new(
                    "ray.normal_inside",
                    "normal",
                    Value::Vector(outward.to_array()),
                    "With the eye inside, the normal faces the eye: N = C − P, not the outward \
                     P − C.",
                ));
            }
        }
        _ => {}
    }
    if carried.working("case") == Some(&Value::Name(Case::Behind.id().to_owned())) {
        let behind = "Both roots are negative: the sphere is behind the eye and a ray only goes \
                      forward (t ≥ 0), so there is no hit.";
        for t in [t1, t2].into_iter().flatten() {
            slips.push(Anticipated::new(
                "ray.behind_hit",
                "point",
                along(q, t),
                behind,
            ));
        }
        for case in [Case::Outside, Case::Inside] {
            slips.push(Anticipated::new(
                "ray.behind_hit",
                "case",
                Value::Name(case.id().to_owned()),
                behind,
            ));
        }
    }
    slips
}
