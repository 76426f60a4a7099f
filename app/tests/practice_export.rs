//! `gfxlab practice export`: Moodle XML, GIFT and QTI 2.1 read back (XML
//! with roxmltree, the package with the zip crate; GIFT is also parsed by
//! the gift-pegjs package in `scripts/gift_check`): N questions give N
//! distinct items naming their kind and seed, the exported right answers
//! re-grade to full marks, and each number's tolerance is the grader's (a
//! value 0.99 of it away is right, 1.01 of it away wrong).

#![allow(
    clippy::unwrap_used,
    reason = "the helpers read what the tests wrote: a panic there is a test failure with a clear location"
)]

use std::io::Read as _;

use gfxlab_core::practice::{self, Difficulty, Question, Shape, Topic, Value};

mod common;
use common::{gfxlab, temp_path};

/// One exported answer.
#[derive(Clone, Debug, PartialEq)]
enum Part {
    Number { value: f64, tolerance: f64 },
    Choice(String),
    None,
}

/// Exports `count` questions of `topic` from `seed` as `format`, and the
/// file's bytes.
fn export(topic: &str, seed: u64, count: usize, format: &str) -> Vec<u8> {
    let path = temp_path(&format!("export-{topic}-{seed}-{count}.{format}"));
    let output = gfxlab()
        .args([
            "practice",
            "export",
            "--topic",
            topic,
            "--seed",
            &seed.to_string(),
            "--count",
            &count.to_string(),
            "--format",
            format,
            "--out",
            path.to_str().unwrap(),
        ])
        .output()
        .expect("run gfxlab");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    std::fs::read(&path).expect("the export is written")
}

/// The questions an export of these arguments holds.
fn questions(topic: &str, seed: u64, count: usize) -> Vec<Question> {
    let topic = Topic::from_id(topic).unwrap();
    practice::generate(topic, None, Difficulty::Exam, seed, count).unwrap()
}

/// The parts of a Cloze question text, in order: `{w:NUMERICAL:=v:t}`,
/// `{w:MULTICHOICE:=a~b}`, `{w:SHORTANSWER:=none}`.
fn cloze_parts(text: &str) -> Vec<Part> {
    let mut parts = Vec::new();
    for segment in text.split('{').skip(1) {
        let inner = &segment[..segment.find('}').expect("a Cloze part is closed")];
        let mut fields = inner.splitn(3, ':');
        let (_weight, kind, answer) = (fields.next(), fields.next(), fields.next().unwrap());
        parts.push(match kind {
            Some("NUMERICAL") => {
                let (value, tolerance) = answer.trim_start_matches('=').split_once(':').unwrap();
                Part::Number {
                    value: value.parse().unwrap(),
                    tolerance: tolerance.parse().unwrap(),
                }
            }
            Some("MULTICHOICE") => Part::Choice(
                answer
                    .split('~')
                    .find_map(|c| c.strip_prefix('='))
                    .unwrap()
                    .to_owned(),
            ),
            Some("SHORTANSWER") => {
                assert_eq!(answer, "=none");
                Part::None
            }
            other => panic!("an unknown Cloze part {other:?}"),
        });
    }
    parts
}

/// The answers of `q` from its parts, in order, each kind of part as it
/// comes.
fn rebuild(q: &Question, parts: &[Part]) -> practice::Answers {
    let solution = q.solve().unwrap();
    let mut queue = parts.iter();
    let mut answers = Vec::new();
    for (field, expected) in &solution.answer {
        let mut number = || match queue.next() {
            Some(Part::Number { value, .. }) => *value,
            other => panic!("{}: expected a number, got {other:?}", field.name),
        };
        let value = match (expected, field.shape) {
            (Value::Nothing, _) => match queue.next() {
                Some(Part::None) => Value::Nothing,
                other => panic!("{}: expected none, got {other:?}", field.name),
            },
            (Value::Name(_), _) => match queue.next() {
                Some(Part::Choice(name)) => Value::Name(name.clone()),
                other => panic!("{}: expected a choice, got {other:?}", field.name),
            },
            (Value::Number(_), _) => Value::Number(number()),
            (Value::Count(_), _) => Value::Count(number() as u64),
            (Value::Vector(_), _) => Value::Vector([number(), number(), number()]),
            (Value::List(list), _) => Value::List(list.iter().map(|_| number()).collect()),
        };
        answers.push((field.name, value));
    }
    assert!(queue.next().is_none(), "no parts left over");
    answers
}

