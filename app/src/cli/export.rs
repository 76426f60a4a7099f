//! `gfxlab practice export`: generated questions for a course's learning
//! management system, as Moodle XML (one Cloze question each), GIFT (one
//! numerical, choice or short-answer question per asked value) or an IMS
//! QTI 2.1 content package (a zip: `imsmanifest.xml` and one
//! `assessmentItem` per question).
//!
//! Every format carries the same answers and tolerances as `practice
//! grade`: a number is right within `max(1e-6·|x|, 1e-9)` of the working's
//! (the tolerance of [`gfxlab_core::practice::value::close`], written as
//! the absolute tolerance each format takes), a count exactly; a point is
//! asked coordinate by coordinate, a direction as its unit vector; a case
//! is a choice; "no value" is the text `none`. The marks are the kind's
//! mark scheme, shared among a point's coordinates or a list's entries.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use gfxlab_core::practice::value::{ABSOLUTE_TOLERANCE, RELATIVE_TOLERANCE, format_number};
use gfxlab_core::practice::{self, Difficulty, Kind, Question, Shape, Solution, Topic, Value};

use super::Failure;
use crate::svg::escape;

#[derive(clap::Args, Debug)]
pub struct ExportArgs {
    /// The exam topic to draw questions from.
    #[arg(long, value_parser = ["ray", "sphere", "subdivision"])]
    pub topic: String,
    /// Only this kind of question (one of the topic's).
    #[arg(long, value_parser = Kind::ALL.map(Kind::id))]
    pub kind: Option<String>,
    /// exam or harder, as for `gfxlab practice`.
    #[arg(long, value_parser = ["exam", "harder"], default_value = "exam")]
    pub difficulty: String,
    /// The seed the questions are drawn from (the same as `gfxlab practice
    /// --seed`, so a printed sheet and the LMS's questions agree).
    #[arg(long)]
    pub seed: u64,
    /// How many questions (1 … 1000).
    #[arg(long)]
    pub count: usize,
    /// moodle-xml: a Moodle XML quiz of Cloze questions; gift: Moodle's GIFT
    /// text; qti21: an IMS QTI 2.1 content package (zip).
    #[arg(long, value_parser = ["moodle-xml", "gift", "qti21"])]
    pub format: String,
    /// The file to write.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

/// One value a learning system asks for: a field, or one coordinate or
/// entry of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// `"a"`, `"point.x"`, `"weights.2"`.
    pub name: String,
    /// What it asks, for people: "a = D·D", "hit point P, x".
    pub label: String,
    /// The answer and how it is compared.
    pub answer: Answer,
    /// Its share of the field's marks.
    pub marks: f64,
}

/// How a part is answered.
#[derive(Clone, Debug, PartialEq)]
pub enum Answer {
    /// A number, right within the absolute `tolerance`.
    Number { value: f64, tolerance: f64 },
    /// One of `options`, `right` the answer.
    Choice {
        options: &'static [&'static str],
        right: String,
    },
    /// The text `none`: the question has no value here.
    None,
}

/// The grader's tolerance at `x`, as an absolute one.
pub fn tolerance(x: f64) -> f64 {
    (RELATIVE_TOLERANCE * x.abs()).max(ABSOLUTE_TOLERANCE)
}

/// A question's worked answer.
fn solve(question: &Question) -> Result<Solution, Failure> {
    question.solve().map_err(|e| Failure::other(e.to_string()))
}

