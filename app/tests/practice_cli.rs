//! `gfxlab practice` and `gfxlab practice grade`, run as a script would run
//! them.

use std::process::Output;

use serde_json::{Value, json};

mod common;
use common::{gfxlab, temp_path};

fn run(args: &[&str]) -> Output {
    gfxlab().args(args).output().expect("run gfxlab")
}

fn json_of(args: &[&str]) -> Value {
    let output = run(args);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).expect("valid JSON")
}

fn write(name: &str, json: &Value) -> String {
    let path = temp_path(name);
    let text = serde_json::to_string_pretty(json).expect("JSON values print");
    std::fs::write(&path, text).expect("write to the temporary folder");
    path.display().to_string()
}

/// Exit 2, nothing on stdout, and stderr saying each of `needles`.
fn refused(args: &[&str], needles: &[&str]) {
    let output = run(args);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(output.stdout.is_empty(), "{args:?} printed to stdout");
    for needle in needles {
        assert!(stderr.contains(needle), "{args:?}: {stderr} lacks {needle}");
    }
}

/// `practice grade` of these files is refused as [`refused`] says.
fn grade_refused(questions: &str, answers: &str, needles: &[&str]) {
    refused(
        &[
            "practice",
            "grade",
            "--questions",
            questions,
            "--answers",
            answers,
        ],
        needles,
    );
}

#[test]
fn practice_json_follows_the_contract_and_the_seed_gives_the_same_questions() {
    let args = [
        "practice", "--topic", "ray", "--seed", "7", "--count", "3", "--json",
    ];
    let json = json_of(&args);
    assert_eq!(json, json_of(&args), "same seed, same questions");
    assert_eq!(json["seed"], 7);
    let questions = json["questions"].as_array().unwrap();
    assert_eq!(questions.len(), 3);
    for (i, q) in questions.iter().enumerate() {
        assert_eq!(q["id"], format!("q{}", i + 1));
        assert_eq!(q["topic"], "ray");
        assert_eq!(q["kind"], "ray.solve");
        assert!(q["prompt"].as_str().unwrap().contains("radius r ="));
        let given: Vec<&str> = q["given"]
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        assert_eq!(given, ["center", "dir", "eye", "radius"]);
        let answer: Vec<&str> = q["answer"]
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        let mut fields = vec![
            "a",
            "b",
            "c",
            "discriminant",
            "t1",
            "t2",
            "case",
            "point",
            "normal",
        ];
        fields.sort_unstable();
        assert_eq!(answer, fields);
        for step in q["steps"].as_array().unwrap() {
            assert!(step["text"].is_string());
            assert!(step.get("value").is_some());
        }
    }
    // The first question of seed 7, as core's test pins it: a miss.
    assert_eq!(
        questions[0]["given"],
        json!({"eye": [-4.0, -4.0, -3.0], "dir": [1.0, -2.0, 1.0], "center": [-3.0, 1.0, 2.0],
               "radius": 2.0})
    );
    assert_eq!(questions[0]["answer"]["case"], "miss");
    assert_eq!(questions[0]["answer"]["t1"], Value::Null);

    let other = json_of(&[
        "practice",
        "--topic",
        "subdivision",
        "--kind",
        "subdivision.ev_weights",
        "--difficulty",
        "harder",
        "--seed",
        "1",
        "--json",
    ]);
    assert_eq!(
        other["questions"].as_array().unwrap().len(),
        5,
        "five by default"
    );
    for q in other["questions"].as_array().unwrap() {
        assert_eq!(q["kind"], "subdivision.ev_weights");
    }
}

