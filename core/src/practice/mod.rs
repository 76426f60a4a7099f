//! Practice: exam-style questions drawn from the three exam topics, their
//! worked answers, and grading of a student's own numbers.
//!
//! A [`Question`] is a [`Kind`] and what it gives ([`Given`]). Its worked
//! answer ([`Question::solve`]) is computed by the topic's own code each
//! time — the ray–sphere solver, the budget planner and the closed-form
//! counts, the 4-point weights and the exam's extraordinary-vertex rule —
//! so a question written by hand is answered and graded exactly like a
//! generated one. Each topic's questions live beside its maths
//! (`ray_sphere/practice.rs`, `tessellation/practice.rs`,
//! `subdivision/practice.rs`); this module is what they share: kinds and
//! their fields, steps, JSON, the random draw and the grader.
//!
//! * [`generate`] — questions from a seed (`ChaCha8`, the same on every
//!   machine).
//! * [`grade`] — each field right, follow-through, wrong (naming the
//!   common mistake it matches) or missing, its marks, and the first step
//!   of the working that went wrong ([`marking`]).
//! * [`value`] — how answers are written, read and compared (decimals or
//!   fractions; 1e-6 relative, at least 1e-9 absolute).

pub mod marking;
pub mod value;

use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use serde_json::{Map, Value as Json, json};

use crate::ray_sphere::RaySphereQuery;
use crate::tessellation::Base;
pub use marking::{Anticipated, FieldGrade, Grade, Verdict, grade};
pub use value::{Shape, Value};

/// The random generator every draw uses: `ChaCha8` gives the same numbers for
/// the same seed on every platform.
pub type Draw = ChaCha8Rng;

/// The exam topic a question belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Topic {
    /// Part (a): ray–sphere intersection.
    Ray,
    /// Part (b): tessellating a sphere to a triangle budget.
    Sphere,
    /// Part (c): interpolating quad subdivision.
    Subdivision,
}

impl Topic {
    /// The three topics, in the exam's order.
    pub const ALL: [Topic; 3] = [Topic::Ray, Topic::Sphere, Topic::Subdivision];

    /// `"ray"`, `"sphere"` or `"subdivision"`.
    pub fn id(self) -> &'static str {
        match self {
            Topic::Ray => "ray",
            Topic::Sphere => "sphere",
            Topic::Subdivision => "subdivision",
        }
    }

    /// The topic with this [`Topic::id`].
    pub fn from_id(id: &str) -> Option<Topic> {
        Topic::ALL.into_iter().find(|t| t.id() == id)
    }

    /// The kinds of question the topic asks.
    pub fn kinds(self) -> Vec<Kind> {
        Kind::ALL
            .into_iter()
            .filter(|k| k.topic() == self)
            .collect()
    }
}

/// How hard the numbers of a drawn question are.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Difficulty {
    /// Numbers a student can do by hand: small integers, perfect-square
    /// discriminants, budgets near a power of four.
    #[default]
    Exam,
    /// Any numbers.
    Harder,
}

impl Difficulty {
    /// Both, easier first.
    pub const ALL: [Difficulty; 2] = [Difficulty::Exam, Difficulty::Harder];

    /// `"exam"` or `"harder"`.
    pub fn id(self) -> &'static str {
        match self {
            Difficulty::Exam => "exam",
            Difficulty::Harder => "harder",
        }
    }

    /// The difficulty with this [`Difficulty::id`].
    pub fn from_id(id: &str) -> Option<Difficulty> {
        Difficulty::ALL.into_iter().find(|d| d.id() == id)
    }
}

/// One answer field of a kind of question.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Field {
    /// The JSON name, such as `"discriminant"`.
    pub name: &'static str,
    /// How it is written and compared.
    pub shape: Shape,
    /// What it is, for a label: "the discriminant b² − 4ac".
    pub label: &'static str,
    /// What it is worth in the kind's mark scheme.
    pub marks: u32,
}