/// Every question re-grades to full marks from its exported answers, and
/// every number's tolerance is the grader's: 0.99 of it away is right,
/// 1.01 of it away wrong (directions, asked as unit vectors and graded as
/// any positive multiple, and counts, exact, aside). How many tolerances
/// were tried.
fn regrades(questions: &[Question], exported: &[Vec<Part>]) -> usize {
    assert_eq!(questions.len(), exported.len());
    let mut tolerances = 0;
    for (q, parts) in questions.iter().zip(exported) {
        let solution = q.solve().unwrap();
        let answers = rebuild(q, parts);
        let graded = practice::grade(q, &solution, &answers);
        assert_eq!(
            graded.marks(),
            q.kind().out_of(),
            "{:?}: {answers:?}",
            q.given
        );
        // Which field each part belongs to, in order.
        let mut owners = Vec::new();
        for (field, expected) in &solution.answer {
            let n = match expected {
                Value::Vector(_) => 3,
                Value::List(list) => list.len(),
                _ => 1,
            };
            owners.extend(std::iter::repeat_n(*field, n));
        }
        for (i, part) in parts.iter().enumerate() {
            let Part::Number { value, tolerance } = part else {
                continue;
            };
            let field = owners[i];
            if *tolerance == 0.0 || field.shape == Shape::Direction {
                continue;
            }
            for (share, right) in [(0.99, true), (1.01, false)] {
                let mut moved = parts.clone();
                moved[i] = Part::Number {
                    value: value + share * tolerance,
                    tolerance: *tolerance,
                };
                let graded = practice::grade(q, &solution, &rebuild(q, &moved));
                let verdict = graded
                    .fields
                    .iter()
                    .find(|f| f.field.name == field.name)
                    .unwrap();
                assert_eq!(
                    verdict.correct, right,
                    "{} at {share} of {tolerance}",
                    field.name
                );
            }
            tolerances += 1;
        }
    }
    tolerances
}

#[test]
fn moodle_xml_is_a_quiz_of_cloze_questions_that_regrade_to_full_marks() {
    for (topic, seed) in [("ray", 7), ("sphere", 3), ("subdivision", 5)] {
        let count = 6;
        let xml = String::from_utf8(export(topic, seed, count, "moodle-xml")).unwrap();
        let doc = roxmltree::Document::parse(&xml).expect("well-formed XML");
        assert_eq!(doc.root_element().tag_name().name(), "quiz");
        let items: Vec<_> = doc
            .root_element()
            .children()
            .filter(|n| n.has_tag_name("question"))
            .collect();
        assert_eq!(items.len(), count);
        let text_of = |node: roxmltree::Node, tag: &str| -> String {
            let child = node.children().find(|n| n.has_tag_name(tag)).unwrap();
            let text = child.children().find(|n| n.has_tag_name("text")).unwrap();
            text.text().unwrap_or_default().to_owned()
        };
        let qs = questions(topic, seed, count);
        let mut names = std::collections::BTreeSet::new();
        let mut exported = Vec::new();
        for (item, q) in items.iter().zip(&qs) {
            assert_eq!(item.attribute("type"), Some("cloze"));
            let name = text_of(*item, "name");
            assert!(
                name.contains(&format!("seed {seed}")) && name.contains(q.kind().id()),
                "{name}"
            );
            names.insert(name);
            assert!(
                text_of(*item, "generalfeedback")
                    .contains(&q.solve().unwrap().steps[0].text.replace('<', "&lt;"))
            );
            let grade = item
                .children()
                .find(|n| n.has_tag_name("defaultgrade"))
                .unwrap();
            assert_eq!(grade.text(), Some(q.kind().out_of().to_string().as_str()));
            exported.push(cloze_parts(&text_of(*item, "questiontext")));
        }
        assert_eq!(names.len(), count, "distinct names");
        let tried = regrades(&qs, &exported);
        // The sphere's answers are counts, compared exactly.
        assert_eq!(
            tried > 0,
            topic != "sphere",
            "{topic}: {tried} tolerances tried"
        );
    }
}

/// GIFT's blocks: `::title::text {answer ####feedback}`.
fn gift_blocks(text: &str) -> Vec<(String, Part)> {
    text.split("\n\n")
        .filter(|b| b.starts_with("::"))
        .map(|block| {
            let title_end = block[2..].find("::").unwrap() + 2;
            let title = block[2..title_end].replace('\\', "");
            let open = block.rfind(" {").unwrap() + 2;
            let answer = block[open..].split("\n####").next().unwrap();
            let part = if let Some(number) = answer.strip_prefix('#') {
                let (value, tolerance) = number.split_once(':').unwrap();
                Part::Number {
                    value: value.parse().unwrap(),
                    tolerance: tolerance.parse().unwrap(),
                }
            } else if answer == "=none" {
                Part::None
            } else {
                Part::Choice(
                    answer
                        .split(' ')
                        .find_map(|c| c.strip_prefix('='))
                        .unwrap()
                        .to_owned(),
                )
            };
            (title, part)
        })
        .collect()
}

