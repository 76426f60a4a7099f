//! Practice questions of part (c): `subdivision.edge_point`,
//! `subdivision.face_point` and `subdivision.ev_weights`.
//!
//! The working uses the exam's weights as [`FourPoint`] defines them (the
//! 4-point rule with `w = 1/16` and its tensor-product face) and the exam's
//! extraordinary-vertex proposal [`exam_rule`].

use glam::DVec3;
use rand::Rng;

use super::DEFAULT_TENSION;
use super::rules::{MAX_RULE_VALENCE, ValenceRule, by_share, exam_rule};
use super::weights::FourPoint;
use crate::practice::value::{format_number, format_vector};
use crate::practice::{Difficulty, Draw, Field, PracticeError, Shape, Solution, Step, Value};
use crate::practice::{draw_number, draw_vector};

/// The field of `subdivision.edge_point` and `subdivision.face_point`.
pub const POINT_FIELDS: &[Field] = &[Field {
    name: "point",
    shape: Shape::Point,
    label: "new point",
}];

/// The field of `subdivision.ev_weights`.
pub const WEIGHT_FIELDS: &[Field] = &[Field {
    name: "weights",
    shape: Shape::List,
    label: "weights on q1 … q(v−1)",
}];

/// The valences a drawn `subdivision.ev_weights` question asks about.
pub const DRAWN_VALENCES: [usize; 5] = [3, 5, 6, 7, 8];

/// The exam's 4-point rule, `w = 1/16`.
fn rule() -> FourPoint {
    FourPoint::new(DEFAULT_TENSION)
}

/// `Σ wᵢ Pᵢ`: the 4-point rule's weights applied to four points.
fn apply(points: &[DVec3; 4]) -> DVec3 {
    rule()
        .weights()
        .iter()
        .zip(points)
        .map(|(w, p)| *w * *p)
        .sum()
}

/// Refuses a valence outside 3 to [`MAX_RULE_VALENCE`].
pub fn validate(valence: usize) -> Result<(), PracticeError> {
    if (3..=MAX_RULE_VALENCE).contains(&valence) {
        Ok(())
    } else {
        Err(PracticeError::new(
            "given.valence",
            format!("the valence must be 3 to {MAX_RULE_VALENCE} (got {valence})"),
        ))
    }
}

/// `(x, y, z)`.
fn vec3(v: DVec3) -> String {
    format_vector(v.to_array())
}

/// The `subdivision.edge_point` question in words.
pub fn edge_prompt(points: &[DVec3; 4]) -> String {
    let [p0, p1, p2, p3] = points.map(vec3);
    format!(
        "Four points lie in order along a line of a quad net: P0 = {p0}, P1 = {p1}, P2 = {p2}, \
         P3 = {p3}. Where is the new edge point between P1 and P2 by the interpolating 4-point \
         rule with w = 1/16?"
    )
}

/// The `subdivision.face_point` question in words.
pub fn face_prompt(grid: &[[DVec3; 4]; 4]) -> String {
    let rows: Vec<String> = grid
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let points: Vec<String> = row.iter().map(|p| vec3(*p)).collect();
            format!("row {i}: {}", points.join(", "))
        })
        .collect();
    format!(
        "A regular quad net has these 4×4 points around a face (its corners are rows 1–2, \
         columns 1–2): {}. Where is the new face point by the tensor product of the 4-point rule \
         (w = 1/16)?",
        rows.join("; ")
    )
}

/// The `subdivision.ev_weights` question in words.
pub fn weights_prompt(valence: usize) -> String {
    format!(
        "At a regular vertex p the new edge point towards q0 gives the vertex straight on beyond \
         p the weight −1/16. At an extraordinary vertex of valence {valence} that vertex is \
         missing. By the exam's proposal, what weight does the edge point give each of p's other \
         neighbours q1 … q{}, in ring order starting next to q0?",
        valence - 1
    )
}

