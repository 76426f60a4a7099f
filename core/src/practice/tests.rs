#![allow(clippy::float_cmp, reason = "the exam's numbers are exact in binary")]

use serde_json::json;

use super::*;

/// A question of `kind` given by JSON.
fn question(kind: Kind, given: &Json) -> Question {
    Question {
        id: "q".into(),
        given: Given::from_json(kind, given).unwrap(),
    }
}

/// The working's answer, field by field.
fn answer_of(q: &Question) -> Vec<(&'static str, Json)> {
    q.solve()
        .unwrap()
        .answer
        .iter()
        .map(|(f, v)| (f.name, v.to_json()))
        .collect()
}

/// Every generated question of every kind at both difficulties, seeds 0–29.
fn all_generated() -> Vec<Question> {
    let mut all = Vec::new();
    for kind in Kind::ALL {
        for difficulty in Difficulty::ALL {
            for seed in 0..30 {
                all.extend(generate(kind.topic(), Some(kind), difficulty, seed, 2).unwrap());
            }
        }
    }
    all
}

#[test]
fn hand_worked_ray_questions_give_the_exams_numbers_in_every_case() {
    let ray = |eye: [f64; 3], dir: [f64; 3]| {
        question(
            Kind::RaySolve,
            &json!({"eye": eye, "dir": dir, "center": [0, 0, 0], "radius": 3}),
        )
    };
    // Outside: |E − C| = 5, along the axis: t = 5 ∓ 3.
    assert_eq!(
        answer_of(&ray([0.0, 0.0, -5.0], [0.0, 0.0, 1.0])),
        vec![
            ("a", json!(1.0)),
            ("b", json!(-10.0)),
            ("c", json!(16.0)),
            ("discriminant", json!(36.0)),
            ("t1", json!(2.0)),
            ("t2", json!(8.0)),
            ("case", json!("outside")),
            ("point", json!([0.0, 0.0, -3.0])),
            ("normal", json!([0.0, 0.0, -3.0])),
        ]
    );
    // Inside: the eye at z = 1 leaves through z = 3; N = C − P faces the eye.
    assert_eq!(
        answer_of(&ray([0.0, 0.0, 1.0], [0.0, 0.0, 1.0])),
        vec![
            ("a", json!(1.0)),
            ("b", json!(2.0)),
            ("c", json!(-8.0)),
            ("discriminant", json!(36.0)),
            ("t1", json!(-4.0)),
            ("t2", json!(2.0)),
            ("case", json!("inside")),
            ("point", json!([0.0, 0.0, 3.0])),
            ("normal", json!([0.0, 0.0, -3.0])),
        ]
    );
    // Behind: the same line walked the other way.
    let behind = answer_of(&ray([0.0, 0.0, -5.0], [0.0, 0.0, -1.0]));
    assert_eq!(
        behind[4..7],
        [
            ("t1", json!(-8.0)),
            ("t2", json!(-2.0)),
            ("case", json!("behind"))
        ]
    );
    assert_eq!(behind[7..], [("point", Json::Null), ("normal", Json::Null)]);
    // Miss: 10² − 4·1·32 = −28.
    let miss = answer_of(&ray([4.0, 0.0, -5.0], [0.0, 0.0, 1.0]));
    assert_eq!(miss[3], ("discriminant", json!(-28.0)));
    assert_eq!(
        miss[4..7],
        [
            ("t1", Json::Null),
            ("t2", Json::Null),
            ("case", json!("miss"))
        ]
    );
}

#[test]
fn hand_worked_sphere_questions_match_the_closed_forms() {
    let level = |base: &str, budget: u64| {
        answer_of(&question(
            Kind::SphereLevel,
            &json!({"base": base, "budget": budget}),
        ))
    };
    // 20·4² = 320 ≤ 1000 < 20·4³ = 1280.
    assert_eq!(
        level("icosahedron", 1000),
        vec![("level", json!(2)), ("triangles", json!(320))]
    );
    assert_eq!(
        level("octahedron", 8),
        vec![("level", json!(0)), ("triangles", json!(8))]
    );
    assert_eq!(
        level("tetrahedron", 3),
        vec![("level", Json::Null), ("triangles", Json::Null)]
    );
    // m = ⌊√1000⌋ = 31, n = 2 + ⌊1000/62⌋ = 18, 2·31·16 = 992.
    assert_eq!(
        answer_of(&question(Kind::SphereUv, &json!({"budget": 1000}))),
        vec![
            ("segments", json!(31)),
            ("rings", json!(18)),
            ("triangles", json!(992))
        ]
    );
    // One split of the icosahedron: 80 faces, 120 edges, 42 vertices.
    assert_eq!(
        answer_of(&question(
            Kind::SphereCounts,
            &json!({"base": "icosahedron", "level": 1})
        )),
        vec![
            ("vertices", json!(42)),
            ("edges", json!(120)),
            ("triangles", json!(80))
        ]
    );
    assert_eq!(
        answer_of(&question(
            Kind::SphereCounts,
            &json!({"base": "tetrahedron", "level": 0})
        )),
        vec![
            ("vertices", json!(4)),
            ("edges", json!(6)),
            ("triangles", json!(4))
        ]
    );
}