#[test]
fn grading_marks_each_field_and_names_the_first_wrong_step() {
    let questions = json_of(&[
        "practice",
        "--topic",
        "ray",
        "--kind",
        "ray.solve",
        "--seed",
        "11",
        "--count",
        "2",
        "--json",
    ]);
    let q = write("ray-questions.json", &questions);
    let right = questions["questions"][0]["answer"].clone();
    let mut wrong = questions["questions"][1]["answer"].clone();
    let b = wrong["b"].as_f64().unwrap();
    wrong["b"] = json!(b / 2.0 + 1.0);
    let a = write(
        "ray-answers.json",
        &json!({"answers": {"q1": right, "q2": wrong}}),
    );
    let graded = json_of(&[
        "practice",
        "grade",
        "--questions",
        &q,
        "--answers",
        &a,
        "--json",
    ]);
    assert_eq!(graded["score"], 1);
    assert_eq!(graded["total"], 2);
    let results = graded["results"].as_array().unwrap();
    assert_eq!(results[0]["id"], "q1");
    assert_eq!(results[0]["correct"], true);
    assert_eq!(results[0]["first_wrong_step"], Value::Null);
    assert_eq!(results[1]["correct"], false);
    let fields = results[1]["fields"].as_object().unwrap();
    let wrong_fields: Vec<&str> = fields
        .iter()
        .filter(|(_, f)| f["correct"] == false)
        .map(|(name, _)| name.as_str())
        .collect();
    assert_eq!(wrong_fields, ["b"]);
    assert_eq!(fields["b"]["expected"], json!(b));
    assert_eq!(fields["b"]["given"], json!(b / 2.0 + 1.0));
    let step = results[1]["first_wrong_step"].as_str().unwrap();
    assert!(step.starts_with("b = 2(E − C)·D: you have "), "{step}");
    // The later fields are the working's, so nothing follows from the b.
    assert!(
        step.ends_with(&format!("the working gives {}", fmt(b))),
        "{step}"
    );
    // The marks: each field and result, and in all (ray.solve is worth 13;
    // b's 2 marks are lost).
    assert_eq!(
        (graded["marks"].as_u64(), graded["out_of"].as_u64()),
        (Some(24), Some(26))
    );
    assert_eq!(
        (results[1]["marks"].as_u64(), results[1]["out_of"].as_u64()),
        (Some(11), Some(13))
    );
    assert_eq!(fields["b"]["verdict"], "wrong");
    assert_eq!(
        (
            fields["b"]["marks"].as_u64(),
            fields["b"]["out_of"].as_u64()
        ),
        (Some(0), Some(2))
    );
    assert_eq!(fields["a"]["verdict"], "right");
    assert_eq!(fields["a"]["marks"], 1);

    // Without --json: a report a student reads.
    let output = run(&["practice", "grade", "--questions", &q, "--answers", &a]);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success());
    assert!(text.contains("q2 (ray.solve): wrong"), "{text}");
    assert!(text.contains("First wrong step: b = 2(E − C)·D"), "{text}");
    assert!(
        text.trim_end()
            .ends_with("Score: 1 of 2 right; 24 of 26 marks (92 %)"),
        "{text}"
    );
}

/// A number as the working writes it, for the whole and half numbers of
/// the exam's draws.
fn fmt(x: f64) -> String {
    let text = if x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x}")
    };
    text.replace('-', "\u{2212}")
}

#[test]
fn grading_gives_follow_through_and_names_the_mistake() {
    // E = (0, 0, −8), D = (0, 0, 1), C = 0, r = 7: b = −16. A student who
    // drops the 2 (b = −8) and works on from it: the discriminant 4, the
    // roots 3 and 5 and the point (0, 0, −5) follow.
    let q = write(
        "ft-questions.json",
        &json!({"questions": [{"id": "q1", "kind": "ray.solve", "given": {
            "eye": [0, 0, -8], "dir": [0, 0, 1], "center": [0, 0, 0], "radius": 7}}]}),
    );
    let a = write(
        "ft-answers.json",
        &json!({"answers": {"q1": {"a": 1, "b": -8, "c": 15, "discriminant": 4, "t1": 3,
            "t2": 5, "case": "outside", "point": [0, 0, -5], "normal": [0, 0, -1]}}}),
    );
    let graded = json_of(&[
        "practice",
        "grade",
        "--questions",
        &q,
        "--answers",
        &a,
        "--json",
    ]);
    let fields = &graded["results"][0]["fields"];
    for (name, verdict) in [
        ("b", "wrong"),
        ("discriminant", "follows"),
        ("t1", "follows"),
        ("t2", "follows"),
        ("point", "follows"),
        ("normal", "right"),
    ] {
        assert_eq!(fields[name]["verdict"], verdict, "{name}");
    }
    assert_eq!(fields["b"]["mistake"], "ray.b_factor");
    assert!(
        fields["b"]["feedback"]
            .as_str()
            .unwrap()
            .contains("2(E − C)·D")
    );
    assert_eq!(fields["point"]["marks"], 2);
    assert_eq!(
        (graded["marks"].as_u64(), graded["out_of"].as_u64()),
        (Some(11), Some(13))
    );
    let output = run(&["practice", "grade", "--questions", &q, "--answers", &a]);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("t1             ft      1/1"), "{text}");
    assert!(text.contains("[ray.b_factor]"), "{text}");
}