/// The worked answer of `subdivision.edge_point`.
pub fn solve_edge(points: &[DVec3; 4]) -> Solution {
    let r = rule();
    let [p0, p1, p2, p3] = *points;
    let point = apply(points);
    let (inner, outer) = (format_number(r.inner), format_number(-r.outer));
    Solution {
        steps: vec![
            Step::new(
                "P1 + P2",
                format!("P1 + P2 = {} + {} = {}", vec3(p1), vec3(p2), vec3(p1 + p2)),
                Value::Vector((p1 + p2).to_array()),
                &[],
            ),
            Step::new(
                "P0 + P3",
                format!("P0 + P3 = {} + {} = {}", vec3(p0), vec3(p3), vec3(p0 + p3)),
                Value::Vector((p0 + p3).to_array()),
                &[],
            ),
            Step::new(
                "P = (½ + w)(P1 + P2) − w(P0 + P3)",
                format!(
                    "P = (½ + w)(P1 + P2) − w(P0 + P3) = {inner}·{} − {outer}·{} = {}",
                    vec3(p1 + p2),
                    vec3(p0 + p3),
                    vec3(point)
                ),
                Value::Vector(point.to_array()),
                &["point"],
            ),
        ],
        answer: POINT_FIELDS
            .iter()
            .copied()
            .zip([Value::Vector(point.to_array())])
            .collect(),
    }
}

/// The worked answer of `subdivision.face_point`: the rule along each row,
/// then along the column of the four row points.
pub fn solve_face(grid: &[[DVec3; 4]; 4]) -> Solution {
    let r = rule();
    let face = r.face();
    let rows = grid.map(|row| apply(&row));
    let point = apply(&rows);
    let mut steps = vec![Step::new(
        "the tensor product of the 4-point rule",
        format!(
            "The weights are w_i·w_j with w = ({}): {} on the face's 4 corners, {} on the 8 points \
             beside them, {} on the 4 diagonally beyond. The same as the rule along each row, \
             then along the four row points.",
            r.weights().map(format_number).join(", "),
            format_number(face.corner),
            format_number(face.side),
            format_number(face.diagonal)
        ),
        Value::List(vec![face.corner, face.side, face.diagonal]),
        &[],
    )];
    for (i, (row, result)) in grid.iter().zip(rows).enumerate() {
        steps.push(Step::new(
            format!("R{i}, the rule along row {i}"),
            format!(
                "R{i} = {}·({} + {}) − {}·({} + {}) = {}",
                format_number(r.inner),
                vec3(row[1]),
                vec3(row[2]),
                format_number(-r.outer),
                vec3(row[0]),
                vec3(row[3]),
                vec3(result)
            ),
            Value::Vector(result.to_array()),
            &[],
        ));
    }
    let [r0, r1, r2, r3] = rows;
    steps.push(Step::new(
        "F = (½ + w)(R1 + R2) − w(R0 + R3)",
        format!(
            "F = (½ + w)(R1 + R2) − w(R0 + R3) = {}·{} − {}·{} = {}",
            format_number(r.inner),
            vec3(r1 + r2),
            format_number(-r.outer),
            vec3(r0 + r3),
            vec3(point)
        ),
        Value::Vector(point.to_array()),
        &["point"],
    ));
    Solution {
        steps,
        answer: POINT_FIELDS
            .iter()
            .copied()
            .zip([Value::Vector(point.to_array())])
            .collect(),
    }
}

/// The worked answer of `subdivision.ev_weights`: the exam's share of the
/// missing vertex's `−w` for each of `q1 … q(v−1)`.
pub fn solve_weights(valence: usize) -> Solution {
    let outer = rule().outer;
    let shares = exam_rule(valence, 1.0).straight.q;
    let weights: Vec<f64> = shares.iter().skip(1).map(|s| s * outer).collect();
    let w = format_number(outer);
    let spread = if valence == 3 {
        format!(
            "At valence 3 no neighbour is far from the edge: q1 and q2 share {w}, {} each",
            format_number(outer / 2.0)
        )
    } else {
        format!(
            "q1 and q{} lie beside the edge and get 0; the v − 3 = {} others share {w}: ({w})/{} = {} \
             each",
            valence - 1,
            valence - 3,
            valence - 3,
            format_number(outer / (valence - 3) as f64)
        )
    };
    let listed = weights
        .iter()
        .enumerate()
        .map(|(i, x)| format!("q{}: {}", i + 1, format_number(*x)))
        .collect::<Vec<_>>()
        .join(", ");
    Solution {
        steps: vec![
            Step::new(
                "the missing vertex's weight −w",
                format!(
                    "The regular edge rule gives the vertex straight on beyond p the weight −w = \
                     {w}. At valence {valence} there is no such vertex, so its {w} is shared among \
                     p's other neighbours."
                ),
                Value::Number(outer),
                &[],
            ),
            Step::new(
                "zero beside the edge, −1/(16(v − 3)) to the rest",
                format!(
                    "{spread}. In ring order: {listed}. They sum to {}, so the rule stays affine.",
                    format_number(weights.iter().sum())
                ),
                Value::List(weights.clone()),
                &["weights"],
            ),
        ],
        answer: WEIGHT_FIELDS
            .iter()
            .copied()
            .zip([Value::List(weights)])
            .collect(),
    }
}