#[test]
fn hand_worked_subdivision_questions_use_the_exams_weights() {
    // 9/16·(3, 2, 0) − 1/16·(3, 0, 0) = (3/2, 9/8, 0).
    assert_eq!(
        answer_of(&question(
            Kind::EdgePoint,
            &json!({"points": [[0, 0, 0], [1, 1, 0], [2, 1, 0], [3, 0, 0]]})
        )),
        vec![("point", json!([1.5, 1.125, 0.0]))]
    );
    // A flat net with the face's four corners raised by 1: 4·81/256 up, and
    // the middle of the face across (the rule is affine).
    let grid: Vec<Vec<[f64; 3]>> = (0..4)
        .map(|i| {
            (0..4)
                .map(|j| {
                    let corner = (1..=2).contains(&i) && (1..=2).contains(&j);
                    [f64::from(j), if corner { 1.0 } else { 0.0 }, f64::from(i)]
                })
                .collect()
        })
        .collect();
    assert_eq!(
        answer_of(&question(Kind::FacePoint, &json!({ "grid": grid }))),
        vec![("point", json!([1.5, 324.0 / 256.0, 1.5]))]
    );
    let weights = |v: usize| answer_of(&question(Kind::EvWeights, &json!({ "valence": v })));
    let w = |d: f64| -1.0 / d;
    assert_eq!(weights(3), vec![("weights", json!([w(32.0), w(32.0)]))]);
    assert_eq!(
        weights(5),
        vec![("weights", json!([0.0, w(32.0), w(32.0), 0.0]))]
    );
    assert_eq!(
        weights(6),
        vec![("weights", json!([0.0, w(48.0), w(48.0), w(48.0), 0.0]))]
    );
    assert_eq!(
        weights(8),
        vec![(
            "weights",
            json!([0.0, w(80.0), w(80.0), w(80.0), w(80.0), w(80.0), 0.0])
        )]
    );
}

#[test]
fn every_kind_answers_its_fields_in_order_and_each_step_names_only_its_fields() {
    for q in all_generated() {
        let solution = q.solve().unwrap();
        let names: Vec<&str> = solution.answer.iter().map(|(f, _)| f.name).collect();
        let fields: Vec<&str> = q.kind().fields().iter().map(|f| f.name).collect();
        assert_eq!(names, fields, "{}", q.kind().id());
        // Each field is worked out by exactly one step, and that step's
        // value is the field's.
        for (field, value) in &solution.answer {
            let owners: Vec<&Step> = solution
                .steps
                .iter()
                .filter(|s| s.fields.contains(&field.name))
                .collect();
            assert_eq!(owners.len(), 1, "{} {}", q.kind().id(), field.name);
            if owners[0].fields.len() == 1 {
                assert_eq!(&owners[0].value, value, "{} {}", q.kind().id(), field.name);
            }
        }
    }
}

/// `value` made wrong, in a way a student might: off by one, the other
/// direction, the wrong case, a value where there is none.
fn perturbed(shape: Shape, value: &Value) -> Value {
    match (shape, value) {
        (Shape::Number, Value::Number(x)) => Value::Number(x + 1.0 + x.abs() * 1e-3),
        (Shape::Count, Value::Count(n)) => Value::Count(n + 1),
        (Shape::Direction, Value::Vector(v)) => Value::Vector(v.map(|x| -x)),
        (_, Value::Vector(v)) => Value::Vector([v[0] + 0.5, v[1], v[2]]),
        (Shape::Name(names), Value::Name(n)) => {
            Value::Name((*names.iter().find(|other| *other != n).unwrap()).to_owned())
        }
        (_, Value::List(list)) => {
            let mut list = list.clone();
            list[0] += 1.0 / 64.0;
            Value::List(list)
        }
        (Shape::Point | Shape::Direction, Value::Nothing) => Value::Vector([0.0, 0.0, 1.0]),
        (Shape::Count, Value::Nothing) => Value::Count(0),
        (_, Value::Nothing) => Value::Number(0.0),
        other => panic!("no perturbation for {other:?}"),
    }
}

#[test]
fn the_working_grades_right_and_each_wrong_field_is_named_with_its_step() {
    for q in all_generated() {
        let solution = q.solve().unwrap();
        let right: Answers = solution
            .answer
            .iter()
            .map(|(f, v)| (f.name, v.clone()))
            .collect();
        let graded = grade(&q, &solution, &right);
        assert!(graded.correct, "{:?}", q.given);
        assert_eq!(graded.first_wrong_step, None);
        for (i, (field, value)) in solution.answer.iter().enumerate() {
            let mut answers = right.clone();
            answers[i].1 = perturbed(field.shape, value);
            let graded = grade(&q, &solution, &answers);
            let wrong: Vec<&str> = graded
                .fields
                .iter()
                .filter(|f| !f.correct)
                .map(|f| f.field.name)
                .collect();
            assert_eq!(wrong, vec![field.name], "{:?} {}", q.given, field.name);
            let step = solution
                .steps
                .iter()
                .position(|s| s.fields.contains(&field.name))
                .unwrap();
            assert_eq!(graded.first_wrong_index, Some(step));
            let message = graded.first_wrong_step.unwrap();
            let formula = &solution.steps[step].formula;
            assert!(
                message.starts_with(&format!("{formula}: you have ")),
                "{message}"
            );
            assert!(message.contains(&format!("the working gives {}", value.text())));
        }
    }
}