/// A kind of question.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// `ray.solve`: the quadratic, its roots, the case, the hit and the normal.
    RaySolve,
    /// `sphere.level`: the split level that fits a budget.
    SphereLevel,
    /// `sphere.uv`: the UV sphere for a budget.
    SphereUv,
    /// `sphere.counts`: vertices, edges and triangles of a split sphere.
    SphereCounts,
    /// `subdivision.edge_point`: the 4-point rule.
    EdgePoint,
    /// `subdivision.face_point`: the tensor-product face point.
    FacePoint,
    /// `subdivision.ev_weights`: the exam's weights at an extraordinary vertex.
    EvWeights,
    /// `subdivision.spectrum`: C1 and the curvature from the leading eigenvalues.
    Spectrum,
}

impl Kind {
    /// Every kind, topic by topic.
    pub const ALL: [Kind; 8] = [
        Kind::RaySolve,
        Kind::SphereLevel,
        Kind::SphereUv,
        Kind::SphereCounts,
        Kind::EdgePoint,
        Kind::FacePoint,
        Kind::EvWeights,
        Kind::Spectrum,
    ];

    /// The id used on the command line and in files, such as `"ray.solve"`.
    pub fn id(self) -> &'static str {
        match self {
            Kind::RaySolve => "ray.solve",
            Kind::SphereLevel => "sphere.level",
            Kind::SphereUv => "sphere.uv",
            Kind::SphereCounts => "sphere.counts",
            Kind::EdgePoint => "subdivision.edge_point",
            Kind::FacePoint => "subdivision.face_point",
            Kind::EvWeights => "subdivision.ev_weights",
            Kind::Spectrum => "subdivision.spectrum",
        }
    }

    /// The kind with this [`Kind::id`].
    pub fn from_id(id: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.id() == id)
    }

    /// A name for people: "Solve a ray against a sphere".
    pub fn title(self) -> &'static str {
        match self {
            Kind::RaySolve => "Ray against a sphere",
            Kind::SphereLevel => "Split level for a budget",
            Kind::SphereUv => "UV sphere for a budget",
            Kind::SphereCounts => "Counts of a split sphere",
            Kind::EdgePoint => "Edge point by the 4-point rule",
            Kind::FacePoint => "Face point by the tensor product",
            Kind::EvWeights => "Weights at an extraordinary vertex",
            Kind::Spectrum => "Smoothness from the spectrum",
        }
    }

    /// The topic the kind belongs to.
    pub fn topic(self) -> Topic {
        match self {
            Kind::RaySolve => Topic::Ray,
            Kind::SphereLevel | Kind::SphereUv | Kind::SphereCounts => Topic::Sphere,
            Kind::EdgePoint | Kind::FacePoint | Kind::EvWeights | Kind::Spectrum => {
                Topic::Subdivision
            }
        }
    }

    /// The fields a student answers, in the order the question asks them.
    pub fn fields(self) -> &'static [Field] {
        match self {
            Kind::RaySolve => crate::ray_sphere::practice::FIELDS,
            Kind::SphereLevel => crate::tessellation::practice::LEVEL_FIELDS,
            Kind::SphereUv => crate::tessellation::practice::UV_FIELDS,
            Kind::SphereCounts => crate::tessellation::practice::COUNT_FIELDS,
            Kind::EdgePoint | Kind::FacePoint => crate::subdivision::practice::POINT_FIELDS,
            Kind::EvWeights => crate::subdivision::practice::WEIGHT_FIELDS,
            Kind::Spectrum => crate::subdivision::practice::SPECTRUM_FIELDS,
        }
    }

    /// The marks a question of the kind is worth: its fields' marks.
    pub fn out_of(self) -> u32 {
        self.fields().iter().map(|f| f.marks).sum()
    }

    /// The field called `name`.
    pub fn field(self, name: &str) -> Option<Field> {
        self.fields().iter().copied().find(|f| f.name == name)
    }
}