#[test]
fn a_question_written_by_hand_is_graded_from_what_it_gives() {
    // The questions file says the answer is 7 segments: the grader works it
    // out again (m = ⌊√1000⌋ = 31) and never trusts it.
    let q = write(
        "hand-questions.json",
        &json!({"questions": [
            {"id": "uv", "kind": "sphere.uv", "given": {"budget": 1000},
             "answer": {"segments": 7, "rings": 7, "triangles": 7}},
            {"id": "w5", "kind": "subdivision.ev_weights", "given": {"valence": 5}},
            {"id": "in", "kind": "ray.solve",
             "given": {"eye": [0, 0, 1], "dir": [0, 0, 1], "center": [0, 0, 0], "radius": 3}}
        ]}),
    );
    let a = write(
        "hand-answers.json",
        &json!({"answers": {
            "uv": {"segments": "31", "rings": 18, "triangles": 992},
            "w5": {"weights": [0, "-1/32", "−1/32", 0]},
            "in": {"a": 1, "b": "2", "c": -8, "discriminant": 36, "t1": -4, "t2": 2,
                   "case": "inside", "point": [0, 0, 3], "normal": [0, 0, "-1/3"]}
        }}),
    );
    let graded = json_of(&[
        "practice",
        "grade",
        "--questions",
        &q,
        "--answers",
        &a,
        "--json",
    ]);
    assert_eq!(graded["score"], 3, "{graded:#}");
    assert_eq!(graded["results"][0]["fields"]["segments"]["expected"], 31);
}

#[test]
fn bad_files_and_fields_exit_2_naming_the_file_and_the_field() {
    let good = write(
        "good-questions.json",
        &json!({"questions": [{"id": "q1", "kind": "sphere.uv", "given": {"budget": 1000}}]}),
    );
    let answers = write(
        "good-answers.json",
        &json!({"answers": {"q1": {"segments": 31}}}),
    );
    let missing = temp_path("no-such-file.json").display().to_string();
    grade_refused(&missing, &answers, &["no-such-file.json"]);
    let broken = temp_path("broken.json");
    std::fs::write(&broken, "{\"questions\": [").unwrap();
    let broken = broken.display().to_string();
    grade_refused(&broken, &answers, &["broken.json", "not valid JSON"]);
    let unknown_kind = write(
        "unknown-kind.json",
        &json!({"questions": [{"id": "q1", "kind": "sphere.cube", "given": {}}]}),
    );
    grade_refused(
        &unknown_kind,
        &answers,
        &["unknown-kind.json", "questions[0].kind", "sphere.cube"],
    );
    let bad_given = write(
        "bad-given.json",
        &json!({"questions": [{"id": "q1", "kind": "ray.solve",
            "given": {"eye": [0, 0, 0], "dir": [0, 0, 0], "center": [0, 0, 5], "radius": 1}}]}),
    );
    grade_refused(
        &bad_given,
        &answers,
        &["bad-given.json", "questions[0].given.dir", "zero vector"],
    );
    let unknown_field = write(
        "unknown-field.json",
        &json!({"answers": {"q1": {"segments": 31, "m": 31}}}),
    );
    grade_refused(
        &good,
        &unknown_field,
        &[
            "unknown-field.json",
            "answers.q1.m",
            "not a field of sphere.uv",
        ],
    );
    let bad_value = write(
        "bad-value.json",
        &json!({"answers": {"q1": {"segments": "thirty"}}}),
    );
    grade_refused(
        &good,
        &bad_value,
        &["bad-value.json", "answers.q1.segments", "whole number"],
    );
    let unknown_id = write(
        "unknown-id.json",
        &json!({"answers": {"q9": {"segments": 31}}}),
    );
    grade_refused(&good, &unknown_id, &["unknown-id.json", "answers.q9"]);
    refused(
        &["practice", "--topic", "sphere", "--kind", "ray.solve"],
        &["ray.solve is a question of topic ray"],
    );
    refused(
        &["practice", "--topic", "ray", "--count", "0"],
        &["--count"],
    );
    refused(&["practice", "--topic", "shading"], &["shading"]);
}