#[test]
fn the_first_wrong_step_reads_as_the_exam_writes_it() {
    let q = question(
        Kind::RaySolve,
        &json!({"eye": [0, 0, -5], "dir": [0, 0, 1], "center": [0, 0, 0], "radius": 3}),
    );
    let answers = answers_from_json(
        Kind::RaySolve,
        &json!({"a": 1, "b": -5, "c": 16, "discriminant": "-39", "t1": null}),
    )
    .unwrap();
    let graded = grade(&q, &q.solve().unwrap(), &answers);
    assert_eq!(
        graded.first_wrong_step.as_deref(),
        Some(
            "b = 2(E − C)·D: you have −5, the working gives −10; the steps after it that follow \
             from your value earn their marks (ft)"
        )
    );
    // Fields left out are wrong too, and read as not answered.
    let case = graded
        .fields
        .iter()
        .find(|f| f.field.name == "case")
        .unwrap();
    assert!(!case.correct && case.given.is_none());
    let graded = grade(&q, &q.solve().unwrap(), &[]);
    assert_eq!(
        graded.first_wrong_step.as_deref(),
        Some("a = D·D: you have not answered it, the working gives 1")
    );
}

#[test]
fn answers_as_fractions_decimals_and_case_names_are_graded_alike() {
    let q = question(Kind::EvWeights, &json!({"valence": 6}));
    let solution = q.solve().unwrap();
    for answer in [
        json!({"weights": [0, "-1/48", "−1/48", -0.020_833_333_3, 0]}),
        json!({"weights": ["0", "-1/48", "-2/96", "-1/48", "0/1"]}),
    ] {
        let answers = answers_from_json(Kind::EvWeights, &answer).unwrap();
        assert!(grade(&q, &solution, &answers).correct, "{answer}");
    }
    // 1e-6 relative is the line: −1/48 off by 2e-6 relative is wrong.
    let off = answers_from_json(
        Kind::EvWeights,
        &json!({"weights": [0, -1.0 / 48.0 * (1.0 + 2e-6), "-1/48", "-1/48", 0]}),
    )
    .unwrap();
    assert!(!grade(&q, &solution, &off).correct);

    let q = question(
        Kind::RaySolve,
        &json!({"eye": [0, 0, 1], "dir": [0, 0, 1], "center": [0, 0, 0], "radius": 3}),
    );
    let answers = answers_from_json(
        Kind::RaySolve,
        &json!({"a": "1", "b": "4/2", "c": -8, "discriminant": 36.0, "t1": -4, "t2": "2",
                "case": "Inside", "point": [0, 0, 3], "normal": [0, 0, "-1/2"]}),
    )
    .unwrap();
    assert!(grade(&q, &q.solve().unwrap(), &answers).correct);
}

#[test]
fn the_same_seed_draws_the_same_questions() {
    for topic in Topic::ALL {
        for difficulty in Difficulty::ALL {
            let a = generate(topic, None, difficulty, 42, 8).unwrap();
            let b = generate(topic, None, difficulty, 42, 8).unwrap();
            assert_eq!(a, b);
            let c = generate(topic, None, difficulty, 43, 8).unwrap();
            assert_ne!(a, c);
            let ids: Vec<&str> = a.iter().map(|q| q.id.as_str()).collect();
            assert_eq!(ids, ["q1", "q2", "q3", "q4", "q5", "q6", "q7", "q8"]);
        }
    }
    // Pinned, so that a change in the random stream (a new rand or
    // rand_chacha) is seen: the same seed must give the same question on
    // every machine and every version.
    let q = &generate(Topic::Ray, Some(Kind::RaySolve), Difficulty::Exam, 7, 1).unwrap()[0];
    assert_eq!(
        q.given.to_json(),
        json!({"eye": [-4.0, -4.0, -3.0], "dir": [1.0, -2.0, 1.0], "center": [-3.0, 1.0, 2.0],
               "radius": 2.0})
    );
}

#[test]
fn exam_draws_are_numbers_to_do_by_hand() {
    for q in all_generated() {
        let Given::RaySolve(query) = q.given else {
            continue;
        };
        let solution = q.solve().unwrap();
        let Some(Value::Number(disc)) = solution.value("discriminant").cloned() else {
            panic!("no discriminant");
        };
        let whole = [query.eye, query.direction, query.centre]
            .iter()
            .all(|v| v.to_array().iter().all(|x| x.fract() == 0.0));
        if !whole {
            continue; // a harder question
        }
        if disc >= 0.0 {
            let root = disc.sqrt();
            assert_eq!(root.fract(), 0.0, "{query:?}");
            for t in ["t1", "t2"] {
                let Some(Value::Number(t)) = solution.value(t).cloned() else {
                    panic!("no root")
                };
                assert_eq!((2.0 * t).fract(), 0.0, "{query:?}");
            }
        }
    }
    // Every case comes up among the exam's ray questions.
    let cases: std::collections::HashSet<String> =
        generate(Topic::Ray, None, Difficulty::Exam, 1, 40)
            .unwrap()
            .iter()
            .map(|q| q.solve().unwrap().value("case").unwrap().text())
            .collect();
    assert_eq!(cases.len(), 4, "{cases:?}");
}