/// What a question gives.
#[derive(Clone, Debug, PartialEq)]
pub enum Given {
    /// `ray.solve`: the ray and the sphere.
    RaySolve(RaySphereQuery),
    /// `sphere.level`: a base solid and a triangle budget.
    SphereLevel {
        /// The platonic solid split 1-to-4.
        base: Base,
        /// The budget `D`.
        budget: u64,
    },
    /// `sphere.uv`: a triangle budget.
    SphereUv {
        /// The budget `D`.
        budget: u64,
    },
    /// `sphere.counts`: a base solid and a split level.
    SphereCounts {
        /// The platonic solid split 1-to-4.
        base: Base,
        /// The number of 1-to-4 splits.
        level: u32,
    },
    /// `subdivision.edge_point`: four points along a line of the net.
    EdgePoint([DVec3; 4]),
    /// `subdivision.face_point`: the 4×4 points around a face, row by row
    /// (the face's corners are rows 1–2, columns 1–2). Boxed: sixteen
    /// points are far bigger than any other kind's given.
    FacePoint(Box<[[DVec3; 4]; 4]>),
    /// `subdivision.ev_weights`: the valence of the extraordinary vertex.
    EvWeights {
        /// The valence `v`.
        valence: usize,
    },
    /// `subdivision.spectrum`: the valence and the leading eigenvalues of
    /// the local subdivision matrix, `[re, im]`, by modulus.
    Spectrum {
        /// The valence `v`.
        valence: usize,
        /// `λ0, λ1, λ2, λ3, …` (at least four).
        eigenvalues: Vec<[f64; 2]>,
    },
}

impl Given {
    /// The kind of question this is given for.
    pub fn kind(&self) -> Kind {
        match self {
            Given::RaySolve(_) => Kind::RaySolve,
            Given::SphereLevel { .. } => Kind::SphereLevel,
            Given::SphereUv { .. } => Kind::SphereUv,
            Given::SphereCounts { .. } => Kind::SphereCounts,
            Given::EdgePoint(_) => Kind::EdgePoint,
            Given::FacePoint(_) => Kind::FacePoint,
            Given::EvWeights { .. } => Kind::EvWeights,
            Given::Spectrum { .. } => Kind::Spectrum,
        }
    }

    /// The JSON object of a question's `given`, with the field names of
    /// the command line (`eye`, `dir`, `center`, `radius`; `base`,
    /// `budget`, `level`; `points`; `grid`; `valence`).
    pub fn to_json(&self) -> Json {
        let v = |p: DVec3| json!([p.x, p.y, p.z]);
        match self {
            Given::RaySolve(q) => json!({
                "eye": v(q.eye), "dir": v(q.direction), "center": v(q.centre), "radius": q.radius,
            }),
            Given::SphereLevel { base, budget } => json!({"base": base.id(), "budget": budget}),
            Given::SphereUv { budget } => json!({ "budget": budget }),
            Given::SphereCounts { base, level } => json!({"base": base.id(), "level": level}),
            Given::EdgePoint(points) => json!({ "points": points.map(v) }),
            Given::FacePoint(grid) => json!({ "grid": grid.map(|row| row.map(v)) }),
            Given::EvWeights { valence } => json!({ "valence": valence }),
            Given::Spectrum {
                valence,
                eigenvalues,
            } => json!({ "valence": valence, "eigenvalues": eigenvalues }),
        }
    }