/// The parts `question`'s working `solution` asks for, field by field.
pub fn parts(question: &Question, solution: &Solution) -> Result<Vec<Part>, Failure> {
    let mut parts = Vec::new();
    for (field, value) in &solution.answer {
        let number = |x: f64| Answer::Number {
            value: x,
            tolerance: tolerance(x),
        };
        let each =
            |values: &[f64], names: &dyn Fn(usize) -> String, labels: &dyn Fn(usize) -> String| {
                values
                    .iter()
                    .enumerate()
                    .map(|(i, x)| Part {
                        name: format!("{}.{}", field.name, names(i)),
                        label: format!("{}, {}", field.label, labels(i)),
                        answer: number(*x),
                        marks: f64::from(field.marks) / values.len() as f64,
                    })
                    .collect::<Vec<_>>()
            };
        let axis = |i: usize| ["x", "y", "z"].get(i).copied().unwrap_or("?").to_owned();
        let whole = |answer: Answer| Part {
            name: field.name.to_owned(),
            label: field.label.to_owned(),
            answer,
            marks: f64::from(field.marks),
        };
        match (value, field.shape) {
            (Value::Nothing, _) => parts.push(whole(Answer::None)),
            (Value::Number(x), _) => parts.push(whole(number(*x))),
            (Value::Count(n), _) => parts.push(whole(Answer::Number {
                value: *n as f64,
                tolerance: 0.0,
            })),
            (Value::Vector(v), Shape::Direction) => {
                let length = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                let unit = v.map(|x| x / length);
                parts.extend(each(&unit, &axis, &|i| {
                    format!("{} of the unit vector", axis(i))
                }));
            }
            (Value::Vector(v), _) => parts.extend(each(v, &axis, &axis)),
            (Value::List(list), _) => parts.extend(each(list, &|i| (i + 1).to_string(), &|i| {
                format!("q{}", i + 1)
            })),
            (Value::Name(right), Shape::Name(options)) => parts.push(whole(Answer::Choice {
                options,
                right: right.clone(),
            })),
            (Value::Name(_), _) => {
                return Err(Failure::other(format!(
                    "{} of {} is a name but not a choice",
                    field.name,
                    question.kind().id()
                )));
            }
        }
    }
    Ok(parts)
}

/// A number as the formats write it: the shortest decimal that reads back
/// as the same `f64`.
fn decimal(x: f64) -> String {
    let text = format!("{x}");
    if text == "-0" { "0".to_owned() } else { text }
}

/// A part's marks for people: "2 marks", "1 mark", "2/3 mark".
fn marks_text(marks: f64) -> String {
    let unit = if marks > 1.0 { "marks" } else { "mark" };
    format!("{} {unit}", format_number(marks))
}

/// The worked answer's steps, one a line.
fn working(solution: &Solution) -> Vec<&str> {
    solution.steps.iter().map(|s| s.text.as_str()).collect()
}

/// The name a learning system shows: kind, seed and id, so that the
/// question can be drawn again (`gfxlab practice --seed`).
fn title(question: &Question, seed: u64) -> String {
    format!(
        "{} ({}, seed {seed}, {})",
        question.kind().title(),
        question.kind().id(),
        question.id
    )
}

pub fn export(args: &ExportArgs) -> Result<(), Failure> {
    let topic = Topic::from_id(&args.topic)
        .ok_or_else(|| Failure::input("--topic must be ray, sphere or subdivision"))?;
    let kind = args.kind.as_deref().and_then(Kind::from_id);
    let difficulty = Difficulty::from_id(&args.difficulty)
        .ok_or_else(|| Failure::input("--difficulty must be exam or harder"))?;
    if !(1..=super::practice::MAX_COUNT).contains(&args.count) {
        return Err(Failure::input(format!(
            "--count must be 1 to {}, not {}",
            super::practice::MAX_COUNT,
            args.count
        )));
    }
    let questions = practice::generate(topic, kind, difficulty, args.seed, args.count)
        .map_err(|e| Failure::input(format!("--kind: {}", e.message)))?;
    let bytes = match args.format.as_str() {
        "moodle-xml" => moodle_xml(&questions, args.seed)?.into_bytes(),
        "gift" => gift(&questions, args.seed)?.into_bytes(),
        "qti21" => qti_package(&questions, args.seed)?,
        other => {
            return Err(Failure::input(format!(
                "--format must be moodle-xml, gift or qti21, not {other}"
            )));
        }
    };
    crate::files::write_atomically(&args.out, &bytes)
        .map_err(|e| Failure::input(format!("could not write {}: {e}", args.out.display())))
}

// ----------------------------------------------------------------- Moodle XML