#[test]
fn questions_survive_their_json_and_refuse_what_the_app_refuses() {
    let questions = generate(Topic::Subdivision, None, Difficulty::Harder, 5, 6).unwrap();
    let json = questions_to_json(5, &questions).unwrap();
    assert_eq!(questions_from_json(&json).unwrap(), questions);

    let refused = |kind: &str, given: Json| {
        Question::from_json(&json!({"id": "x", "kind": kind, "given": given}))
            .unwrap_err()
            .to_string()
    };
    let ray = |dir: [f64; 3], radius: f64| json!({"eye": [0, 0, 0], "dir": dir, "center": [0, 0, 5], "radius": radius});
    assert!(
        refused("ray.solve", ray([0.0; 3], 1.0))
            .starts_with("given.dir: the ray direction is the zero vector")
    );
    assert!(refused("ray.solve", ray([0.0, 0.0, 1.0], -1.0)).starts_with("given.radius: "));
    assert!(
        refused(
            "ray.solve",
            json!({"eye": [0, 0, 0], "dir": [0, 0, 1], "centre": [0, 0, 5], "radius": 1})
        )
        .contains("unknown field `centre`")
    );
    assert!(
        refused("sphere.level", json!({"base": "cube", "budget": 10})).starts_with("given.base")
    );
    assert!(refused("sphere.uv", json!({"budget": 30_000_000})).starts_with("given.budget: "));
    assert!(refused("sphere.uv", json!({"budget": 5})).starts_with("given.budget: "));
    assert!(
        refused("sphere.counts", json!({"base": "octahedron", "level": 21}))
            .starts_with("given.level")
    );
    assert!(refused("subdivision.ev_weights", json!({"valence": 2})).starts_with("given.valence"));
    assert!(refused("sphere.cube", json!({})).starts_with("kind: \"sphere.cube\" is not a kind"));

    let file = json!({"questions": [{"id": "a", "kind": "sphere.uv", "given": {"budget": 100}},
                                    {"id": "a", "kind": "sphere.uv", "given": {"budget": 200}}]});
    assert_eq!(
        questions_from_json(&file).unwrap_err().to_string(),
        "questions[1].id: \"a\" is the id of an earlier question too"
    );
    let file = json!({"questions": [{"id": "a", "kind": "sphere.uv", "given": {"budget": 100}, "hint": 1}]});
    assert_eq!(
        questions_from_json(&file).unwrap_err().to_string(),
        "questions[0].hint: is not a field of a question"
    );
    assert_eq!(
        answers_from_json(Kind::SphereUv, &json!({"segments": 3, "m": 3}))
            .unwrap_err()
            .to_string(),
        "m: is not a field of sphere.uv (its fields: segments, rings, triangles)"
    );
    assert!(
        answers_from_json(Kind::SphereUv, &json!({"segments": "three"}))
            .unwrap_err()
            .to_string()
            .starts_with("segments: expected a whole number")
    );
    assert!(generate(Topic::Ray, Some(Kind::SphereUv), Difficulty::Exam, 1, 1).is_err());
}

/// A right answer stands for the exam's rule itself; a wrong one for a
/// rule with exactly the student's weights (shares of −1/16); a list of
/// the wrong length is refused.
#[test]
fn an_ev_weights_answer_stands_for_a_rule() {
    use crate::subdivision::practice::{rule_from_weights, solve_weights};
    use crate::subdivision::rules::exam_rule;
    for v in [3, 5, 6, 7, 8] {
        let Some(Value::List(right)) = solve_weights(v).value("weights").cloned() else {
            panic!("valence {v}: a list of weights");
        };
        assert_eq!(
            rule_from_weights(v, &right).unwrap(),
            exam_rule(v, 1.0),
            "valence {v}"
        );
    }
    // A student who gives q1 … q4 at valence 5 a quarter of −1/16 each.
    let mine = rule_from_weights(5, &[-1.0 / 64.0; 4]).unwrap();
    assert_eq!(mine.straight.q, vec![0.0, 0.25, 0.25, 0.25, 0.25]);
    assert_eq!(mine.straight.r, vec![0.0; 5]);
    assert_eq!(mine.diagonal.r, vec![0.0, 0.25, 0.25, 0.25, 0.25]);
    assert_eq!(mine.diagonal.q, vec![0.0; 5]);
    assert_eq!(rule_from_weights(5, &[0.0; 3]).unwrap_err().at, "weights");
    assert_eq!(
        rule_from_weights(5, &[f64::NAN; 4]).unwrap_err().at,
        "weights"
    );
    assert_eq!(
        rule_from_weights(2, &[0.0]).unwrap_err().at,
        "given.valence"
    );
}

// ------------------------------------------------------------------ marking