    /// Reads a question's `given` for `kind`, refusing unknown or missing
    /// fields and the values the app would refuse when typed (a zero
    /// direction, a radius ≤ 0, a budget above the cap, a valence outside
    /// 3–64).
    pub fn from_json(kind: Kind, json: &Json) -> Result<Given, PracticeError> {
        fn read<T: for<'de> Deserialize<'de>>(json: &Json) -> Result<T, PracticeError> {
            T::deserialize(json).map_err(|e| PracticeError::new("given", e.to_string()))
        }
        let d = |p: [f64; 3]| DVec3::from_array(p);
        let given = match kind {
            Kind::RaySolve => {
                #[derive(Deserialize)]
                #[serde(deny_unknown_fields)]
                struct Ray {
                    eye: [f64; 3],
                    dir: [f64; 3],
                    center: [f64; 3],
                    radius: f64,
                }
                let r: Ray = read(json)?;
                Given::RaySolve(RaySphereQuery {
                    eye: d(r.eye),
                    direction: d(r.dir),
                    centre: d(r.center),
                    radius: r.radius,
                })
            }
            Kind::SphereLevel => {
                #[derive(Deserialize)]
                #[serde(deny_unknown_fields)]
                struct Level {
                    base: String,
                    budget: u64,
                }
                let l: Level = read(json)?;
                Given::SphereLevel {
                    base: base_from_id(&l.base)?,
                    budget: l.budget,
                }
            }
            Kind::SphereUv => {
                #[derive(Deserialize)]
                #[serde(deny_unknown_fields)]
                struct Uv {
                    budget: u64,
                }
                Given::SphereUv {
                    budget: read::<Uv>(json)?.budget,
                }
            }
            Kind::SphereCounts => {
                #[derive(Deserialize)]
                #[serde(deny_unknown_fields)]
                struct Counts {
                    base: String,
                    level: u32,
                }
                let c: Counts = read(json)?;
                Given::SphereCounts {
                    base: base_from_id(&c.base)?,
                    level: c.level,
                }
            }
            Kind::EdgePoint => {
                #[derive(Deserialize)]
                #[serde(deny_unknown_fields)]
                struct Points {
                    points: [[f64; 3]; 4],
                }
                Given::EdgePoint(read::<Points>(json)?.points.map(d))
            }
            Kind::FacePoint => {
                #[derive(Deserialize)]
                #[serde(deny_unknown_fields)]
                struct Grid {
                    grid: [[[f64; 3]; 4]; 4],
                }
                Given::FacePoint(Box::new(read::<Grid>(json)?.grid.map(|row| row.map(d))))
            }
            Kind::EvWeights => {
                #[derive(Deserialize)]
                #[serde(deny_unknown_fields)]
                struct Valence {
                    valence: usize,
                }
                Given::EvWeights {
                    valence: read::<Valence>(json)?.valence,
                }
            }
            Kind::Spectrum => {
                #[derive(Deserialize)]
                #[serde(deny_unknown_fields)]
                struct Spectrum {
                    valence: usize,
                    eigenvalues: Vec<[f64; 2]>,
                }
                let s: Spectrum = read(json)?;
                Given::Spectrum {
                    valence: s.valence,
                    eigenvalues: s.eigenvalues,
                }
            }
        };
        given.validate()?;
        Ok(given)
    }

    /// Refuses what the app would refuse when typed, with the field named.
    pub fn validate(&self) -> Result<(), PracticeError> {
        match self {
            Given::RaySolve(query) => crate::ray_sphere::practice::validate(query),
            Given::SphereLevel { budget, .. } | Given::SphereUv { budget } => {
                crate::tessellation::practice::validate_budget(self.kind(), *budget)
            }
            Given::SphereCounts { level, .. } => {
                crate::tessellation::practice::validate_level(*level)
            }
            Given::EdgePoint(points) => finite_points("given.points", points),
            Given::FacePoint(grid) => finite_points("given.grid", grid.as_flattened()),
            Given::EvWeights { valence } => crate::subdivision::practice::validate(*valence),
            Given::Spectrum {
                valence,
                eigenvalues,
            } => crate::subdivision::practice::validate_spectrum(*valence, eigenvalues),
        }
    }
}

/// Refuses a point with NaN or infinity in it.
fn finite_points(at: &str, points: &[DVec3]) -> Result<(), PracticeError> {
    match points.iter().position(|p| !p.is_finite()) {
        Some(i) => Err(PracticeError::new(
            format!("{at}[{i}]"),
            "holds a value that is not a finite number",
        )),
        None => Ok(()),
    }
}

/// The base solid called `id`.
fn base_from_id(id: &str) -> Result<Base, PracticeError> {
    Base::ALL.into_iter().find(|b| b.id() == id).ok_or_else(|| {
        PracticeError::new(
            "given.base",
            format!("\"{id}\" is not tetrahedron, octahedron or icosahedron"),
        )
    })
}

/// A question that cannot be read or answered, with where in the file.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{at}: {message}")]
pub struct PracticeError {
    /// Where: `"given.radius"`, `"questions[2].kind"`…
    pub at: String,
    /// What is wrong, in plain words.
    pub message: String,
}

impl PracticeError {
    /// An error at `at`.
    pub fn new(at: impl Into<String>, message: impl Into<String>) -> PracticeError {
        PracticeError {
            at: at.into(),
            message: message.into(),
        }
    }

    /// The same error, one level further out (`questions[2]` + `given.radius`).
    #[must_use]
    pub fn inside(self, outer: &str) -> PracticeError {
        PracticeError {
            at: format!("{outer}.{}", self.at),
            message: self.message,
        }
    }
}

