//! Marking as an examiner marks: each field's marks by the kind's mark
//! scheme ([`Field::marks`]), follow-through on the student's own earlier
//! values, and the common mistakes each kind anticipates.
//!
//! * **Right**: the field agrees with the working (the tolerances of
//!   [`super::value`]).
//! * **Follows** ("ft"): wrong against the working, but what the kind's
//!   working gives when it is done again from the student's own earlier
//!   values ([`rework`]). It earns the field's marks, except where those
//!   values leave nothing to work (a = 0 leaves no quadratic; a negative
//!   discriminant where the working's is not leaves no roots): then the
//!   field is wrong and the feedback says why.
//! * **Wrong**, with the anticipated mistake it matches, if any
//!   ([`anticipated`]): each kind works its question again with each
//!   common slip, by stable ids such as `ray.b_sign`.
//! * **Missing**: not answered.
//!
//! The formulas of each rework and each slip are the topic's, beside its
//! questions (`ray_sphere/practice.rs` and the others); this module is the
//! marking they share.

use serde_json::{Map, Value as Json, json};

use super::{Field, Given, Question, Solution, Value};

/// What became of one field.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Verdict {
    /// Agrees with the working.
    Right,
    /// Disagrees with the working and is not follow-through.
    Wrong,
    /// Disagrees with the working but follows from the student's own
    /// earlier values.
    Follows,
    /// Not answered.
    Missing,
}

impl Verdict {
    /// `"right"`, `"wrong"`, `"follows"` or `"missing"`.
    pub fn id(self) -> &'static str {
        match self {
            Verdict::Right => "right",
            Verdict::Wrong => "wrong",
            Verdict::Follows => "follows",
            Verdict::Missing => "missing",
        }
    }

    /// Whether the field earns its marks.
    pub fn earns(self) -> bool {
        matches!(self, Verdict::Right | Verdict::Follows)
    }
}

/// A common mistake worked out for one question: the value a field takes
/// when the slip is made, and what to tell a student who made it.
#[derive(Clone, Debug, PartialEq)]
pub struct Anticipated {
    /// The mistake's stable id, such as `"ray.b_sign"`.
    pub id: &'static str,
    /// The field the slip shows in.
    pub field: &'static str,
    /// That field's value with the slip made.
    pub value: Value,
    /// What went wrong and what is right, in plain words.
    pub feedback: String,
}

impl Anticipated {
    /// A mistake `id` that gives `field` the value `value`.
    pub fn new(
        id: &'static str,
        field: &'static str,
        value: Value,
        feedback: impl Into<String>,
    ) -> Anticipated {
        Anticipated {
            id,
            field,
            value,
            feedback: feedback.into(),
        }
    }
}

/// A field worked again from the student's own earlier values.
#[derive(Clone, Debug, PartialEq)]
pub enum Rework {
    /// The value the working gives from them.
    Value(Value),
    /// Those values leave nothing to work (the later step is trivial or
    /// undefined), so they earn no follow-through: why.
    Degenerate(String),
}

/// The values the later steps are worked from: the student's own where
/// they answered (right or wrong), the working's where they did not.
pub struct Carried<'a> {
    solution: &'a Solution,
    answers: &'a [(&'static str, Value)],
}

impl<'a> Carried<'a> {
    /// The values of `answers` over those of `solution`.
    pub fn new(solution: &'a Solution, answers: &'a [(&'static str, Value)]) -> Carried<'a> {
        Carried { solution, answers }
    }

    /// Field `name`'s value: the student's, else the working's.
    pub fn get(&self, name: &str) -> Option<&'a Value> {
        self.answers
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v)
            .or_else(|| self.solution.value(name))
    }

    /// The working's value of field `name`.
    pub fn working(&self, name: &str) -> Option<&'a Value> {
        self.solution.value(name)
    }

    /// Field `name` as a real number (`None` for no value or another shape).
    pub fn number(&self, name: &str) -> Option<f64> {
        match self.get(name)? {
            Value::Number(x) => Some(*x),
            _ => None,
        }
    }

    /// Field `name` as a whole number.
    pub fn count(&self, name: &str) -> Option<u64> {
        match self.get(name)? {
            Value::Count(n) => Some(*n),
            _ => None,
        }
    }

    /// Field `name` as three coordinates.
    pub fn vector(&self, name: &str) -> Option<[f64; 3]> {
        match self.get(name)? {
            Value::Vector(v) => Some(*v),
            _ => None,
        }
    }

    /// Field `name` as a name.
    pub fn name(&self, name: &str) -> Option<&'a str> {
        match self.get(name)? {
            Value::Name(s) => Some(s),
            _ => None,
        }
    }

    /// Whether the working gives field `name` a value (not "no value").
    pub fn working_has(&self, name: &str) -> bool {
        self.working(name).is_some_and(|v| *v != Value::Nothing)
    }
}