/// A Moodle XML `<quiz>`: one Cloze (multianswer) question per question,
/// its parts NUMERICAL (with the grader's tolerance), MULTICHOICE or
/// SHORTANSWER, each weighted by its marks; the worked answer as general
/// feedback; kind, seed and id in the name.
pub fn moodle_xml(questions: &[Question], seed: u64) -> Result<String, Failure> {
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<quiz>\n");
    for q in questions {
        let solution = solve(q)?;
        let parts = parts(q, &solution)?;
        // Cloze weights are whole numbers: the marks times the least common
        // multiple of the numbers of coordinates or entries that share a
        // field's marks.
        let scale = q.kind().fields().iter().fold(1, |scale, field| {
            let shared = parts
                .iter()
                .filter(|p| p.name.split('.').next() == Some(field.name))
                .count()
                .max(1);
            lcm(scale, shared)
        });
        let mut text = format!("<p>{}</p>\n", escape(&q.prompt()));
        for part in &parts {
            let weight = (part.marks * scale as f64).round();
            let cloze = match &part.answer {
                Answer::Number { value, tolerance } => {
                    format!(
                        "{{{weight}:NUMERICAL:={}:{}}}",
                        decimal(*value),
                        decimal(*tolerance)
                    )
                }
                Answer::Choice { options, right } => {
                    let choices: Vec<String> = options
                        .iter()
                        .map(|o| {
                            if *o == right {
                                format!("={o}")
                            } else {
                                (*o).to_owned()
                            }
                        })
                        .collect();
                    format!("{{{weight}:MULTICHOICE:{}}}", choices.join("~"))
                }
                Answer::None => format!("{{{weight}:SHORTANSWER:=none}}"),
            };
            let _ = writeln!(text, "<p>{}: {cloze}</p>", escape(&part.label));
        }
        let _ = writeln!(
            text,
            "<p><small>Write \u{201c}none\u{201d} where there is no value. [{} marks]</small></p>",
            q.kind().out_of()
        );
        let feedback: Vec<String> = working(&solution).into_iter().map(escape).collect();
        let _ = write!(
            out,
            "  <question type=\"cloze\">\n    <name><text>{}</text></name>\n    \
             <questiontext format=\"html\"><text><![CDATA[{text}]]></text></questiontext>\n    \
             <generalfeedback format=\"html\"><text><![CDATA[<ol><li>{}</li></ol>]]></text></generalfeedback>\n    \
             <defaultgrade>{}</defaultgrade>\n  </question>\n",
            escape(&title(q, seed)),
            feedback.join("</li><li>"),
            q.kind().out_of()
        );
    }
    out.push_str("</quiz>\n");
    Ok(out)
}

/// The least common multiple of `a` and `b` (both at least 1).
fn lcm(a: usize, b: usize) -> usize {
    let (mut x, mut y) = (a, b);
    while y != 0 {
        (x, y) = (y, x % y);
    }
    a / x.max(1) * b
}

// ----------------------------------------------------------------------- GIFT