/// The right answers of `q`, with `changes` (JSON, field: value) made.
fn answers_with(q: &Question, changes: &Json) -> Answers {
    let mut answers: Answers = q
        .solve()
        .unwrap()
        .answer
        .iter()
        .map(|(f, v)| (f.name, v.clone()))
        .collect();
    for (name, value) in changes.as_object().unwrap() {
        let field = q.kind().field(name).unwrap();
        let value = Value::from_json(field.shape, value).unwrap();
        match answers.iter_mut().find(|(n, _)| *n == field.name) {
            Some(slot) => slot.1 = value,
            None => answers.push((field.name, value)),
        }
    }
    answers.retain(|(_, v)| !matches!(v, Value::Name(n) if n == "(left out)"));
    answers
}

/// Each field's verdict, by name.
fn verdicts(graded: &Grade) -> Vec<(&'static str, &'static str)> {
    graded
        .fields
        .iter()
        .map(|f| (f.field.name, f.verdict.id()))
        .collect()
}

/// E = (0, 0, −8), D = (0, 0, 1), C = 0, r = 7: a = 1, b = −16, c = 15,
/// b² − 4ac = 196, t = 1 and 15, outside, P = (0, 0, −7), N = P − C.
fn outside_ray() -> Question {
    question(
        Kind::RaySolve,
        &json!({"eye": [0, 0, -8], "dir": [0, 0, 1], "center": [0, 0, 0], "radius": 7}),
    )
}

#[test]
fn every_kind_has_a_mark_scheme_and_right_answers_earn_every_mark() {
    let out_of = |kind: Kind| kind.fields().iter().map(|f| f.marks).sum::<u32>();
    let schemes: Vec<(&str, u32)> = Kind::ALL.iter().map(|k| (k.id(), out_of(*k))).collect();
    assert_eq!(
        schemes,
        [
            ("ray.solve", 13),
            ("sphere.level", 3),
            ("sphere.uv", 4),
            ("sphere.counts", 3),
            ("subdivision.edge_point", 2),
            ("subdivision.face_point", 2),
            ("subdivision.ev_weights", 3),
            ("subdivision.spectrum", 4),
        ]
    );
    for q in all_generated() {
        let solution = q.solve().unwrap();
        let graded = grade(&q, &solution, &answers_with(&q, &json!({})));
        assert_eq!(graded.marks(), out_of(q.kind()), "{:?}", q.given);
        assert_eq!(graded.out_of(), out_of(q.kind()));
        assert!(graded.fields.iter().all(|f| f.verdict == Verdict::Right));
        // Nothing answered: every field missing, no marks.
        let graded = grade(&q, &solution, &[]);
        assert_eq!(graded.marks(), 0);
        assert!(graded.fields.iter().all(|f| f.verdict == Verdict::Missing));
    }
}

#[test]
fn later_steps_worked_from_a_wrong_b_follow_through_and_earn_their_marks() {
    // b = −8 (the 2 dropped) and every later step worked from it: the
    // discriminant 64 − 60 = 4, the roots (8 ± 2)/2 = 3 and 5, outside,
    // P = E + 3D = (0, 0, −5), N = P − C (the same direction as the
    // working's).
    let q = outside_ray();
    let answers = answers_with(
        &q,
        &json!({"b": -8, "discriminant": 4, "t1": 3, "t2": 5, "point": [0, 0, -5],
                "normal": [0, 0, -5]}),
    );
    let graded = grade(&q, &q.solve().unwrap(), &answers);
    assert_eq!(
        verdicts(&graded),
        [
            ("a", "right"),
            ("b", "wrong"),
            ("c", "right"),
            ("discriminant", "follows"),
            ("t1", "follows"),
            ("t2", "follows"),
            ("case", "right"),
            ("point", "follows"),
            ("normal", "right"),
        ]
    );
    // Only b's 2 marks are lost.
    assert_eq!((graded.marks(), graded.out_of()), (11, 13));
    let b = &graded.fields[1];
    assert_eq!(b.mistake, Some("ray.b_factor"));
    assert!(b.feedback.as_deref().unwrap().contains("twice (E − C)·D"));
    assert_eq!(graded.first_wrong_index, Some(1));
    // A later step that does not follow from b = −8 earns nothing.
    let answers = answers_with(&q, &json!({"b": -8, "discriminant": 5}));
    let graded = grade(&q, &q.solve().unwrap(), &answers);
    assert_eq!(graded.fields[3].verdict, Verdict::Wrong);
}

