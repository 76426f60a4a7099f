//! `gfxlab practice --format html`: a problem sheet to print. The
//! questions, each with an SVG figure of its scene where the topic draws
//! one (the ray's cross-section, as `gfxlab figure` draws it, with the
//! answer hidden as the practice panel hides it), lines to answer on and
//! each field's marks; then, from a new page (print CSS), the worked
//! answers with their marks. Printing it to PDF from a browser gives the
//! sheet and its answer sheet.

use std::fmt::Write as _;

use gfxlab_core::practice::{Difficulty, Kind, Question, Solution, Topic};

use super::Failure;
use crate::app::GfxApp;
use crate::headless::{self, Figure};
use crate::state::AppState;
use crate::svg::escape;

/// The figures' size in points (CSS pixels on the page).
const FIGURE_SIZE: [u32; 2] = [360, 260];

/// The sheet's style: A4 pages, a question never split across two, the
/// worked answers from a page of their own.
const STYLE: &str = "
@page { size: A4; margin: 18mm; }
body { font-family: 'DejaVu Sans', 'Noto Sans', sans-serif; font-size: 11pt; line-height: 1.4;
       color: #111; max-width: 48em; margin: 2em auto; }
h1 { font-size: 16pt; margin-bottom: 0.2em; }
h2 { font-size: 12pt; margin: 1.2em 0 0.3em; }
.meta { color: #555; font-size: 9pt; }
.question { break-inside: avoid; page-break-inside: avoid; margin-bottom: 1.4em; }
.marks { float: right; font-weight: normal; color: #333; }
figure { margin: 0.6em 0; }
figure svg { max-width: 100%; height: auto; border: 1px solid #ccc; }
table.fields { border-collapse: collapse; width: 100%; }
table.fields td { padding: 0.35em 0.3em; vertical-align: bottom; }
td.line { border-bottom: 1px solid #888; width: 45%; }
td.mark { text-align: right; color: #333; white-space: nowrap; }
.answers { break-before: page; page-break-before: always; }
ol.steps li { margin-bottom: 0.2em; }
@media print { body { margin: 0; max-width: none; } }
";

/// The sheet of `questions` (drawn from `seed` at `difficulty`) as one HTML
/// document.
pub fn html_sheet(
    topic: Topic,
    difficulty: Difficulty,
    seed: u64,
    questions: &[Question],
) -> Result<String, Failure> {
    let solutions = questions
        .iter()
        .map(|q| q.solve().map_err(|e| Failure::other(e.to_string())))
        .collect::<Result<Vec<Solution>, Failure>>()?;
    let mut figures = Figures::default();
    let title = format!("gfxlab practice: {} questions", topic.id());
    let out_of: u32 = questions.iter().map(|q| q.kind().out_of()).sum();
    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{}</h1>\n\
         <p class=\"meta\">{} questions, {out_of} marks \u{b7} {} difficulty \u{b7} seed {seed} \
         (<code>gfxlab practice --topic {} --seed {seed}</code> draws them again)</p>\n",
        escape(&title),
        escape(&title),
        questions.len(),
        difficulty.id(),
        topic.id(),
    );
    for (i, (q, solution)) in questions.iter().zip(&solutions).enumerate() {
        let _ = write!(
            out,
            "<section class=\"question\">\n<h2>{}. {} <span class=\"meta\">({}, {})</span>\
             <span class=\"marks\">[{} marks]</span></h2>\n<p>{}</p>\n",
            i + 1,
            escape(q.kind().title()),
            escape(&q.id),
            q.kind().id(),
            q.kind().out_of(),
            escape(&q.prompt())
        );
        if let Some(svg) = figures.scene(q, solution)? {
            let _ = writeln!(out, "<figure>{svg}</figure>");
        }
        out.push_str("<table class=\"fields\">\n");
        for field in q.kind().fields() {
            let _ = writeln!(
                out,
                "<tr><td>{}</td><td class=\"line\"></td><td class=\"mark\">[{}]</td></tr>",
                escape(field.label),
                field.marks
            );
        }
        out.push_str("</table>\n</section>\n");
    }
    let _ = writeln!(
        out,
        "<section class=\"answers\">\n<h1>Worked answers</h1>\n<p class=\"meta\">Seed {seed} \
         \u{b7} [n]: the marks a field is worth. Follow-through: a step worked correctly from an \
         earlier wrong value earns its marks, unless that value leaves nothing to work.</p>"
    );
    for (i, (q, solution)) in questions.iter().zip(&solutions).enumerate() {
        let _ = write!(
            out,
            "<div class=\"question\">\n<h2>{}. {} <span class=\"meta\">({})</span>\
             <span class=\"marks\">[{} marks]</span></h2>\n<ol class=\"steps\">\n",
            i + 1,
            escape(q.kind().title()),
            escape(&q.id),
            q.kind().out_of()
        );
        for step in &solution.steps {
            let _ = writeln!(out, "<li>{}</li>", escape(&step.text));
        }
        let answer: Vec<String> = solution
            .answer
            .iter()
            .map(|(field, value)| {
                format!(
                    "{} = {} [{}]",
                    escape(field.name),
                    escape(&value.text()),
                    field.marks
                )
            })
            .collect();
        let _ = writeln!(
            out,
            "</ol>\n<p><strong>Answer:</strong> {}</p>\n</div>",
            answer.join("; ")
        );
    }
    out.push_str("</section>\n</body>\n</html>\n");
    Ok(out)
}

/// The figures of the questions' scenes, drawn by one app (made at the
/// first figure) that each question is posed in in turn.
#[derive(Default)]
struct Figures {
    app: Option<(egui::Context, GfxApp)>,
}

impl Figures {
    /// The SVG figure of `question`'s scene with its answer hidden, for the
    /// kinds whose topic draws a 2D diagram of it (the ray's cross-section);
    /// `None` for the others, whose questions are all in their words.
    fn scene(
        &mut self,
        question: &Question,
        solution: &Solution,
    ) -> Result<Option<String>, Failure> {
        let (topic, diagram) = match question.kind() {
            Kind::RaySolve => ("ray", "section"),
            _ => return Ok(None),
        };
        let (ctx, app) = self.app.get_or_insert_with(|| {
            let ctx = egui::Context::default();
            // Light, as on paper.
            let state = AppState {
                topic: topic.to_owned(),
                theme: crate::theme::ThemeChoice::Light,
                ..AppState::default()
            };
            let app = GfxApp::from_state(&ctx, None, state);
            (ctx, app)
        });
        app.with_practice(|_, view| {
            view.pose(&question.given, solution);
            view.hide_answer(true);
        })
        .ok_or_else(|| Failure::other(format!("the {topic} topic takes no practice questions")))?;
        let figure = Figure {
            size: FIGURE_SIZE,
            scale: 1.0,
            transparent: false,
        };
        let wait = std::time::Duration::from_mins(1);
        let output = headless::diagram_output(app, ctx, None, diagram, figure, wait)
            .map_err(|e| Failure::other(e.to_string()))?;
        let size = egui::vec2(FIGURE_SIZE[0] as f32, FIGURE_SIZE[1] as f32);
        let svg = crate::svg::document(&output.shapes, size);
        // Inline in HTML: no XML declaration.
        let svg = match svg.find("<svg") {
            Some(start) => svg[start..].to_owned(),
            None => svg,
        };
        Ok(Some(svg))
    }
}
