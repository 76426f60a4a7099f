//! Practice questions of part (c): `subdivision.edge_point`,
//! `subdivision.face_point`, `subdivision.ev_weights` and
//! `subdivision.spectrum` (C1 and the curvature read from the leading
//! eigenvalues of a rule's local subdivision matrix).
//!
//! The working uses the exam's weights as [`FourPoint`] defines them (the
//! 4-point rule with `w = 1/16` and its tensor-product face) and the exam's
//! extraordinary-vertex proposal [`exam_rule`].

use glam::DVec3;
use rand::Rng;

use super::DEFAULT_TENSION;
use super::rules::{MAX_RULE_VALENCE, ValenceRule, by_share, exam_rule};
use super::weights::FourPoint;
use crate::practice::marking::Anticipated;
use crate::practice::value::{format_number, format_vector};
use crate::practice::{Difficulty, Draw, Field, PracticeError, Shape, Solution, Step, Value};
use crate::practice::{draw_number, draw_vector};

/// The field of `subdivision.edge_point` and `subdivision.face_point`.
pub const POINT_FIELDS: &[Field] = &[Field {
    name: "point",
    shape: Shape::Point,
    label: "new point",
    marks: 2,
}];

/// The field of `subdivision.ev_weights`.
pub const WEIGHT_FIELDS: &[Field] = &[Field {
    name: "weights",
    shape: Shape::List,
    label: "weights on q1 … q(v−1)",
    marks: 3,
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

/// The fields of `subdivision.spectrum`.
pub const SPECTRUM_FIELDS: &[Field] = &[
    Field {
        name: "c1",
        shape: Shape::Name(&["yes", "no"]),
        label: "C1 by the spectrum (yes or no)",
        marks: 2,
    },
    Field {
        name: "curvature",
        shape: Shape::Name(&["bounded", "unbounded", "zero"]),
        label: "curvature (bounded, unbounded or zero)",
        marks: 2,
    },
];

/// Two numbers of a `subdivision.spectrum` question count as equal when
/// they agree to this: the questions give four decimals (six when harder),
/// so λ² worked from a rounded λ can be off by about 1e-4.
pub const SPECTRUM_TOLERANCE: f64 = 1e-4;

/// Refuses a valence outside 3 to 16 (4 included: the regular case is a
/// fair question), fewer than four eigenvalues or more than 32, numbers
/// that are not finite, or eigenvalues out of order by modulus.
pub fn validate_spectrum(valence: usize, eigenvalues: &[[f64; 2]]) -> Result<(), PracticeError> {
    if !(3..=16).contains(&valence) {
        return Err(PracticeError::new(
            "given.valence",
            format!("the valence must be 3 to 16 (got {valence})"),
        ));
    }
    if !(4..=32).contains(&eigenvalues.len()) {
        return Err(PracticeError::new(
            "given.eigenvalues",
            format!(
                "give 4 to 32 eigenvalues [re, im], λ0 first (got {})",
                eigenvalues.len()
            ),
        ));
    }
    if eigenvalues.iter().flatten().any(|x| !x.is_finite()) {
        return Err(PracticeError::new(
            "given.eigenvalues",
            "every eigenvalue must be two finite numbers [re, im]",
        ));
    }
    let modulus = |[re, im]: [f64; 2]| re.hypot(im);
    if eigenvalues
        .iter()
        .zip(eigenvalues.iter().skip(1))
        .any(|(a, b)| modulus(*a) + SPECTRUM_TOLERANCE < modulus(*b))
    {
        return Err(PracticeError::new(
            "given.eigenvalues",
            "list the eigenvalues by modulus, largest first",
        ));
    }
    Ok(())
}

/// `a`, or `a ± bi`.
fn complex([re, im]: [f64; 2]) -> String {
    if im == 0.0 {
        format_number(re)
    } else {
        let sign = if im < 0.0 { "−" } else { "+" };
        format!("{} {sign} {}i", format_number(re), format_number(im.abs()))
    }
}

/// The `subdivision.spectrum` question in words.
pub fn spectrum_prompt(valence: usize, eigenvalues: &[[f64; 2]]) -> String {
    let listed: Vec<String> = eigenvalues
        .iter()
        .enumerate()
        .map(|(i, e)| format!("λ{i} = {}", complex(*e)))
        .collect();
    format!(
        "The local subdivision matrix S of a rule at an extraordinary vertex of valence \
         {valence} has these eigenvalues, largest modulus first: {}; the rest are smaller. \
         Assume its characteristic map is regular. Is the limit surface C1 at the vertex (by \
         Reif's conditions on the spectrum)? Is its curvature near the vertex bounded, \
         unbounded, or zero? (Numbers equal to four decimals count as equal.)",
        listed.join(", ")
    )
}

/// The worked answer of `subdivision.spectrum`: Reif's spectral conditions
/// one by one, then `μ = |λ3|` against `λ1²` (Peters & Reif 2008, ch. 7).
pub fn solve_spectrum(eigenvalues: &[[f64; 2]]) -> Solution {
    use super::analysis::CurvatureVerdict;
    let at = |i: usize| eigenvalues.get(i).copied().unwrap_or([0.0, 0.0]);
    let modulus = |[re, im]: [f64; 2]| re.hypot(im);
    let (l0, l1, l2, l3) = (at(0), at(1), at(2), at(3));
    let close = |a: f64, b: f64| (a - b).abs() <= SPECTRUM_TOLERANCE;
    let ([l0_re, l0_im], [l1_re, l1_im], [l2_re, l2_im]) = (l0, l1, l2);
    let dominant = close(l0_re, 1.0) && close(l0_im, 0.0) && modulus(l1) < 1.0 - SPECTRUM_TOLERANCE;
    let real_double =
        close(l1_im, 0.0) && close(l2_im, 0.0) && close(l1_re, l2_re) && l1_re > SPECTRUM_TOLERANCE;
    let mu = modulus(l3);
    let gap = modulus(l2) > mu + SPECTRUM_TOLERANCE;
    let c1 = dominant && real_double && gap;
    let yes = |b: bool| if b { "yes" } else { "no" };
    let lambda_squared = modulus(l1) * modulus(l1);
    let verdict = CurvatureVerdict::of(mu, lambda_squared, SPECTRUM_TOLERANCE);
    let steps = vec![
        Step::new(
            "λ0 = 1, simple and dominant",
            format!(
                "λ0 = {} and |λ1| = {}: {}.",
                complex(l0),
                format_number(modulus(l1)),
                if dominant {
                    "1 is the single largest eigenvalue (the rules are affine)"
                } else {
                    "1 is not the single largest eigenvalue, so the rules are not affine or the scheme diverges"
                }
            ),
            Value::Name(yes(dominant).to_owned()),
            &[],
        ),
        Step::new(
            "λ1 = λ2, real and positive",
            format!(
                "λ1 = {}, λ2 = {}: {}.",
                complex(l1),
                complex(l2),
                if real_double {
                    "a real, positive double subdominant eigenvalue"
                } else {
                    "not a real positive pair, so the tangent directions turn or shrink unevenly"
                }
            ),
            Value::Name(yes(real_double).to_owned()),
            &[],
        ),
        Step::new(
            "λ2 > |λ3|",
            format!(
                "|λ2| = {} and μ = |λ3| = {}: {}.",
                format_number(modulus(l2)),
                format_number(mu),
                if gap {
                    "the pair dominates the rest"
                } else {
                    "no gap, so the tangent plane is not the leading part"
                }
            ),
            Value::Name(yes(gap).to_owned()),
            &[],
        ),
        Step::new(
            "C1 when all three hold (with a regular characteristic map)",
            format!("C1: {}.", yes(c1)),
            Value::Name(yes(c1).to_owned()),
            &["c1"],
        ),
        Step::new(
            "μ against λ1²",
            format!(
                "λ1² = {}² = {} and μ = {}: {}.",
                format_number(modulus(l1)),
                format_number(lambda_squared),
                format_number(mu),
                match verdict {
                    CurvatureVerdict::Unbounded =>
                        "μ > λ1², the curvature grows without bound towards the vertex",
                    CurvatureVerdict::Bounded => "μ = λ1², the curvature stays bounded",
                    CurvatureVerdict::Zero => "μ < λ1², the curvature tends to zero (a flat spot)",
                }
            ),
            Value::Name(verdict.id().to_owned()),
            &["curvature"],
        ),
    ];
    Solution {
        steps,
        answer: SPECTRUM_FIELDS
            .iter()
            .copied()
            .zip([
                Value::Name(yes(c1).to_owned()),
                Value::Name(verdict.id().to_owned()),
            ])
            .collect(),
    }
}

/// A `subdivision.spectrum` question: the leading eigenvalues of a real
/// rule (the exam's proposal, Kobbelt's, Li–Ma–Bao's or Catmull–Clark at
/// valence 3, 5, 6 or 8), rounded to four decimals (six when harder), and
/// in half the questions changed so that a condition fails: the pair made
/// complex, split, or overtaken by the next eigenvalue.
pub fn draw_spectrum(difficulty: Difficulty, draw: &mut Draw) -> (usize, Vec<[f64; 2]>) {
    use super::rules::{Preset, RuleSet};
    use super::{Params, Scheme};
    const VALENCES: [usize; 4] = [3, 5, 6, 8];
    let schemes = [
        (Scheme::Interpolating, Preset::Exam),
        (Scheme::Interpolating, Preset::Kobbelt { omega: 1.0 }),
        (Scheme::Interpolating, Preset::LiMaBao),
        (Scheme::CatmullClark, Preset::Exam),
    ];
    let pick = |draw: &mut Draw, n: usize| draw.random_range(0..n);
    let (scheme, preset) = schemes
        .get(pick(draw, schemes.len()))
        .copied()
        .unwrap_or((Scheme::Interpolating, Preset::Exam));
    let valence = VALENCES
        .get(pick(draw, VALENCES.len()))
        .copied()
        .unwrap_or(5);
    let params = Params {
        scheme,
        rules: RuleSet::preset(preset),
        ..Params::default()
    };
    let scale = match difficulty {
        Difficulty::Exam => 1e4,
        Difficulty::Harder => 1e6,
    };
    let round = |x: f64| (x * scale).round() / scale;
    #[expect(
        clippy::expect_used,
        reason = "every preset's rules analyse at valences 3, 5, 6 and 8 (the analysis tests \
                  hold each of them there)"
    )]
    let analysis = super::analysis::analyse(valence, &params).expect("a preset analyses");
    let mut eigenvalues: Vec<[f64; 2]> = analysis
        .spectrum
        .eigenvalues
        .iter()
        .take(5)
        .map(|e| [round(e.re), round(e.im)])
        .collect();
    let change = pick(draw, 6);
    // The pair made complex: λ1,2 = λ ± 0.1i.
    if change == 3 {
        for (i, im) in [(1, 0.1), (2, -0.1)] {
            if let Some(e) = eigenvalues.get_mut(i) {
                e[1] = im;
            }
        }
    }
    // The pair split: λ2 halfway down to the next one, so the order holds.
    if change == 4
        && let Some(&[re, im]) = eigenvalues.get(3)
        && let Some(e) = eigenvalues.get_mut(2)
    {
        e[0] = round(f64::midpoint(e[0], re.hypot(im)));
    }
    // The next eigenvalue as large as the pair.
    if change == 5
        && let Some(&pair) = eigenvalues.get(2)
        && let Some(next) = eigenvalues.get_mut(3)
    {
        *next = pair;
    }
    (valence, eigenvalues)
}