/// Field `field` worked again from `carried` by the question's own
/// working; `None` where the field does not depend on earlier answers.
pub fn rework(given: &Given, field: &str, carried: &Carried) -> Option<Rework> {
    use crate::tessellation::practice as tess;
    match given {
        Given::RaySolve(q) => crate::ray_sphere::practice::rework(q, field, carried),
        Given::SphereLevel { base, .. } => tess::rework_level(*base, field, carried),
        Given::SphereUv { budget } => tess::rework_uv(*budget, field, carried),
        Given::SphereCounts { .. } => tess::rework_counts(field, carried),
        Given::EdgePoint(_)
        | Given::FacePoint(_)
        | Given::EvWeights { .. }
        | Given::Spectrum { .. } => None,
    }
}

/// The common mistakes of the question, each worked out (from `carried`
/// where the slip is in a later step, so that it is recognised on the
/// student's own earlier values too).
pub fn anticipated(given: &Given, carried: &Carried) -> Vec<Anticipated> {
    use crate::subdivision::practice as sub;
    use crate::tessellation::practice as tess;
    match given {
        Given::RaySolve(q) => crate::ray_sphere::practice::mistakes(q, carried),
        Given::SphereLevel { base, .. } => tess::level_mistakes(*base, carried),
        Given::SphereUv { budget } => tess::uv_mistakes(*budget, carried),
        Given::SphereCounts { .. } => tess::counts_mistakes(carried),
        Given::EdgePoint(points) => sub::edge_mistakes(points),
        Given::FacePoint(grid) => sub::face_mistakes(grid),
        Given::EvWeights { valence } => sub::weight_mistakes(*valence),
        Given::Spectrum { .. } => Vec::new(),
    }
}

/// Every mistake id a kind of question can name, for the documentation
/// and for scripts.
pub const MISTAKE_IDS: &[&str] = &[
    "ray.b_sign",
    "ray.b_factor",
    "ray.c_radius",
    "ray.roots_over_a",
    "ray.roots_unsorted",
    "ray.root_choice",
    "ray.normal_inside",
    "ray.behind_hit",
    "sphere.level_off_by_one",
    "sphere.uv_factor",
    "sphere.uv_poles",
    "sphere.uv_rings_poles",
    "sphere.edges_not_halved",
    "sphere.vertices_euler",
    "subdivision.weights_swapped",
    "subdivision.face_not_product",
    "subdivision.ev_valence",
    "subdivision.ev_valence3",
    "subdivision.ev_all_neighbours",
];

/// How one field was answered.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldGrade {
    /// The field.
    pub field: Field,
    /// Right within the tolerance ([`Verdict::Right`]).
    pub correct: bool,
    /// Right, wrong, follow-through or missing.
    pub verdict: Verdict,
    /// The marks it earns: [`Field::marks`] when right or follow-through.
    pub marks: u32,
    /// The working's value.
    pub expected: Value,
    /// The student's value; `None` when the field was not answered (which
    /// is wrong, even where the right answer is "no value").
    pub given: Option<Value>,
    /// The anticipated mistake the student's value matches.
    pub mistake: Option<&'static str>,
    /// What to tell the student: the mistake's explanation, or why a value
    /// that may follow from their earlier ones earns no follow-through.
    pub feedback: Option<String>,
}

impl FieldGrade {
    /// The marks the field is worth.
    pub fn out_of(&self) -> u32 {
        self.field.marks
    }
}

/// How one question was answered.
#[derive(Clone, Debug, PartialEq)]
pub struct Grade {
    /// Every field right.
    pub correct: bool,
    /// Each asked field, in [`super::Kind::fields`] order.
    pub fields: Vec<FieldGrade>,
    /// The working's first step whose field is wrong (or missing), in
    /// words: "b = 2(E − C)·D: you have −5, the working gives −10". `None`
    /// when all are right.
    pub first_wrong_step: Option<String>,
    /// The index in [`Solution::steps`] of that step.
    pub first_wrong_index: Option<usize>,
}

impl Grade {
    /// The marks earned.
    pub fn marks(&self) -> u32 {
        self.fields.iter().map(|f| f.marks).sum()
    }

    /// The marks the question is worth.
    pub fn out_of(&self) -> u32 {
        self.fields.iter().map(FieldGrade::out_of).sum()
    }

    /// The mistakes named, in field order.
    pub fn mistakes(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.fields.iter().filter_map(|f| f.mistake)
    }