#[test]
fn the_worksheet_puts_the_worked_answers_on_a_page_of_their_own() {
    let output = run(&[
        "practice", "--topic", "sphere", "--seed", "3", "--count", "3",
    ]);
    assert!(output.status.success());
    let text = String::from_utf8(output.stdout).unwrap();
    let (questions, answers) = text
        .split_once('\u{c}')
        .expect("a form feed between the pages");
    assert!(questions.starts_with("gfxlab practice: sphere questions, exam difficulty, seed 3"));
    assert!(questions.matches("____").count() >= 6, "{questions}");
    assert!(!questions.contains("Answer:"));
    assert!(answers.contains("Worked answers (seed 3)"));
    assert_eq!(answers.matches("Answer: ").count(), 3, "{answers}");
    for line in text.lines() {
        assert!(line.chars().count() <= 78, "too long: {line}");
    }
}

/// The labels of an SVG's text elements.
fn svg_texts(svg: &str) -> Vec<String> {
    let mut texts = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find("<text") {
        let after = &rest[start..];
        let open_end = after.find('>').expect("a text element's tag ends") + 1;
        let close = after.find("</text>").expect("a text element is closed");
        texts.push(after[open_end..close].to_owned());
        rest = &after[close..];
    }
    texts
}

#[test]
fn the_html_sheet_has_each_question_its_figure_and_the_worked_answers_after() {
    let path = std::env::temp_dir().join(format!("gfxlab-sheet-{}.html", std::process::id()));
    let out = path.to_str().unwrap();
    let output = run(&[
        "practice", "--topic", "ray", "--seed", "3", "--count", "3", "--format", "html", "--out",
        out,
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let html = std::fs::read_to_string(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert_eq!(html.matches("<section class=\"question\">").count(), 3);
    assert_eq!(html.matches("<figure><svg").count(), 3);
    assert_eq!(
        html.matches("[13 marks]").count(),
        6,
        "each question and its worked answer"
    );
    // The answers come after every question, from a page of their own.
    let answers = html.find("<section class=\"answers\">").unwrap();
    assert!(html.rfind("<section class=\"question\">").unwrap() < answers);
    assert!(html.contains(".answers { break-before: page;"));
    // The questions are the JSON's, and each worked answer gives its values.
    let questions = json_of(&[
        "practice", "--topic", "ray", "--seed", "3", "--count", "3", "--json",
    ]);
    for q in questions["questions"].as_array().unwrap() {
        let prompt = q["prompt"].as_str().unwrap().replace('"', "&quot;");
        assert!(html[..answers].contains(&prompt), "{prompt}");
    }
    // The figure hides what the question asks, as the practice panel does:
    // the same scene drawn by `gfxlab figure` labels the roots, the sheet's
    // does not.
    let figure = html[..answers].split("<figure>").nth(1).unwrap();
    let figure = &figure[..figure.find("</figure>").unwrap()];
    let labels = svg_texts(figure);
    assert!(labels.iter().any(|t| t == "E + D"), "{labels:?}");
    let given = &questions["questions"][0]["given"];
    let v = |key: &str| {
        let p = given[key].as_array().unwrap();
        format!("{},{},{}", p[0], p[1], p[2])
    };
    let svg_path = std::env::temp_dir().join(format!("gfxlab-sheet-{}.svg", std::process::id()));
    let output = run(&[
        "figure",
        "--topic",
        "ray",
        "--eye",
        &v("eye"),
        "--dir",
        &v("dir"),
        "--center",
        &v("center"),
        "--radius",
        &given["radius"].to_string(),
        "--diagram",
        "section",
        "--out",
        svg_path.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let shown = svg_texts(&std::fs::read_to_string(&svg_path).unwrap());
    std::fs::remove_file(&svg_path).unwrap();
    let answer_labels = |labels: &[String]| {
        labels
            .iter()
            .filter(|t| t.starts_with("t1") || t.starts_with("t2") || t.starts_with("N ="))
            .count()
    };
    assert!(answer_labels(&shown) > 0, "{shown:?}");
    assert_eq!(answer_labels(&labels), 0, "{labels:?}");
}