/// The common slip of `subdivision.edge_point`: the inner and outer
/// weights exchanged.
pub fn edge_mistakes(points: &[DVec3; 4]) -> Vec<Anticipated> {
    let r = rule();
    let [p0, p1, p2, p3] = *points;
    let swapped = r.outer * (p1 + p2) + r.inner * (p0 + p3);
    vec![Anticipated::new(
        "subdivision.weights_swapped",
        "point",
        Value::Vector(swapped.to_array()),
        "9/16 goes to P1 and P2, the edge's own ends, and −1/16 to the outer P0 and P3: the new \
         point lies between P1 and P2.",
    )]
}

/// The common slips of `subdivision.face_point`: the face point as the
/// mean of the four edge points of its sides (not the tensor product), and
/// the 1-D weights exchanged in it.
pub fn face_mistakes(grid: &[[DVec3; 4]; 4]) -> Vec<Anticipated> {
    let r = rule();
    let [g0, g1, g2, g3] = grid;
    let column = |j: usize| [g0, g1, g2, g3].map(|row| row.get(j).copied().unwrap_or_default());
    let sides = [apply(g1), apply(g2), apply(&column(1)), apply(&column(2))];
    let mean = sides.iter().sum::<DVec3>() / 4.0;
    let swap = |p: &[DVec3; 4]| r.outer * (p[1] + p[2]) + r.inner * (p[0] + p[3]);
    let swapped = swap(&grid.map(|row| swap(&row)));
    vec![
        Anticipated::new(
            "subdivision.face_not_product",
            "point",
            Value::Vector(mean.to_array()),
            "The face point is the tensor product of the 4-point rule (weights w_i·w_j: 81/256 \
             on the corners, −9/256 beside them, 1/256 diagonally beyond), not the mean of the \
             points on its four edges.",
        ),
        Anticipated::new(
            "subdivision.weights_swapped",
            "point",
            Value::Vector(swapped.to_array()),
            "9/16 goes to the two middle points of each row and column and −1/16 to the outer \
             two: the face point lies inside the face.",
        ),
    ]
}