/// One step of the worked answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// The step's formula, as the first-wrong-step message names it:
    /// `"b = 2(E − C)·D"`.
    pub formula: String,
    /// The formula with the question's numbers substituted and its result.
    pub text: String,
    /// The step's result.
    pub value: Value,
    /// The answer fields the step works out (none for an intermediate).
    pub fields: Vec<&'static str>,
}

impl Step {
    /// A step with its formula, worked text, result and the fields it gives.
    pub fn new(
        formula: impl Into<String>,
        text: impl Into<String>,
        value: Value,
        fields: &[&'static str],
    ) -> Step {
        Step {
            formula: formula.into(),
            text: text.into(),
            value,
            fields: fields.to_vec(),
        }
    }
}

/// The worked answer of a question.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// Each asked field and its value, in [`Kind::fields`] order.
    pub answer: Vec<(Field, Value)>,
    /// The working, in the exam's order.
    pub steps: Vec<Step>,
}

impl Solution {
    /// The value of field `name`.
    pub fn value(&self, name: &str) -> Option<&Value> {
        self.answer
            .iter()
            .find(|(field, _)| field.name == name)
            .map(|(_, v)| v)
    }
}

/// One question.
#[derive(Clone, Debug, PartialEq)]
pub struct Question {
    /// Its id in a set of questions (`"q1"`…).
    pub id: String,
    /// What it gives (and so its kind).
    pub given: Given,
}

impl Question {
    /// The kind of question.
    pub fn kind(&self) -> Kind {
        self.given.kind()
    }

    /// The question in words, with its numbers.
    pub fn prompt(&self) -> String {
        match &self.given {
            Given::RaySolve(q) => crate::ray_sphere::practice::prompt(q),
            Given::SphereLevel { base, budget } => {
                crate::tessellation::practice::level_prompt(*base, *budget)
            }
            Given::SphereUv { budget } => crate::tessellation::practice::uv_prompt(*budget),
            Given::SphereCounts { base, level } => {
                crate::tessellation::practice::counts_prompt(*base, *level)
            }
            Given::EdgePoint(points) => crate::subdivision::practice::edge_prompt(points),
            Given::FacePoint(grid) => crate::subdivision::practice::face_prompt(grid),
            Given::EvWeights { valence } => crate::subdivision::practice::weights_prompt(*valence),
            Given::Spectrum {
                valence,
                eigenvalues,
            } => crate::subdivision::practice::spectrum_prompt(*valence, eigenvalues),
        }
    }

    /// The worked answer, computed from [`Question::given`] by the topic's
    /// own code. Fails only for a given the topic refuses.
    pub fn solve(&self) -> Result<Solution, PracticeError> {
        self.given.validate()?;
        match &self.given {
            Given::RaySolve(q) => crate::ray_sphere::practice::solve(q),
            Given::SphereLevel { base, budget } => {
                crate::tessellation::practice::solve_level(*base, *budget)
            }
            Given::SphereUv { budget } => crate::tessellation::practice::solve_uv(*budget),
            Given::SphereCounts { base, level } => {
                Ok(crate::tessellation::practice::solve_counts(*base, *level))
            }
            Given::EdgePoint(points) => Ok(crate::subdivision::practice::solve_edge(points)),
            Given::FacePoint(grid) => Ok(crate::subdivision::practice::solve_face(grid)),
            Given::EvWeights { valence } => {
                Ok(crate::subdivision::practice::solve_weights(*valence))
            }
            Given::Spectrum { eigenvalues, .. } => {
                Ok(crate::subdivision::practice::solve_spectrum(eigenvalues))
            }
        }
    }

    /// The question as the command line prints it: `id`, `topic`, `kind`,
    /// `prompt`, `given`, `answer`, `steps` (each `text`, `value`,
    /// `formula`), and the mark scheme: `marks` (field: marks) and `out_of`.
    pub fn to_json(&self) -> Result<Json, PracticeError> {
        let solution = self.solve()?;
        let answer: Map<String, Json> = solution
            .answer
            .iter()
            .map(|(field, value)| (field.name.to_owned(), value.to_json()))
            .collect();
        let steps: Vec<Json> = solution
            .steps
            .iter()
            .map(|s| json!({"text": s.text, "value": s.value.to_json(), "formula": s.formula}))
            .collect();
        let marks: Map<String, Json> = self
            .kind()
            .fields()
            .iter()
            .map(|f| (f.name.to_owned(), Json::from(f.marks)))
            .collect();
        Ok(json!({
            "id": self.id,
            "topic": self.kind().topic().id(),
            "kind": self.kind().id(),
            "prompt": self.prompt(),
            "given": self.given.to_json(),
            "answer": answer,
            "steps": steps,
            "marks": marks,
            "out_of": self.kind().out_of(),
        }))
    }