/// The rule a `subdivision.ev_weights` answer stands for, so a view can
/// subdivide with it beside the exam's: the exam's layout at `valence`
/// (see [`exam_rule`]) with the answer's weights on `q1 … q(v−1)` in place
/// of the exam's (`q0` gets none), on the diagonal neighbours alike. The
/// answer's weights are shares of the missing vertex's `−w`, so each is
/// divided by `−w` to give the share of the stencil.
///
/// # Errors
/// A valence outside 3 to [`MAX_RULE_VALENCE`], or a list that is not
/// `valence − 1` finite weights.
pub fn rule_from_weights(valence: usize, weights: &[f64]) -> Result<ValenceRule, PracticeError> {
    validate(valence)?;
    if weights.len() + 1 != valence || weights.iter().any(|w| !w.is_finite()) {
        return Err(PracticeError::new(
            "weights",
            format!(
                "valence {valence} needs {} finite weights, one for each of q1 … q{}",
                valence - 1,
                valence - 1
            ),
        ));
    }
    let outer = rule().outer;
    Ok(by_share(valence, |i| {
        i.checked_sub(1)
            .and_then(|k| weights.get(k))
            .map_or(0.0, |w| w / outer)
    }))
}

/// Four points along a line of the net. Exam: `(i, yᵢ, zᵢ)` with whole
/// `yᵢ, zᵢ` within ±3. Harder: `i` along x plus any offset within ±2.
pub fn draw_edge(difficulty: Difficulty, draw: &mut Draw) -> [DVec3; 4] {
    let mut points = [DVec3::ZERO; 4];
    for (i, p) in points.iter_mut().enumerate() {
        let offset = match difficulty {
            Difficulty::Exam => DVec3::new(
                0.0,
                draw_number(difficulty, draw, -3, 3),
                draw_number(difficulty, draw, -3, 3),
            ),
            Difficulty::Harder => draw_vector(difficulty, draw, -2, 2),
        };
        *p = DVec3::new(i as f64, 0.0, 0.0) + offset;
    }
    points
}

/// The 4×4 points around a face: `(j, hᵢⱼ, i)` with a whole height within
/// ±2 for the exam; harder, any height within ±3 and the grid jittered by
/// up to 0.3.
pub fn draw_face(difficulty: Difficulty, draw: &mut Draw) -> [[DVec3; 4]; 4] {
    let mut grid = [[DVec3::ZERO; 4]; 4];
    for (i, row) in grid.iter_mut().enumerate() {
        for (j, p) in row.iter_mut().enumerate() {
            *p = match difficulty {
                Difficulty::Exam => {
                    DVec3::new(j as f64, draw_number(difficulty, draw, -2, 2), i as f64)
                }
                Difficulty::Harder => DVec3::new(
                    j as f64 + f64::from(draw.random_range(-30..=30)) / 100.0,
                    draw_number(difficulty, draw, -3, 3),
                    i as f64 + f64::from(draw.random_range(-30..=30)) / 100.0,
                ),
            };
        }
    }
    grid
}

/// One of [`DRAWN_VALENCES`].
pub fn draw_valence(draw: &mut Draw) -> usize {
    *DRAWN_VALENCES
        .get(draw.random_range(0..DRAWN_VALENCES.len()))
        .unwrap_or(&5)
}
