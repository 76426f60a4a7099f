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
        let graded = grade(&solution, &right);
        assert!(graded.correct, "{:?}", q.given);
        assert_eq!(graded.first_wrong_step, None);
        for (i, (field, value)) in solution.answer.iter().enumerate() {
            let mut answers = right.clone();
            answers[i].1 = perturbed(field.shape, value);
            let graded = grade(&solution, &answers);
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
    let graded = grade(&q.solve().unwrap(), &answers);
    assert_eq!(
        graded.first_wrong_step.as_deref(),
        Some(
            "b = 2(E − C)·D: you have −5, the working gives −10; everything after it follows \
             from it"
        )
    );
    // Fields left out are wrong too, and read as not answered.
    let case = graded
        .fields
        .iter()
        .find(|f| f.field.name == "case")
        .unwrap();
    assert!(!case.correct && case.given.is_none());
    let graded = grade(&q.solve().unwrap(), &[]);
    assert_eq!(
        graded.first_wrong_step.as_deref(),
        Some(
            "a = D·D: you have not answered it, the working gives 1; everything after it follows from it"
        )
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
        assert!(grade(&solution, &answers).correct, "{answer}");
    }
    // 1e-6 relative is the line: −1/48 off by 2e-6 relative is wrong.
    let off = answers_from_json(
        Kind::EvWeights,
        &json!({"weights": [0, -1.0 / 48.0 * (1.0 + 2e-6), "-1/48", "-1/48", 0]}),
    )
    .unwrap();
    assert!(!grade(&solution, &off).correct);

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
    assert!(grade(&q.solve().unwrap(), &answers).correct);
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
