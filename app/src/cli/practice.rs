//! `gfxlab practice`: exam-style questions drawn from a seed, as JSON or as a
//! worksheet, and `gfxlab practice grade`: a student's answers checked
//! against the working.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use gfxlab_core::practice::{
    self, Difficulty, Kind, Question, Topic, answers_from_json, questions_from_json,
    questions_to_json,
};
use serde_json::{Value as Json, json};

use super::Failure;

/// Most questions one command draws.
pub const MAX_COUNT: usize = 1000;

/// Largest questions or answers file read, in bytes.
const MAX_FILE_BYTES: u64 = 16 << 20;

/// Width of the worksheet's lines.
const WIDTH: usize = 78;

#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct PracticeArgs {
    #[command(subcommand)]
    pub grade: Option<PracticeCommand>,
    /// The exam topic to draw questions from.
    #[arg(long, value_parser = ["ray", "sphere", "subdivision"], required = true)]
    pub topic: Option<String>,
    /// Only this kind of question, one of the topic's (ray.solve for ray;
    /// sphere.level, sphere.uv or sphere.counts for sphere; the three
    /// subdivision kinds for subdivision). Default: any of the topic's.
    #[arg(long, value_parser = Kind::ALL.map(Kind::id))]
    pub kind: Option<String>,
    /// exam: numbers to do by hand (small integers, perfect-square
    /// discriminants, budgets near a power of four); harder: any numbers.
    #[arg(long, value_parser = ["exam", "harder"], default_value = "exam")]
    pub difficulty: String,
    /// The seed the questions are drawn from: the same seed gives the same
    /// questions on every machine. Default: one from the clock, printed
    /// with the questions.
    #[arg(long)]
    pub seed: Option<u64>,
    /// How many questions (1 … 1000).
    #[arg(long, default_value_t = 5)]
    pub count: usize,
    /// Print `{"seed", "questions": [...]}` instead of a worksheet (the
    /// same as `--format json`).
    #[arg(long)]
    pub json: bool,
    /// text: a worksheet to read (the default); json: as --json; html: a
    /// problem sheet to print, each question with a figure of its scene
    /// where the topic draws one, and the worked answers with their marks
    /// from a new page.
    #[arg(long, value_parser = ["text", "json", "html"], default_value = "text")]
    pub format: String,
    /// Write to this file instead of printing.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

#[derive(clap::Subcommand, Debug)]
pub enum PracticeCommand {
    /// Grade answers against questions; every answer is worked out again
    /// from each question's `given`.
    Grade(GradeArgs),
    /// Write questions for a learning management system: Moodle XML, GIFT
    /// or an IMS QTI 2.1 package, with the grader's tolerances and marks.
    Export(super::export::ExportArgs),
}

#[derive(clap::Args, Debug)]
pub struct GradeArgs {
    /// The questions, as `gfxlab practice --json` prints them (or written by
    /// hand: each needs `id`, `kind` and `given`).
    #[arg(long, value_name = "Q.json")]
    pub questions: PathBuf,
    /// The answers: `{"answers": {"<id>": {"<field>": value, ...}}}`, values
    /// as numbers, fraction strings ("9/16"), case names or null.
    #[arg(long, value_name = "A.json")]
    pub answers: PathBuf,
    /// Print one JSON object instead of a report.
    #[arg(long)]
    pub json: bool,
}