#[test]
fn an_earlier_value_that_leaves_nothing_to_work_earns_no_follow_through() {
    let q = outside_ray();
    let solution = q.solve().unwrap();
    // a = 0: no quadratic. Its "discriminant" b² = 256 is not credited.
    let graded = grade(
        &q,
        &solution,
        &answers_with(&q, &json!({"a": 0, "discriminant": 256})),
    );
    let disc = &graded.fields[3];
    assert_eq!(disc.verdict, Verdict::Wrong);
    assert!(
        disc.feedback.as_deref().unwrap().contains("a = 0"),
        "{disc:?}"
    );
    // A b that makes the discriminant negative leaves no roots, no case but
    // a miss and no hit: the discriminant follows, the rest earn nothing.
    let graded = grade(
        &q,
        &solution,
        &answers_with(
            &q,
            &json!({"b": 2, "discriminant": -56, "t1": null, "t2": null, "case": "miss",
                    "point": null, "normal": null}),
        ),
    );
    assert_eq!(
        verdicts(&graded),
        [
            ("a", "right"),
            ("b", "wrong"),
            ("c", "right"),
            ("discriminant", "follows"),
            ("t1", "wrong"),
            ("t2", "wrong"),
            ("case", "wrong"),
            ("point", "wrong"),
            ("normal", "wrong"),
        ]
    );
    assert!(
        graded.fields[4]
            .feedback
            .as_deref()
            .unwrap()
            .contains("leaves no roots")
    );
    assert_eq!(graded.marks(), 1 + 2 + 1);
    // So does c = 0 (a root of 0 for free), and an odd triangle count.
    let graded = grade(
        &q,
        &solution,
        &answers_with(&q, &json!({"c": 0, "discriminant": 256})),
    );
    assert_eq!(graded.fields[3].verdict, Verdict::Wrong);
    let counts = question(
        Kind::SphereCounts,
        &json!({"base": "icosahedron", "level": 1}),
    );
    let graded = grade(
        &counts,
        &counts.solve().unwrap(),
        &answers_with(
            &counts,
            &json!({"triangles": 81, "edges": 121, "vertices": 42}),
        ),
    );
    assert_eq!(graded.fields[1].verdict, Verdict::Wrong);
}

#[test]
fn follow_through_reaches_the_sphere_counts() {
    // The icosahedron split twice: F = 320, E = 480, V = 162. With F = 80
    // (one split), E = 120 and V = 42 follow.
    let q = question(
        Kind::SphereCounts,
        &json!({"base": "icosahedron", "level": 2}),
    );
    let graded = grade(
        &q,
        &q.solve().unwrap(),
        &answers_with(&q, &json!({"triangles": 80, "edges": 120, "vertices": 42})),
    );
    assert_eq!(
        verdicts(&graded),
        [
            ("vertices", "follows"),
            ("edges", "follows"),
            ("triangles", "wrong")
        ]
    );
    // The UV sphere for D = 100: m = 10, n = 7, F = 100. With m = 9: n = 2
    // + floor(100/18) = 7 is right, F = 2·9·5 = 90 follows.
    let q = question(Kind::SphereUv, &json!({"budget": 100}));
    let graded = grade(
        &q,
        &q.solve().unwrap(),
        &answers_with(&q, &json!({"segments": 9, "triangles": 90})),
    );
    assert_eq!(
        verdicts(&graded),
        [
            ("segments", "wrong"),
            ("rings", "right"),
            ("triangles", "follows")
        ]
    );
    // The level for D = 1000 from the octahedron: n = 3, F = 512; n = 4 is
    // one too many, and its 2048 follows.
    let q = question(
        Kind::SphereLevel,
        &json!({"base": "octahedron", "budget": 1000}),
    );
    let graded = grade(
        &q,
        &q.solve().unwrap(),
        &answers_with(&q, &json!({"level": 4, "triangles": 2048})),
    );
    assert_eq!(
        verdicts(&graded),
        [("level", "wrong"), ("triangles", "follows")]
    );
    assert_eq!(graded.fields[0].mistake, Some("sphere.level_off_by_one"));
    assert_eq!(graded.marks(), 1);
}

/// A question, a slip and the mistake it is named as.
fn named(q: &Question, changes: &Json) -> Vec<(&'static str, &'static str)> {
    let graded = grade(q, &q.solve().unwrap(), &answers_with(q, changes));
    graded
        .fields
        .iter()
        .filter_map(|f| f.mistake.map(|m| (f.field.name, m)))
        .collect()
}