/// `text` with GIFT's special characters (`~ = # { } :` and the backslash)
/// escaped.
fn gift_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if matches!(c, '~' | '=' | '#' | '{' | '}' | ':' | '\\') {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

/// Moodle's GIFT: one question per part (a numerical question with the
/// grader's tolerance, a multiple choice or a short answer), named by
/// kind, seed, id and part, each with the question's words and the worked
/// answer as general feedback; blocks apart by a blank line.
pub fn gift(questions: &[Question], seed: u64) -> Result<String, Failure> {
    let mut out = format!(
        "// gfxlab practice export: seed {seed}, {} questions\n\n",
        questions.len()
    );
    for q in questions {
        let solution = solve(q)?;
        let feedback = gift_escape(&working(&solution).join(" "));
        for part in parts(q, &solution)? {
            let answer = match &part.answer {
                Answer::Number { value, tolerance } => {
                    format!("#{}:{}", decimal(*value), decimal(*tolerance))
                }
                Answer::Choice { options, right } => options
                    .iter()
                    .map(|o| {
                        if *o == right {
                            format!("={o}")
                        } else {
                            format!("~{o}")
                        }
                    })
                    .collect::<Vec<_>>()
                    .join(" "),
                Answer::None => "=none".to_owned(),
            };
            let _ = write!(
                out,
                "::{} {}::{} {} [{}] {{{answer}\n####{feedback}}}\n\n",
                gift_escape(&title(q, seed)),
                gift_escape(&part.name),
                gift_escape(&q.prompt()),
                gift_escape(&part.label),
                gift_escape(&marks_text(part.marks))
            );
        }
    }
    Ok(out)
}

// ---------------------------------------------------------------------- QTI 2.1

/// The QTI 2.1 namespace.
const QTI_NS: &str = "http://www.imsglobal.org/xsd/imsqti_v2p1";

/// The identifier of question `q` in a package: kind, seed and id, as QTI
/// identifiers are written (letters, digits, `_`, `-`, `.`).
fn qti_identifier(q: &Question, seed: u64) -> String {
    let raw = format!("{}-s{seed}-{}", q.kind().id(), q.id);
    raw.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "_-.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// One `assessmentItem`: a response per part (a float within the grader's
/// tolerance, a choice, or the string `none`), SCORE summed over the parts'
/// marks, MAXSCORE the question's, and the worked answer as feedback.
pub fn qti_item(q: &Question, seed: u64) -> Result<String, Failure> {
    let solution = solve(q)?;
    let parts = parts(q, &solution)?;
    let mut declarations = String::new();
    let mut body = format!("    <p>{}</p>\n", escape(&q.prompt()));
    let mut processing = String::new();
    for (i, part) in parts.iter().enumerate() {
        let id = format!("RESPONSE_{}", i + 1);
        let (base_type, correct) = match &part.answer {
            Answer::Number { value, .. } => ("float", decimal(*value)),
            Answer::Choice { right, .. } => ("identifier", right.clone()),
            Answer::None => ("string", "none".to_owned()),
        };
        let _ = writeln!(
            declarations,
            "  <responseDeclaration identifier=\"{id}\" cardinality=\"single\" baseType=\"{base_type}\">\
             <correctResponse><value>{}</value></correctResponse></responseDeclaration>",
            escape(&correct)
        );
        let test = match &part.answer {
            Answer::Number { value, tolerance } if *tolerance > 0.0 => format!(
                "<equal toleranceMode=\"absolute\" tolerance=\"{t} {t}\"><variable identifier=\"{id}\"/>\
                 <baseValue baseType=\"float\">{}</baseValue></equal>",
                decimal(*value),
                t = decimal(*tolerance)
            ),
            Answer::Number { value, .. } => format!(
                "<equal toleranceMode=\"exact\"><variable identifier=\"{id}\"/>\
                 <baseValue baseType=\"float\">{}</baseValue></equal>",
                decimal(*value)
            ),
            Answer::Choice { .. } => {
                format!(
                    "<match><variable identifier=\"{id}\"/><correct identifier=\"{id}\"/></match>"
                )
            }
            Answer::None => format!(
                "<stringMatch caseSensitive=\"false\"><variable identifier=\"{id}\"/>\
                 <baseValue baseType=\"string\">none</baseValue></stringMatch>"
            ),
        };
        let _ = writeln!(
            processing,
            "    <responseCondition><responseIf><and><not><isNull><variable identifier=\"{id}\"/></isNull></not>{test}</and>\
             <setOutcomeValue identifier=\"SCORE\"><sum><variable identifier=\"SCORE\"/>\
             <baseValue baseType=\"float\">{}</baseValue></sum></setOutcomeValue></responseIf></responseCondition>",
            decimal(part.marks)
        );
        match &part.answer {
            Answer::Choice { options, .. } => {
                let _ = writeln!(
                    body,
                    "    <choiceInteraction responseIdentifier=\"{id}\" shuffle=\"false\" maxChoices=\"1\">\
                     <prompt>{}</prompt>{}</choiceInteraction>",
                    escape(&part.label),
                    options.iter().fold(String::new(), |mut all, o| {
                        let _ = write!(all, "<simpleChoice identifier=\"{o}\">{o}</simpleChoice>");
                        all
                    })
                );
            }
            _ => {
                let _ = writeln!(
                    body,
                    "    <p>{} [{}]: <textEntryInteraction responseIdentifier=\"{id}\" expectedLength=\"16\"/></p>",
                    escape(&part.label),
                    escape(&marks_text(part.marks))
                );
            }
        }
    }
    let steps = working(&solution)
        .into_iter()
        .fold(String::new(), |mut all, s| {
            let _ = write!(all, "<li>{}</li>", escape(s));
            all
        });
    Ok(format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <assessmentItem xmlns=\"{QTI_NS}\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" \
         xsi:schemaLocation=\"{QTI_NS} http://www.imsglobal.org/xsd/qti/qtiv2p1/imsqti_v2p1.xsd\" \
         identifier=\"{}\" title=\"{}\" adaptive=\"false\" timeDependent=\"false\">\n\
         {declarations}\
         \x20 <outcomeDeclaration identifier=\"SCORE\" cardinality=\"single\" baseType=\"float\"><defaultValue><value>0</value></defaultValue></outcomeDeclaration>\n\
         \x20 <outcomeDeclaration identifier=\"MAXSCORE\" cardinality=\"single\" baseType=\"float\"><defaultValue><value>{}</value></defaultValue></outcomeDeclaration>\n\
         \x20 <outcomeDeclaration identifier=\"FEEDBACK\" cardinality=\"single\" baseType=\"identifier\"/>\n\
         \x20 <itemBody>\n{body}  </itemBody>\n\
         \x20 <responseProcessing>\n{processing}\
         \x20   <setOutcomeValue identifier=\"FEEDBACK\"><baseValue baseType=\"identifier\">WORKING</baseValue></setOutcomeValue>\n\
         \x20 </responseProcessing>\n\
         \x20 <modalFeedback outcomeIdentifier=\"FEEDBACK\" identifier=\"WORKING\" showHide=\"show\" title=\"Worked answer\"><ol>{steps}</ol></modalFeedback>\n\
         </assessmentItem>\n",
        qti_identifier(q, seed),
        escape(&title(q, seed)),
        q.kind().out_of()
    ))
}

/// The content package's manifest: one resource per item.
pub fn qti_manifest(questions: &[Question], seed: u64) -> String {
    let mut resources = String::new();
    for q in questions {
        let id = qti_identifier(q, seed);
        let _ = writeln!(
            resources,
            "    <resource identifier=\"{id}\" type=\"imsqti_item_xmlv2p1\" href=\"items/{id}.xml\">\
             <file href=\"items/{id}.xml\"/></resource>"
        );
    }
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <manifest xmlns=\"http://www.imsglobal.org/xsd/imscp_v1p1\" \
         xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" \
         xsi:schemaLocation=\"http://www.imsglobal.org/xsd/imscp_v1p1 http://www.imsglobal.org/xsd/qti/qtiv2p1/qtiv2p1_imscpv1p2_v1p0.xsd\" \
         identifier=\"gfxlab-seed-{seed}\">\n\
         \x20 <metadata><schema>QTIv2.1 Package</schema><schemaversion>1.0.0</schemaversion></metadata>\n\
         \x20 <organizations/>\n  <resources>\n{resources}  </resources>\n</manifest>\n"
    )
}

/// The QTI 2.1 content package: a zip of `imsmanifest.xml` and
/// `items/<id>.xml`.
pub fn qti_package(questions: &[Question], seed: u64) -> Result<Vec<u8>, Failure> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let failed =
        |e: &dyn std::fmt::Display| Failure::other(format!("could not build the package: {e}"));
    let mut add = |name: &str, text: &str| -> Result<(), Failure> {
        zip.start_file(name, options).map_err(|e| failed(&e))?;
        zip.write_all(text.as_bytes()).map_err(|e| failed(&e))
    };
    add("imsmanifest.xml", &qti_manifest(questions, seed))?;
    for q in questions {
        add(
            &format!("items/{}.xml", qti_identifier(q, seed)),
            &qti_item(q, seed)?,
        )?;
    }
    let cursor = zip.finish().map_err(|e| failed(&e))?;
    Ok(cursor.into_inner())
}