pub fn practice(args: &PracticeArgs) -> Result<(), Failure> {
    match &args.grade {
        Some(PracticeCommand::Grade(grade)) => return grade_files(grade),
        Some(PracticeCommand::Export(export)) => return super::export::export(export),
        None => {}
    }
    let topic = args
        .topic
        .as_deref()
        .and_then(Topic::from_id)
        .ok_or_else(|| Failure::input("--topic must be ray, sphere or subdivision"))?;
    let kind = args.kind.as_deref().and_then(Kind::from_id);
    let difficulty = Difficulty::from_id(&args.difficulty)
        .ok_or_else(|| Failure::input("--difficulty must be exam or harder"))?;
    if !(1..=MAX_COUNT).contains(&args.count) {
        return Err(Failure::input(format!(
            "--count must be 1 to {MAX_COUNT}, not {}",
            args.count
        )));
    }
    let seed = args
        .seed
        .unwrap_or_else(|| crate::practice::seed_from_clock(0));
    let questions = practice::generate(topic, kind, difficulty, seed, args.count)
        .map_err(|e| Failure::input(format!("--kind: {}", e.message)))?;
    let text = match (args.json, args.format.as_str()) {
        (true, _) | (false, "json") => {
            let json =
                questions_to_json(seed, &questions).map_err(|e| Failure::other(e.to_string()))?;
            pretty(&json)?
        }
        (false, "html") => super::sheet::html_sheet(topic, difficulty, seed, &questions)?,
        _ => worksheet(topic, difficulty, seed, &questions)?,
    };
    if let Some(path) = &args.out {
        return crate::files::write_atomically(path, text.as_bytes())
            .map_err(|e| Failure::input(format!("could not write {}: {e}", path.display())));
    }
    print(&text);
    Ok(())
}

/// Prints `text`; a reader that stops early (`| head`) is not an error.
fn print(text: &str) {
    let _ = writeln!(std::io::stdout(), "{text}");
}

fn pretty(json: &Json) -> Result<String, Failure> {
    serde_json::to_string_pretty(json).map_err(|e| Failure::other(e.to_string()))
}

/// The questions, then on a new page (a form feed) the worked answers.
fn worksheet(
    topic: Topic,
    difficulty: Difficulty,
    seed: u64,
    questions: &[Question],
) -> Result<String, Failure> {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "gfxlab practice: {} questions, {} difficulty, seed {seed}\n",
        topic.id(),
        difficulty.id()
    );
    for (i, q) in questions.iter().enumerate() {
        let _ = writeln!(
            out,
            "{}. {} ({}) [{} marks]",
            i + 1,
            q.kind().title(),
            q.id,
            q.kind().out_of()
        );
        let _ = writeln!(out, "{}\n", textwrap::fill(&q.prompt(), WIDTH));
        for field in q.kind().fields() {
            let _ = writeln!(
                out,
                "   {:<34} ____________________ [{}]",
                field.label, field.marks
            );
        }
        out.push('\n');
    }
    out.push('\u{c}');
    let _ = writeln!(out, "\nWorked answers (seed {seed})\n");
    let _ = writeln!(
        out,
        "{}\n",
        textwrap::fill(
            "Marks: [n] after each answer is what it is worth. A step worked correctly from an \
             earlier wrong value earns its marks (follow-through), unless that value leaves \
             nothing to work (a = 0, or no roots where there are some).",
            WIDTH
        )
    );
    for (i, q) in questions.iter().enumerate() {
        let solution = q.solve().map_err(|e| Failure::other(e.to_string()))?;
        let _ = writeln!(out, "{}. {} ({})", i + 1, q.kind().title(), q.id);
        for (n, step) in solution.steps.iter().enumerate() {
            let options = textwrap::Options::new(WIDTH)
                .initial_indent("")
                .subsequent_indent("       ");
            let _ = writeln!(
                out,
                "{}",
                textwrap::fill(&format!("   {}. {}", n + 1, step.text), options)
            );
        }
        let answer: Vec<String> = solution
            .answer
            .iter()
            .map(|(field, value)| format!("{} = {} [{}]", field.name, value.text(), field.marks))
            .collect();
        let _ = writeln!(
            out,
            "{}\n",
            textwrap::fill(
                &format!("   Answer: {}", answer.join("; ")),
                textwrap::Options::new(WIDTH).subsequent_indent("           ")
            )
        );
    }
    Ok(out.trim_end().to_owned())
}

/// Reads a JSON file, or says which file and why not.
fn read_json(path: &Path) -> Result<Json, Failure> {
    let name = path.display();
    let size = std::fs::metadata(path)
        .map_err(|e| Failure::input(format!("{name}: cannot read it: {e}")))?
        .len();
    if size > MAX_FILE_BYTES {
        return Err(Failure::input(format!(
            "{name}: the file is {size} bytes; at most {MAX_FILE_BYTES} are read"
        )));
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::input(format!("{name}: cannot read it: {e}")))?;
    serde_json::from_str(&text).map_err(|e| Failure::input(format!("{name}: not valid JSON: {e}")))
}