#[test]
fn the_issues_common_slips_are_named() {
    let out = outside_ray();
    assert_eq!(named(&out, &json!({"b": 16})), [("b", "ray.b_sign")]);
    assert_eq!(named(&out, &json!({"b": -8})), [("b", "ray.b_factor")]);
    assert_eq!(named(&out, &json!({"c": 57})), [("c", "ray.c_radius")]);
    assert_eq!(
        named(&out, &json!({"t1": 2, "t2": 30})),
        [("t1", "ray.roots_over_a"), ("t2", "ray.roots_over_a")]
    );
    assert_eq!(
        named(&out, &json!({"t1": 15, "t2": 1})),
        [("t1", "ray.roots_unsorted"), ("t2", "ray.roots_unsorted")]
    );
    // Outside, the far root's point E + 15D.
    assert_eq!(
        named(&out, &json!({"point": [0, 0, 7]})),
        [("point", "ray.root_choice")]
    );
    // The eye inside: E = 0, D = (0, 0, 1), r = 2: t = −2 and 2, P = (0,
    // 0, 2), N = C − P = (0, 0, −2).
    let inside = question(
        Kind::RaySolve,
        &json!({"eye": [0, 0, 0], "dir": [0, 0, 1], "center": [0, 0, 0], "radius": 2}),
    );
    assert_eq!(
        named(&inside, &json!({"normal": [0, 0, 2]})),
        [("normal", "ray.normal_inside")]
    );
    assert_eq!(
        named(&inside, &json!({"point": [0, 0, -2]})),
        [("point", "ray.root_choice")]
    );
    // Behind: E = (0, 0, 5), D = (0, 0, 1), r = 3: t = −8 and −2.
    let behind = question(
        Kind::RaySolve,
        &json!({"eye": [0, 0, 5], "dir": [0, 0, 1], "center": [0, 0, 0], "radius": 3}),
    );
    assert_eq!(
        named(&behind, &json!({"point": [0, 0, 3]})),
        [("point", "ray.behind_hit")]
    );
    assert_eq!(
        named(&behind, &json!({"case": "outside"})),
        [("case", "ray.behind_hit")]
    );
    // The UV sphere for D = 100 (m = 10, n = 7, F = 100).
    let uv = question(Kind::SphereUv, &json!({"budget": 100}));
    assert_eq!(
        named(&uv, &json!({"triangles": 50})),
        [("triangles", "sphere.uv_factor")]
    );
    assert_eq!(
        named(&uv, &json!({"triangles": 140})),
        [("triangles", "sphere.uv_poles")]
    );
    assert_eq!(
        named(&uv, &json!({"rings": 5, "triangles": 60})),
        [("rings", "sphere.uv_rings_poles")]
    );
    let counts = question(
        Kind::SphereCounts,
        &json!({"base": "icosahedron", "level": 2}),
    );
    assert_eq!(
        named(&counts, &json!({"edges": 960})),
        [("edges", "sphere.edges_not_halved")]
    );
    assert_eq!(
        named(&counts, &json!({"vertices": 160})),
        [("vertices", "sphere.vertices_euler")]
    );
    let level = question(
        Kind::SphereLevel,
        &json!({"base": "octahedron", "budget": 1000}),
    );
    assert_eq!(
        named(&level, &json!({"level": 2, "triangles": 128})),
        [("level", "sphere.level_off_by_one")]
    );
    // The 4-point rule on P0 … P3 = (0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 16,
    // 0): the working's point is (1.5, −1, 0); with 9/16 and −1/16
    // exchanged, −1/16·(3, 0, 0) + 9/16·(3, 16, 0) = (1.5, 9, 0).
    let edge = question(
        Kind::EdgePoint,
        &json!({"points": [[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 16, 0]]}),
    );
    assert_eq!(
        named(&edge, &json!({"point": [1.5, 9, 0]})),
        [("point", "subdivision.weights_swapped")]
    );
    // The face point of a grid flat but for one raised corner beyond the
    // face: the tensor product gives it 1/256, the mean of the side points
    // nothing.
    let mut grid = [[[0.0; 3]; 4]; 4];
    for (i, row) in grid.iter_mut().enumerate() {
        for (j, p) in row.iter_mut().enumerate() {
            *p = [j as f64, 0.0, i as f64];
        }
    }
    grid[3][3][1] = 256.0;
    let face = question(Kind::FacePoint, &json!({ "grid": grid }));
    assert_eq!(
        face.solve().unwrap().answer[0].1,
        Value::Vector([1.5, 1.0, 1.5])
    );
    assert_eq!(
        named(&face, &json!({"point": [1.5, 0, 1.5]})),
        [("point", "subdivision.face_not_product")]
    );
    // The exam's weights at valence 5: 0, −1/32, −1/32, 0.
    let v5 = question(Kind::EvWeights, &json!({"valence": 5}));
    assert_eq!(
        named(&v5, &json!({"weights": [0, "-1/80", "-1/80", 0]})),
        [("weights", "subdivision.ev_valence")]
    );
    assert_eq!(
        named(
            &v5,
            &json!({"weights": ["-1/64", "-1/64", "-1/64", "-1/64"]})
        ),
        [("weights", "subdivision.ev_all_neighbours")]
    );
    let v3 = question(Kind::EvWeights, &json!({"valence": 3}));
    assert_eq!(
        named(&v3, &json!({"weights": [0, 0]})),
        [("weights", "subdivision.ev_valence3")]
    );
}

#[test]
fn every_anticipated_slip_is_named_when_made_alone_and_every_id_comes_up() {
    let mut seen = std::collections::BTreeSet::new();
    for q in all_generated() {
        let solution = q.solve().unwrap();
        let right = answers_with(&q, &json!({}));
        let carried = marking::Carried::new(&solution, &right);
        for slip in marking::anticipated(&q.given, &carried) {
            let field = q.kind().field(slip.field).unwrap();
            let expected = solution.value(slip.field).unwrap();
            if expected.accepts(field.shape, &slip.value) {
                continue; // The slip changes nothing in this question.
            }
            let mut answers = right.clone();
            answers
                .iter_mut()
                .find(|(n, _)| *n == slip.field)
                .unwrap()
                .1 = slip.value.clone();
            let graded = grade(&q, &solution, &answers);
            let f = graded
                .fields
                .iter()
                .find(|f| f.field.name == slip.field)
                .unwrap();
            assert_eq!(f.verdict, Verdict::Wrong, "{} {:?}", slip.id, q.given);
            assert!(
                f.mistake.is_some(),
                "{} not named in {:?}",
                slip.id,
                q.given
            );
            assert!(marking::MISTAKE_IDS.contains(&f.mistake.unwrap()));
            seen.insert(slip.id);
        }
    }
    let ids: std::collections::BTreeSet<&str> = marking::MISTAKE_IDS.iter().copied().collect();
    assert_eq!(
        seen, ids,
        "every mistake id comes up in the generated questions"
    );
}