#[test]
fn gift_has_a_question_per_asked_value_that_regrades_to_full_marks() {
    for (topic, seed) in [("ray", 11), ("sphere", 2), ("subdivision", 9)] {
        let count = 5;
        let text = String::from_utf8(export(topic, seed, count, "gift")).unwrap();
        let blocks = gift_blocks(&text);
        let qs = questions(topic, seed, count);
        let titles: std::collections::BTreeSet<&String> = blocks.iter().map(|(t, _)| t).collect();
        assert_eq!(titles.len(), blocks.len(), "each block its own title");
        let mut exported = Vec::new();
        for q in &qs {
            let tag = format!("({}, seed {seed}, {})", q.kind().id(), q.id);
            let parts: Vec<Part> = blocks
                .iter()
                .filter(|(t, _)| t.contains(&tag))
                .map(|(_, p)| p.clone())
                .collect();
            assert!(!parts.is_empty(), "{tag}");
            exported.push(parts);
        }
        assert_eq!(exported.iter().map(Vec::len).sum::<usize>(), blocks.len());
        let tried = regrades(&qs, &exported);
        // The sphere's answers are counts, compared exactly.
        assert_eq!(
            tried > 0,
            topic != "sphere",
            "{topic}: {tried} tolerances tried"
        );
    }
}

#[test]
fn the_qti_package_has_a_manifest_and_an_item_per_question_that_regrade_to_full_marks() {
    let (topic, seed, count) = ("ray", 4, 5);
    let bytes = export(topic, seed, count, "qti21");
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes)).expect("a zip");
    let mut read = |name: &str| {
        let mut text = String::new();
        zip.by_name(name)
            .expect(name)
            .read_to_string(&mut text)
            .unwrap();
        text
    };
    let manifest = read("imsmanifest.xml");
    let doc = roxmltree::Document::parse(&manifest).unwrap();
    assert_eq!(
        doc.root_element().tag_name().namespace(),
        Some("http://www.imsglobal.org/xsd/imscp_v1p1")
    );
    let hrefs: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("resource"))
        .map(|n| {
            assert_eq!(n.attribute("type"), Some("imsqti_item_xmlv2p1"));
            n.attribute("href").unwrap().to_owned()
        })
        .collect();
    assert_eq!(hrefs.len(), count);
    let qs = questions(topic, seed, count);
    let mut identifiers = std::collections::BTreeSet::new();
    let mut exported = Vec::new();
    for (href, q) in hrefs.iter().zip(&qs) {
        let item = read(href);
        let doc = roxmltree::Document::parse(&item).expect("well-formed item");
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "assessmentItem");
        assert_eq!(
            root.tag_name().namespace(),
            Some("http://www.imsglobal.org/xsd/imsqti_v2p1")
        );
        let title = root.attribute("title").unwrap();
        assert!(
            title.contains(&format!("seed {seed}")) && title.contains(q.kind().id()),
            "{title}"
        );
        identifiers.insert(root.attribute("identifier").unwrap().to_owned());
        let maxscore = doc
            .descendants()
            .find(|n| n.attribute("identifier") == Some("MAXSCORE"))
            .unwrap();
        assert_eq!(
            maxscore
                .descendants()
                .find(|n| n.has_tag_name("value"))
                .unwrap()
                .text(),
            Some(q.kind().out_of().to_string().as_str())
        );
        let tolerance_of = |id: &str| -> f64 {
            doc.descendants()
                .filter(|n| n.has_tag_name("equal"))
                .find(|n| {
                    n.children().any(|c| {
                        c.has_tag_name("variable") && c.attribute("identifier") == Some(id)
                    })
                })
                .and_then(|n| n.attribute("tolerance"))
                .map_or(0.0, |t| t.split(' ').next().unwrap().parse().unwrap())
        };
        let parts: Vec<Part> = root
            .children()
            .filter(|n| n.has_tag_name("responseDeclaration"))
            .map(|d| {
                let id = d.attribute("identifier").unwrap();
                let value = d
                    .descendants()
                    .find(|n| n.has_tag_name("value"))
                    .unwrap()
                    .text()
                    .unwrap();
                match d.attribute("baseType") {
                    Some("float") => Part::Number {
                        value: value.parse().unwrap(),
                        tolerance: tolerance_of(id),
                    },
                    Some("identifier") => Part::Choice(value.to_owned()),
                    Some("string") => {
                        assert_eq!(value, "none");
                        Part::None
                    }
                    other => panic!("an unknown base type {other:?}"),
                }
            })
            .collect();
        exported.push(parts);
    }
    assert_eq!(identifiers.len(), count, "distinct identifiers");
    assert!(regrades(&qs, &exported) > 0);
}

#[test]
fn an_unknown_export_format_is_exit_2() {
    let output = gfxlab()
        .args([
            "practice",
            "export",
            "--topic",
            "ray",
            "--seed",
            "1",
            "--count",
            "1",
            "--format",
            "pdf",
            "--out",
            temp_path("export.pdf").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("moodle-xml"));
    // A kind of another topic too, saying why.
    let output = gfxlab()
        .args([
            "practice",
            "export",
            "--topic",
            "ray",
            "--kind",
            "sphere.uv",
            "--seed",
            "1",
            "--count",
            "1",
            "--format",
            "gift",
            "--out",
            temp_path("export.gift").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("sphere.uv"));
}