fn grade_files(args: &GradeArgs) -> Result<(), Failure> {
    let questions_json = read_json(&args.questions)?;
    let answers_json = read_json(&args.answers)?;
    let questions = questions_from_json(&questions_json)
        .map_err(|e| Failure::input(format!("{}: {e}", args.questions.display())))?;
    let answers_name = args.answers.display();
    let at = |at: &str, message: &str| Failure::input(format!("{answers_name}: {at}: {message}"));
    let object = answers_json
        .as_object()
        .ok_or_else(|| at("(top level)", "is not a JSON object"))?;
    if let Some(key) = object.keys().find(|k| *k != "answers") {
        return Err(at(key, "is not a field of an answers file (answers)"));
    }
    let answers = object
        .get("answers")
        .ok_or_else(|| at("answers", "is missing"))?
        .as_object()
        .ok_or_else(|| at("answers", "must be an object of question id: answers"))?;
    if let Some(id) = answers
        .keys()
        .find(|id| !questions.iter().any(|q| q.id == **id))
    {
        return Err(at(
            &format!("answers.{id}"),
            &format!("no question has the id \"{id}\""),
        ));
    }
    let mut results = Vec::with_capacity(questions.len());
    let mut report = String::new();
    let (mut score, mut marks, mut out_of) = (0, 0, 0);
    for q in &questions {
        let given = match answers.get(&q.id) {
            Some(json) => answers_from_json(q.kind(), json).map_err(|e| {
                Failure::input(format!(
                    "{answers_name}: {}",
                    e.inside(&format!("answers.{}", q.id))
                ))
            })?,
            None => Vec::new(),
        };
        let solution = q
            .solve()
            .map_err(|e| Failure::input(format!("{}: {}: {e}", args.questions.display(), q.id)))?;
        let grade = practice::grade(q, &solution, &given);
        if grade.correct {
            score += 1;
        }
        marks += grade.marks();
        out_of += grade.out_of();
        results.push(grade.to_json(&q.id));
        report_grade(&mut report, q, &grade);
    }
    let total = questions.len();
    let text = if args.json {
        pretty(&json!({
            "score": score, "total": total, "marks": marks, "out_of": out_of, "results": results,
        }))?
    } else {
        format!(
            "{report}Score: {score} of {total} right; {marks} of {out_of} marks ({})",
            crate::practice::percent(marks, out_of)
        )
    };
    print(&text);
    Ok(())
}

/// One question's lines of the report: its marks, each field's verdict
/// and marks (ft for follow-through), the mistake recognised and the
/// first wrong step.
fn report_grade(report: &mut String, q: &Question, grade: &practice::Grade) {
    let _ = writeln!(
        report,
        "{} ({}): {}, {} of {} marks",
        q.id,
        q.kind().id(),
        if grade.correct { "right" } else { "wrong" },
        grade.marks(),
        grade.out_of()
    );
    for f in &grade.fields {
        let given = f
            .given
            .as_ref()
            .map_or("not answered".to_owned(), practice::Value::text);
        let verdict = match f.verdict {
            practice::Verdict::Follows => "ft",
            other => other.id(),
        };
        let _ = writeln!(
            report,
            "   {:<14} {verdict:<7} {}/{}  you: {given}; the working: {}",
            f.field.name,
            f.marks,
            f.out_of(),
            f.expected.text()
        );
        if let Some(feedback) = &f.feedback {
            let named = f.mistake.map_or(String::new(), |m| format!("[{m}] "));
            let _ = writeln!(
                report,
                "{}",
                textwrap::fill(
                    &format!("      {named}{feedback}"),
                    textwrap::Options::new(WIDTH).subsequent_indent("      ")
                )
            );
        }
    }
    if let Some(step) = &grade.first_wrong_step {
        let _ = writeln!(
            report,
            "{}",
            textwrap::fill(
                &format!("   First wrong step: {step}"),
                textwrap::Options::new(WIDTH).subsequent_indent("      ")
            )
        );
    }
}