#[test]
fn the_grades_json_gives_verdicts_marks_and_mistakes() {
    let q = outside_ray();
    let graded = grade(
        &q,
        &q.solve().unwrap(),
        &answers_with(&q, &json!({"b": -8})),
    );
    let json = graded.to_json("q1");
    // Only b is wrong: the later steps are the working's, right.
    assert_eq!(json["marks"], 11);
    assert_eq!(json["out_of"], 13);
    let b = &json["fields"]["b"];
    assert_eq!(b["verdict"], "wrong");
    assert_eq!(
        (b["marks"].as_u64(), b["out_of"].as_u64()),
        (Some(0), Some(2))
    );
    assert_eq!(b["mistake"], "ray.b_factor");
    assert!(b["feedback"].is_string());
    let a = &json["fields"]["a"];
    assert_eq!(
        (a["verdict"].as_str(), a["marks"].as_u64()),
        (Some("right"), Some(1))
    );
    assert!(a.get("mistake").is_none() && a.get("feedback").is_none());
    // Today's fields keep their meaning.
    assert_eq!(b["correct"], false);
    assert_eq!(b["expected"], -16.0);
    assert_eq!(b["given"], -8.0);
    assert_eq!(b["answered"], true);
}

/// The right answers with `slip` made, and every later field (in the
/// working's step order) worked again from it where the kind's working
/// does that, as a student who slips once and works on correctly writes.
fn worked_on_from(q: &Question, solution: &Solution, slip: &Anticipated) -> Answers {
    let mut answers = answers_with(q, &json!({}));
    answers
        .iter_mut()
        .find(|(n, _)| *n == slip.field)
        .unwrap()
        .1 = slip.value.clone();
    let slip_step = solution
        .steps
        .iter()
        .position(|s| s.fields.contains(&slip.field))
        .unwrap();
    for step in solution.steps.iter().skip(slip_step + 1) {
        for field in &step.fields {
            let carried = marking::Carried::new(solution, &answers);
            if let Some(marking::Rework::Value(value)) = marking::rework(&q.given, field, &carried)
            {
                answers.iter_mut().find(|(n, _)| n == field).unwrap().1 = value;
            }
        }
    }
    answers
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

    /// For random seeds of every kind at both difficulties: each
    /// anticipated mistake, made and worked on from, is named on its field
    /// (wrong, no marks), and each later field that then differs from the
    /// working but follows from the slip is `follows` with its marks; a
    /// later field whose rework is degenerate is wrong and says why.
    #[test]
    fn an_injected_mistake_is_named_and_what_follows_from_it_is_follows(
        seed in proptest::prelude::any::<u64>(),
        kind in 0..Kind::ALL.len(),
        harder in proptest::prelude::any::<bool>(),
    ) {
        let kind = Kind::ALL[kind];
        let difficulty = if harder { Difficulty::Harder } else { Difficulty::Exam };
        let q = generate(kind.topic(), Some(kind), difficulty, seed, 1).unwrap().remove(0);
        let solution = q.solve().unwrap();
        let right = answers_with(&q, &json!({}));
        for slip in marking::anticipated(&q.given, &marking::Carried::new(&solution, &right)) {
            let field = q.kind().field(slip.field).unwrap();
            if solution.value(slip.field).unwrap().accepts(field.shape, &slip.value) {
                continue; // The slip changes nothing in this question.
            }
            let answers = worked_on_from(&q, &solution, &slip);
            let graded = grade(&q, &solution, &answers);
            let at = |name: &str| graded.fields.iter().find(|f| f.field.name == name).unwrap();
            let slipped = at(slip.field);
            proptest::prop_assert_eq!(slipped.verdict, Verdict::Wrong, "{} {:?}", slip.id, q.given);
            proptest::prop_assert_eq!(slipped.marks, 0);
            // Named as this mistake, or as another that gives the same value.
            let named = slipped.mistake.expect("a mistake is named");
            let carried = marking::Carried::new(&solution, &right);
            proptest::prop_assert!(
                named == slip.id
                    || marking::anticipated(&q.given, &carried).iter().any(|other| {
                        other.id == named
                            && other.field == slip.field
                            && other.value.accepts(field.shape, &slip.value)
                    }),
                "{} named {} in {:?}", slip.id, named, q.given
            );
            let slip_step = solution.steps.iter().position(|s| s.fields.contains(&slip.field)).unwrap();
            for step in solution.steps.iter().skip(slip_step + 1) {
                for name in &step.fields {
                    let f = at(name);
                    let carried = marking::Carried::new(&solution, &answers);
                    match marking::rework(&q.given, name, &carried) {
                        Some(marking::Rework::Value(_)) if !f.correct => {
                            proptest::prop_assert_eq!(f.verdict, Verdict::Follows, "{} after {} in {:?}", name, slip.id, q.given);
                            proptest::prop_assert_eq!(f.marks, f.field.marks);
                        }
                        Some(marking::Rework::Degenerate(_)) if !f.correct => {
                            proptest::prop_assert_eq!(f.verdict, Verdict::Wrong);
                            proptest::prop_assert!(f.feedback.is_some());
                        }
                        _ => proptest::prop_assert!(f.correct, "{} after {} in {:?}", name, slip.id, q.given),
                    }
                }
            }
        }
    }
}