    /// Reads one question of a questions file: `id`, `kind` and `given` are
    /// needed; `topic`, `prompt`, `answer` and `steps` may be there and are
    /// not trusted (the answer is always worked out again), nor are `marks`
    /// and `out_of` (the kind's mark scheme is). Any other field
    /// is refused.
    pub fn from_json(json: &Json) -> Result<Question, PracticeError> {
        let object = json
            .as_object()
            .ok_or_else(|| PracticeError::new("", "is not a JSON object"))?;
        for key in object.keys() {
            if ![
                "id", "topic", "kind", "prompt", "given", "answer", "steps", "marks", "out_of",
            ]
            .contains(&key.as_str())
            {
                return Err(PracticeError::new(
                    key.clone(),
                    "is not a field of a question",
                ));
            }
        }
        let text = |name: &str| -> Result<&str, PracticeError> {
            object
                .get(name)
                .ok_or_else(|| PracticeError::new(name, "is missing"))?
                .as_str()
                .ok_or_else(|| PracticeError::new(name, "must be a string"))
        };
        let id = text("id")?.to_owned();
        let kind_id = text("kind")?;
        let kind = Kind::from_id(kind_id).ok_or_else(|| {
            let known: Vec<&str> = Kind::ALL.iter().map(|k| k.id()).collect();
            PracticeError::new(
                "kind",
                format!(
                    "\"{kind_id}\" is not a kind of question ({})",
                    known.join(", ")
                ),
            )
        })?;
        if let Some(topic) = object.get("topic")
            && topic.as_str() != Some(kind.topic().id())
        {
            return Err(PracticeError::new(
                "topic",
                format!("{kind_id} is a question of topic {}", kind.topic().id()),
            ));
        }
        let given = object
            .get("given")
            .ok_or_else(|| PracticeError::new("given", "is missing"))?;
        Ok(Question {
            id,
            given: Given::from_json(kind, given)?,
        })
    }
}

/// A set of questions and the seed they were drawn from, as
/// `gfxlab practice` prints it: `{"seed", "questions": [...]}`.
pub fn questions_to_json(seed: u64, questions: &[Question]) -> Result<Json, PracticeError> {
    let questions: Result<Vec<Json>, PracticeError> =
        questions.iter().map(Question::to_json).collect();
    Ok(json!({ "seed": seed, "questions": questions? }))
}

/// Reads a questions file's JSON: `{"questions": [...]}` (a `seed` may be
/// there). Ids must be unique.
pub fn questions_from_json(json: &Json) -> Result<Vec<Question>, PracticeError> {
    let object = json
        .as_object()
        .ok_or_else(|| PracticeError::new("(top level)", "is not a JSON object"))?;
    for key in object.keys() {
        if key != "seed" && key != "questions" {
            return Err(PracticeError::new(
                key.clone(),
                "is not a field of a questions file (seed, questions)",
            ));
        }
    }
    let list = object
        .get("questions")
        .ok_or_else(|| PracticeError::new("questions", "is missing"))?
        .as_array()
        .ok_or_else(|| PracticeError::new("questions", "must be a list"))?;
    let mut questions = Vec::with_capacity(list.len());
    for (i, q) in list.iter().enumerate() {
        let at = format!("questions[{i}]");
        let question = Question::from_json(q).map_err(|e| e.inside(&at))?;
        if questions
            .iter()
            .any(|other: &Question| other.id == question.id)
        {
            return Err(PracticeError::new(
                format!("{at}.id"),
                format!("\"{}\" is the id of an earlier question too", question.id),
            ));
        }
        questions.push(question);
    }
    Ok(questions)
}