/// The common slips of `subdivision.ev_weights`: `−1/(16v)` for
/// `−1/(16(v − 3))`, the general rule at valence 3, and the weight shared
/// among all of p's other neighbours.
pub fn weight_mistakes(valence: usize) -> Vec<Anticipated> {
    let outer = rule().outer;
    let v = valence as f64;
    let others = valence - 1;
    let beside_zero = |w: f64| -> Vec<f64> {
        (1..=others)
            .map(|i| if i == 1 || i == others { 0.0 } else { w })
            .collect()
    };
    let mut slips = vec![Anticipated::new(
        "subdivision.ev_all_neighbours",
        "weights",
        Value::List(vec![outer / (v - 1.0); others]),
        "The two neighbours beside the edge (q1 and the last) get 0: only the v − 3 away from \
         it share the −1/16, −1/(16(v − 3)) each.",
    )];
    if valence == 3 {
        let valence3 = "At valence 3 both other neighbours lie beside the edge and the general \
                        rule would divide by v − 3 = 0: the exam shares the −1/16 between q1 and \
                        q2, −1/32 each.";
        for weights in [vec![0.0, 0.0], vec![outer, outer]] {
            slips.push(Anticipated::new(
                "subdivision.ev_valence3",
                "weights",
                Value::List(weights),
                valence3,
            ));
        }
    } else {
        slips.push(Anticipated::new(
            "subdivision.ev_valence",
            "weights",
            Value::List(beside_zero(outer / v)),
            "The −1/16 is shared among the v − 3 neighbours away from the edge: −1/(16(v − 3)) \
             each, not −1/(16v), so that the weights still sum to −1/16.",
        ));
    }
    slips
}