    /// The grade as `gfxlab practice grade` prints it for question `id`:
    /// `{"id", "correct", "marks", "out_of", "fields": {"<field>":
    /// {"correct", "verdict", "marks", "out_of", "expected", "given",
    /// "answered", "mistake"?, "feedback"?}}, "first_wrong_step"}`
    /// (`given` is `null` and `answered` false for a field left out).
    pub fn to_json(&self, id: &str) -> Json {
        let fields: Map<String, Json> = self
            .fields
            .iter()
            .map(|f| {
                let mut json = json!({
                    "correct": f.correct,
                    "verdict": f.verdict.id(),
                    "marks": f.marks,
                    "out_of": f.out_of(),
                    "expected": f.expected.to_json(),
                    "given": f.given.as_ref().map_or(Json::Null, Value::to_json),
                    "answered": f.given.is_some(),
                });
                if let Some(object) = json.as_object_mut() {
                    if let Some(mistake) = f.mistake {
                        object.insert("mistake".to_owned(), Json::from(mistake));
                    }
                    if let Some(feedback) = &f.feedback {
                        object.insert("feedback".to_owned(), Json::from(feedback.clone()));
                    }
                }
                (f.field.name.to_owned(), json)
            })
            .collect();
        json!({
            "id": id,
            "correct": self.correct,
            "marks": self.marks(),
            "out_of": self.out_of(),
            "fields": fields,
            "first_wrong_step": self.first_wrong_step,
        })
    }
}

/// Grades `answers` to `question`, whose working is `solution`: each field
/// right, follow-through, wrong (with the mistake it matches) or missing,
/// and its marks.
pub fn grade(question: &Question, solution: &Solution, answers: &[(&'static str, Value)]) -> Grade {
    let carried = Carried::new(solution, answers);
    let slips = anticipated(&question.given, &carried);
    let fields: Vec<FieldGrade> = solution
        .answer
        .iter()
        .map(|(field, expected)| {
            let given = answers
                .iter()
                .find(|(name, _)| *name == field.name)
                .map(|(_, v)| v.clone());
            grade_field(question, &carried, &slips, *field, expected, given)
        })
        .collect();
    let first_wrong = solution.steps.iter().enumerate().find_map(|(index, step)| {
        step.fields
            .iter()
            .find_map(|name| {
                fields
                    .iter()
                    .find(|f| f.field.name == *name && !f.correct && f.verdict != Verdict::Follows)
            })
            .map(|wrong| (index, step, wrong))
    });
    let follows = fields.iter().any(|f| f.verdict == Verdict::Follows);
    let first_wrong_step = first_wrong.map(|(_, step, wrong)| {
        let you = match &wrong.given {
            Some(v) => format!("you have {}", v.text()),
            None => "you have not answered it".to_owned(),
        };
        let mut text = format!(
            "{}: {you}, the working gives {}",
            step.formula,
            wrong.expected.text()
        );
        if follows {
            text.push_str("; the steps after it that follow from your value earn their marks (ft)");
        }
        text
    });
    Grade {
        correct: fields.iter().all(|f| f.correct),
        first_wrong_index: first_wrong.map(|(index, _, _)| index),
        first_wrong_step,
        fields,
    }
}

/// One field's verdict, marks, mistake and feedback.
fn grade_field(
    question: &Question,
    carried: &Carried,
    slips: &[Anticipated],
    field: Field,
    expected: &Value,
    given: Option<Value>,
) -> FieldGrade {
    let mut grade = FieldGrade {
        field,
        correct: false,
        verdict: Verdict::Missing,
        marks: 0,
        expected: expected.clone(),
        given: None,
        mistake: None,
        feedback: None,
    };
    let Some(given) = given else {
        return grade;
    };
    if expected.accepts(field.shape, &given) {
        grade.correct = true;
        grade.verdict = Verdict::Right;
    } else {
        grade.verdict = Verdict::Wrong;
        match rework(&question.given, field.name, carried) {
            Some(Rework::Value(value))
                if !expected.accepts(field.shape, &value) && value.accepts(field.shape, &given) =>
            {
                grade.verdict = Verdict::Follows;
            }
            Some(Rework::Degenerate(why)) => grade.feedback = Some(why),
            _ => {}
        }
        if grade.verdict == Verdict::Wrong
            && let Some(slip) = slips.iter().find(|s| {
                s.field == field.name
                    && !expected.accepts(field.shape, &s.value)
                    && s.value.accepts(field.shape, &given)
            })
        {
            grade.mistake = Some(slip.id);
            grade.feedback = Some(match grade.feedback.take() {
                Some(why) => format!("{} {why}", slip.feedback),
                None => slip.feedback.clone(),
            });
        }
    }
    if grade.verdict.earns() {
        grade.marks = field.marks;
    }
    grade.given = Some(given);
    grade
}