/// A student's answers to one question: each field named, with its value.
pub type Answers = Vec<(&'static str, Value)>;

/// Reads a student's answers to a question of `kind` from a JSON object
/// `{"<field>": value}`, refusing a field the kind does not ask and a value
/// of the wrong shape.
pub fn answers_from_json(kind: Kind, json: &Json) -> Result<Answers, PracticeError> {
    let object = json
        .as_object()
        .ok_or_else(|| PracticeError::new("", "must be an object of field: value"))?;
    let mut answers = Vec::with_capacity(object.len());
    for (name, value) in object {
        let field = kind.field(name).ok_or_else(|| {
            let known: Vec<&str> = kind.fields().iter().map(|f| f.name).collect();
            PracticeError::new(
                name.clone(),
                format!(
                    "is not a field of {} (its fields: {})",
                    kind.id(),
                    known.join(", ")
                ),
            )
        })?;
        let value = Value::from_json(field.shape, value)
            .map_err(|m| PracticeError::new(name.clone(), m))?;
        answers.push((field.name, value));
    }
    Ok(answers)
}

/// Draws `count` questions of `topic` (of `kind` only, when given) at
/// `difficulty` from `seed`. The same arguments give the same questions on
/// every machine. Ids are `q1`, `q2`, …
///
/// Fails when `kind` is not a kind of `topic`.
#[allow(
    clippy::expect_used,
    reason = "every topic has kinds, and the index is drawn below their number"
)]
pub fn generate(
    topic: Topic,
    kind: Option<Kind>,
    difficulty: Difficulty,
    seed: u64,
    count: usize,
) -> Result<Vec<Question>, PracticeError> {
    if let Some(kind) = kind
        && kind.topic() != topic
    {
        return Err(PracticeError::new(
            "kind",
            format!(
                "{} is a question of topic {}, not {}",
                kind.id(),
                kind.topic().id(),
                topic.id()
            ),
        ));
    }
    let kinds = topic.kinds();
    let mut draw = Draw::seed_from_u64(seed);
    Ok((1..=count)
        .map(|i| {
            // Drawn even when the kind is given, so that a topic's
            // questions of one kind are the same with or without `kind`.
            let drawn = *kinds
                .get(draw.random_range(0..kinds.len()))
                .expect("the index is drawn below the length");
            let kind = kind.unwrap_or(drawn);
            Question {
                id: format!("q{i}"),
                given: draw_given(kind, difficulty, &mut draw),
            }
        })
        .collect())
}

/// One question's given of `kind`, drawn by its topic.
fn draw_given(kind: Kind, difficulty: Difficulty, draw: &mut Draw) -> Given {
    use crate::ray_sphere::practice as ray;
    use crate::subdivision::practice as sub;
    use crate::tessellation::practice as tess;
    match kind {
        Kind::RaySolve => Given::RaySolve(ray::draw(difficulty, draw)),
        Kind::SphereLevel => tess::draw_level(difficulty, draw),
        Kind::SphereUv => tess::draw_uv(difficulty, draw),
        Kind::SphereCounts => tess::draw_counts(difficulty, draw),
        Kind::EdgePoint => Given::EdgePoint(sub::draw_edge(difficulty, draw)),
        Kind::FacePoint => Given::FacePoint(Box::new(sub::draw_face(difficulty, draw))),
        Kind::EvWeights => Given::EvWeights {
            valence: sub::draw_valence(draw),
        },
        Kind::Spectrum => {
            let (valence, eigenvalues) = sub::draw_spectrum(difficulty, draw);
            Given::Spectrum {
                valence,
                eigenvalues,
            }
        }
    }
}

/// A number drawn at `difficulty`: a whole number in `range` for the exam,
/// else a number with two decimals in it.
pub fn draw_number(difficulty: Difficulty, draw: &mut Draw, low: i32, high: i32) -> f64 {
    match difficulty {
        Difficulty::Exam => f64::from(draw.random_range(low..=high)),
        Difficulty::Harder => f64::from(draw.random_range(low * 100..=high * 100)) / 100.0,
    }
}

/// Three numbers drawn with [`draw_number`].
pub fn draw_vector(difficulty: Difficulty, draw: &mut Draw, low: i32, high: i32) -> DVec3 {
    DVec3::new(
        draw_number(difficulty, draw, low, high),
        draw_number(difficulty, draw, low, high),
        draw_number(difficulty, draw, low, high),
    )
}

#[cfg(test)]
mod tests;