#[cfg(test)]
mod spectrum_tests {
    use super::*;

    fn answer(eigenvalues: &[[f64; 2]]) -> (String, String) {
        let s = solve_spectrum(eigenvalues);
        let name = |i: usize| match s.answer.get(i) {
            Some((_, Value::Name(n))) => n.clone(),
            other => panic!("not a name: {other:?}"),
        };
        (name(0), name(1))
    }

    /// Li–Ma–Bao's spectrum (½ double, ¼ next) is C1 with bounded curvature;
    /// Kobbelt's at valence 5 (0.527861 double, μ = 0.375063) is C1 with
    /// unbounded curvature; the conditions that fail say no.
    #[test]
    fn the_worked_answers_read_the_conditions() {
        let lmb = [[1.0, 0.0], [0.5, 0.0], [0.5, 0.0], [0.25, 0.0]];
        assert_eq!(answer(&lmb), ("yes".into(), "bounded".into()));
        let kobbelt = [[1.0, 0.0], [0.5279, 0.0], [0.5279, 0.0], [0.3751, 0.0]];
        assert_eq!(answer(&kobbelt), ("yes".into(), "unbounded".into()));
        let complex = [[1.0, 0.0], [0.5, 0.1], [0.5, -0.1], [0.25, 0.0]];
        assert_eq!(answer(&complex).0, "no");
        let split = [[1.0, 0.0], [0.5, 0.0], [0.45, 0.0], [0.25, 0.0]];
        assert_eq!(answer(&split).0, "no");
        let no_gap = [[1.0, 0.0], [0.5, 0.0], [0.5, 0.0], [0.5, 0.0]];
        assert_eq!(answer(&no_gap), ("no".into(), "unbounded".into()));
        let flat = [[1.0, 0.0], [0.5, 0.0], [0.5, 0.0], [0.2, 0.0]];
        assert_eq!(answer(&flat), ("yes".into(), "zero".into()));
        let not_affine = [[1.1, 0.0], [0.5, 0.0], [0.5, 0.0], [0.25, 0.0]];
        assert_eq!(answer(&not_affine).0, "no");
    }

    #[test]
    fn bad_givens_are_refused() {
        let ok = [[1.0, 0.0], [0.5, 0.0], [0.5, 0.0], [0.25, 0.0]];
        assert!(validate_spectrum(5, &ok).is_ok());
        assert!(validate_spectrum(2, &ok).is_err());
        assert!(validate_spectrum(17, &ok).is_err());
        assert!(validate_spectrum(5, &ok[..3]).is_err());
        assert!(
            validate_spectrum(5, &[[1.0, 0.0], [f64::NAN, 0.0], [0.5, 0.0], [0.2, 0.0]]).is_err()
        );
        assert!(validate_spectrum(5, &[[0.25, 0.0], [0.5, 0.0], [0.5, 0.0], [1.0, 0.0]]).is_err());
    }

    /// Drawn questions mix C1 and not, and every curvature verdict of a
    /// real rule comes up: bounded (Li–Ma–Bao) and unbounded.
    #[test]
    fn drawn_questions_cover_the_answers() {
        use rand::SeedableRng as _;
        let mut seen = std::collections::BTreeSet::new();
        let mut draw = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..60 {
            let (valence, e) = draw_spectrum(Difficulty::Exam, &mut draw);
            validate_spectrum(valence, &e).unwrap();
            seen.insert(answer(&e));
        }
        for want in [
            ("yes", "bounded"),
            ("yes", "unbounded"),
            ("no", "unbounded"),
        ] {
            assert!(
                seen.contains(&(want.0.into(), want.1.into())),
                "{want:?} never drawn: {seen:?}"
            );
        }
    }
}
