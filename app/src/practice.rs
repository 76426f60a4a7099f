//! The practice panel: exam-style questions for the topic on screen, the
//! student's answers checked field by field, the first wrong step named,
//! hints one step at a time and the worked answer. The questions, their
//! working and the grading are core's ([`gfxlab_core::practice`]); this is
//! how they look, and what the score keeps.
//!
//! A topic that practises ([`Practises`]) is told to show each question's
//! scene with the answer hidden, and then the student's answer beside the
//! right one.

use egui::{Color32, RichText};
use gfxlab_core::practice::{
    self, Difficulty, Field, Given, Grade, Kind, Question, Solution, Topic, Value, Verdict,
};

use std::collections::{BTreeMap, BTreeSet};

use crate::state::practice::{KindHistory, SavedQuestion, Score, TopicPractice};

/// Green for a right field, red for a wrong one.
const RIGHT: Color32 = Color32::from_rgb(90, 200, 110);
/// The student's own answer where a view draws it beside the right one.
pub const STUDENT: Color32 = Color32::from_rgb(255, 90, 220);
const WRONG: Color32 = Color32::from_rgb(235, 100, 100);
/// Room beside each answer field for its verdict and marks ("not answered
/// 0/2").
const VERDICT_WIDTH: f32 = 130.0;
/// A field that is wrong against the working but follows from the
/// student's own earlier values (follow-through).
const FOLLOWS: Color32 = Color32::from_rgb(230, 180, 60);

/// A topic whose view can pose a practice question.
pub trait Practises {
    /// The exam topic whose questions it takes.
    fn practice_topic(&self) -> Topic;
    /// Show the question's scene (for the kinds that have one); `solution`
    /// is its working, for what is drawn once it is answered. Undo brings
    /// the scene before back.
    fn pose(&mut self, given: &Given, solution: &Solution);
    /// Show or hide the parts of the view that give the answer away (the
    /// shell calls it every frame: hidden while the panel is open on an
    /// unanswered question of the topic).
    fn hide_answer(&mut self, hidden: bool);
    /// After the working is shown: mark the student's answers in the view
    /// beside the right ones (`None` clears the marks).
    fn show_attempt(&mut self, answers: Option<&[(&'static str, Value)]>);
    /// The practice panel was closed: show the topic's own scene again,
    /// without the student's marks.
    fn leave(&mut self) {
        self.show_attempt(None);
    }
}

/// A question on screen and what the student did with it.
struct Attempt {
    seed: u64,
    difficulty: Difficulty,
    question: Question,
    solution: Solution,
    /// What the student typed, field by field.
    inputs: Vec<String>,
    /// The last check, if any.
    grade: Option<Grade>,
    /// Why a field could not be read at the last check.
    unreadable: Vec<Option<String>>,
    /// Steps of the working shown as hints.
    hints: usize,
    working_shown: bool,
    /// Checks so far.
    checks: u32,
    /// Counted as right in the score.
    counted_right: bool,
    /// The marks counted in the score: the best check's before the working
    /// was shown.
    counted_marks: u32,
    /// The mistakes already counted in the kind's record.
    counted_mistakes: BTreeSet<&'static str>,
}

/// One exam topic's practice panel.
pub struct PracticePanel {
    topic: Topic,
    difficulty: Difficulty,
    kind: Option<Kind>,
    score: Score,
    /// Each kind's record, by [`Kind::id`].
    history: BTreeMap<String, KindHistory>,
    attempt: Option<Attempt>,
    /// The seed field's text.
    seed_text: String,
    /// Why the seed field could not be used.
    seed_problem: Option<String>,
}

impl PracticePanel {
    /// The panel as saved; the question on screen is drawn again from its
    /// seed. Anything that cannot be read gives the defaults.
    pub fn new(topic: Topic, saved: &TopicPractice) -> Self {
        let saved = if saved.validate(topic).is_ok() {
            saved.clone()
        } else {
            TopicPractice::default()
        };
        let mut panel = Self {
            topic,
            difficulty: Difficulty::from_id(&saved.difficulty).unwrap_or_default(),
            kind: saved.kind.as_deref().and_then(Kind::from_id),
            score: saved.score,
            history: saved.history.clone(),
            attempt: None,
            seed_text: String::new(),
            seed_problem: None,
        };
        if let Some(q) = &saved.question
            && let (Some(kind), Some(difficulty)) =
                (Kind::from_id(&q.kind), Difficulty::from_id(&q.difficulty))
        {
            panel.draw(Some(kind), difficulty, q.seed);
        }
        panel
    }

    /// What is saved.
    pub fn state(&self) -> TopicPractice {
        TopicPractice {
            score: self.score,
            difficulty: self.difficulty.id().to_owned(),
            kind: self.kind.map(|k| k.id().to_owned()),
            question: self.attempt.as_ref().map(|a| SavedQuestion {
                kind: a.question.kind().id().to_owned(),
                difficulty: a.difficulty.id().to_owned(),
                seed: a.seed,
            }),
            history: self.history.clone(),
        }
    }

    /// The topic's questions.
    pub fn topic(&self) -> Topic {
        self.topic
    }

    /// The question on screen.
    pub fn question(&self) -> Option<&Question> {
        self.attempt.as_ref().map(|a| &a.question)
    }

    /// Puts the question on screen, if any, into the view: its scene, and
    /// no marks of an earlier answer.
    pub fn pose(&self, view: &mut dyn Practises) {
        if let Some(a) = &self.attempt {
            view.pose(&a.question.given, &a.solution);
            view.show_attempt(None);
        }
    }

    /// The score so far.
    pub fn score(&self) -> Score {
        self.score
    }

    /// Chooses the kind of the next question (`None`: any of the topic's).
    pub fn set_kind(&mut self, kind: Option<Kind>) {
        self.kind = kind.filter(|k| k.topic() == self.topic);
    }

    /// The last check of the question on screen.
    pub fn last_grade(&self) -> Option<&Grade> {
        self.attempt.as_ref().and_then(|a| a.grade.as_ref())
    }

    /// The answer is hidden in the view: a question is on screen, not yet
    /// answered right and its working not shown.
    pub fn hides_answer(&self) -> bool {
        self.attempt
            .as_ref()
            .is_some_and(|a| !a.working_shown && !a.grade.as_ref().is_some_and(|g| g.correct))
    }

    /// Draws question 1 of `seed` and puts it on screen. Returns false (and
    /// changes nothing) when the kind is not one of the topic's.
    fn draw(&mut self, kind: Option<Kind>, difficulty: Difficulty, seed: u64) -> bool {
        let Ok(mut questions) = practice::generate(self.topic, kind, difficulty, seed, 1) else {
            return false;
        };
        let Some(question) = questions.pop() else {
            return false;
        };
        let Ok(solution) = question.solve() else {
            return false;
        };
        let fields = question.kind().fields().len();
        self.seed_text = seed.to_string();
        self.seed_problem = None;
        self.attempt = Some(Attempt {
            seed,
            difficulty,
            question,
            solution,
            inputs: vec![String::new(); fields],
            grade: None,
            unreadable: vec![None; fields],
            hints: 0,
            working_shown: false,
            checks: 0,
            counted_right: false,
            counted_marks: 0,
            counted_mistakes: BTreeSet::new(),
        });
        true
    }

    /// A new question from a fresh seed.
    pub fn new_question(&mut self, seed: u64, view: &mut dyn Practises) {
        if self.draw(self.kind, self.difficulty, seed) {
            self.pose(view);
        }
    }

    /// Types `text` into field `index` (for tests and the panel).
    pub fn set_input(&mut self, index: usize, text: &str) {
        if let Some(input) = self.attempt.as_mut().and_then(|a| a.inputs.get_mut(index)) {
            text.clone_into(input);
        }
    }

    /// Each kind's record so far, by [`Kind::id`].
    pub fn history(&self) -> &BTreeMap<String, KindHistory> {
        &self.history
    }

    /// Counts a question of `kind` worth `out_of` marks as answered.
    fn count_answered(score: &mut Score, history: &mut KindHistory, out_of: u32) {
        score.answered += 1;
        score.out_of += out_of;
        history.answered += 1;
        history.out_of += out_of;
    }

    /// Reads the student's fields (those that read) and grades them: the
    /// score counts the question once, with the marks of its best check
    /// before the working is shown, and the kind's record the mistakes
    /// named.
    pub fn check(&mut self) {
        let Some(a) = &mut self.attempt else { return };
        let (answers, unreadable) = Self::read_inputs(a);
        a.unreadable = unreadable;
        let grade = practice::grade(&a.question, &a.solution, &answers);
        a.checks += 1;
        let kind = a.question.kind();
        let history = self.history.entry(kind.id().to_owned()).or_default();
        if a.checks == 1 && !a.working_shown {
            Self::count_answered(&mut self.score, history, kind.out_of());
        }
        if !a.working_shown {
            let gained = grade.marks().saturating_sub(a.counted_marks);
            self.score.marks += gained;
            history.marks += gained;
            a.counted_marks += gained;
            for mistake in grade.mistakes() {
                if a.counted_mistakes.insert(mistake) {
                    *history.mistakes.entry(mistake.to_owned()).or_default() += 1;
                }
            }
        }
        if grade.correct && !a.working_shown && !a.counted_right {
            a.counted_right = true;
            history.right += 1;
            self.score.right += 1;
            if a.checks == 1 && a.hints == 0 {
                self.score.clean += 1;
            }
            self.score.streak += 1;
            self.score.best_streak = self.score.best_streak.max(self.score.streak);
        } else if !grade.correct {
            self.score.streak = 0;
        }
        a.grade = Some(grade);
    }

    /// The student's answers as they read now (blank fields left out), and
    /// for each field why it could not be read, if it could not.
    fn read_inputs(a: &Attempt) -> (Vec<(&'static str, Value)>, Vec<Option<String>>) {
        let mut answers = Vec::new();
        let mut unreadable = Vec::new();
        for (field, text) in a.question.kind().fields().iter().zip(&a.inputs) {
            let problem = if text.trim().is_empty() {
                None
            } else {
                match Value::from_text(field.shape, text) {
                    Ok(value) => {
                        answers.push((field.name, value));
                        None
                    }
                    Err(problem) => Some(problem),
                }
            };
            unreadable.push(problem);
        }
        (answers, unreadable)
    }

    /// Reveals the next step of the working; a question with a hint is no
    /// longer clean.
    pub fn hint(&mut self) {
        if let Some(a) = &mut self.attempt {
            a.hints = (a.hints + 1).min(a.solution.steps.len());
        }
    }

    /// Reveals the whole working and marks the student's answer in the view.
    pub fn show_working(&mut self, view: &mut dyn Practises) {
        let Some(a) = &mut self.attempt else { return };
        if !a.working_shown && !a.counted_right {
            if a.checks == 0 {
                let kind = a.question.kind();
                let history = self.history.entry(kind.id().to_owned()).or_default();
                Self::count_answered(&mut self.score, history, kind.out_of());
            }
            self.score.streak = 0;
        }
        a.working_shown = true;
        let (answers, _) = Self::read_inputs(a);
        view.show_attempt(Some(&answers));
    }

    /// Clears the score and each kind's record (not the question on
    /// screen).
    pub fn reset_score(&mut self) {
        self.score = Score::default();
        self.history.clear();
    }

    /// The panel. `view` is the topic on screen.
    pub fn ui(&mut self, ui: &mut egui::Ui, view: &mut dyn Practises) {
        ui.horizontal(|ui| {
            ui.heading("Practice");
            ui.label(RichText::new("Ctrl+P").small().weak());
        });
        let s = self.score;
        ui.horizontal_wrapped(|ui| {
            ui.label(format!(
                "Score {} of {} \u{b7} {} of {} marks ({}) \u{b7} clean {} \u{b7} streak {} (best {})",
                s.right,
                s.answered,
                s.marks,
                s.out_of,
                percent(s.marks, s.out_of),
                s.clean,
                s.streak,
                s.best_streak
            ));
            if crate::widgets::small_button(ui, "Reset score")
                .on_hover_text(
                    "Start counting again (the score and each kind's record); the question on \
                     screen stays",
                )
                .clicked()
            {
                self.reset_score();
            }
        });
        self.history_ui(ui);
        ui.separator();
        self.choice_ui(ui, view);
        ui.separator();
        if self.attempt.is_some() {
            self.question_ui(ui, view);
        } else {
            ui.label(
                "Press New question: its scene comes up in the view with the answer hidden. \
                 Work it out, type your numbers (decimals or fractions such as 9/16; \u{201c}none\u{201d} \
                 where there is no value) and press Check.",
            );
        }
    }

    /// Each kind's record: answered, right, marks, and the mistakes that
    /// came up most (folded away until opened).
    fn history_ui(&self, ui: &mut egui::Ui) {
        if self.history.is_empty() {
            return;
        }
        egui::CollapsingHeader::new("By kind")
            .id_salt(("practice history", self.topic.id()))
            .show(ui, |ui| {
                for kind in self.topic.kinds() {
                    let Some(h) = self.history.get(kind.id()) else {
                        continue;
                    };
                    ui.label(RichText::new(kind.title()).strong());
                    ui.label(format!(
                        "{} answered, {} right, {} of {} marks ({})",
                        h.answered,
                        h.right,
                        h.marks,
                        h.out_of,
                        percent(h.marks, h.out_of)
                    ));
                    let mut mistakes: Vec<(&String, &u32)> = h.mistakes.iter().collect();
                    mistakes.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
                    if !mistakes.is_empty() {
                        let listed: Vec<String> = mistakes
                            .iter()
                            .take(3)
                            .map(|(id, n)| format!("{id} \u{d7}{n}"))
                            .collect();
                        ui.label(
                            RichText::new(format!("Most common: {}", listed.join(", ")))
                                .small()
                                .color(WRONG),
                        );
                    }
                }
            });
    }

    /// Difficulty, kind, seed and New question.
    fn choice_ui(&mut self, ui: &mut egui::Ui, view: &mut dyn Practises) {
        ui.horizontal(|ui| {
            ui.label("Difficulty:");
            ui.selectable_value(&mut self.difficulty, Difficulty::Exam, "Exam")
                .on_hover_text("Numbers to do by hand");
            ui.selectable_value(&mut self.difficulty, Difficulty::Harder, "Harder")
                .on_hover_text("Any numbers");
        });
        ui.horizontal(|ui| {
            let label = self.kind.map_or("Any kind", Kind::title);
            egui::ComboBox::from_label("question")
                .selected_text(label)
                .width(200.0)
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut self.kind, None, "Any kind");
                    for kind in self.topic.kinds() {
                        ui.selectable_value(&mut self.kind, Some(kind), kind.title());
                    }
                });
        });
        ui.horizontal(|ui| {
            if ui
                .button("New question")
                .on_hover_text("Draw a question from a new seed")
                .clicked()
            {
                let seed = seed_from_clock(ui.ctx().cumulative_pass_nr());
                self.new_question(seed, view);
            }
            ui.label("Seed:");
            let response = ui.add(
                egui::TextEdit::singleline(&mut self.seed_text)
                    .desired_width(80.0)
                    .hint_text("number"),
            );
            let enter = response.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            if ui
                .button("Load")
                .on_hover_text("Draw the question of this seed again")
                .clicked()
                || enter
            {
                match self.seed_text.trim().parse::<u64>() {
                    Ok(seed) => self.new_question(seed, view),
                    Err(_) => {
                        self.seed_problem =
                            Some("A seed is a whole number such as 1234.".to_owned());
                    }
                }
            }
        });
        if let Some(problem) = &self.seed_problem {
            ui.colored_label(WRONG, problem);
        }
    }

    /// The question, the fields, Check / Hint / Show working and the working.
    fn question_ui(&mut self, ui: &mut egui::Ui, view: &mut dyn Practises) {
        let Some(a) = &mut self.attempt else { return };
        ui.label(
            RichText::new(format!(
                "{} ({} marks)",
                a.question.kind().title(),
                a.question.kind().out_of()
            ))
            .strong(),
        );
        ui.label(a.question.prompt());
        ui.add_space(4.0);
        let fields = a.question.kind().fields();
        let mut submit = false;
        for (i, field) in fields.iter().enumerate() {
            let label = ui.label(field.label);
            let Some(input) = a.inputs.get_mut(i) else {
                continue;
            };
            let mark = a.grade.as_ref().and_then(|g| g.fields.get(i));
            let problem = a.unreadable.get(i).and_then(Option::as_ref);
            ui.horizontal(|ui| {
                let response = ui
                    .add(
                        egui::TextEdit::singleline(input)
                            .desired_width((ui.available_width() - VERDICT_WIDTH).max(80.0))
                            .hint_text(hint_text(field)),
                    )
                    .labelled_by(label.id);
                if response.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                    submit = true;
                }
                match (problem, mark) {
                    (Some(_), _) => {
                        ui.colored_label(WRONG, "unreadable");
                    }
                    (None, Some(m)) => {
                        let (colour, word) = match m.verdict {
                            Verdict::Right => (RIGHT, "right"),
                            Verdict::Follows => (FOLLOWS, "ft"),
                            Verdict::Wrong => (WRONG, "wrong"),
                            Verdict::Missing => (WRONG, "not answered"),
                        };
                        ui.colored_label(colour, format!("{word} {}/{}", m.marks, m.out_of()))
                            .on_hover_text(verdict_help(m.verdict));
                    }
                    (None, None) => {}
                }
            });
            if let Some(problem) = problem {
                ui.label(RichText::new(problem).small().color(WRONG));
            } else if let Some(m) = mark
                && let Some(feedback) = &m.feedback
            {
                let named = m.mistake.map_or(String::new(), |id| format!(" ({id})"));
                ui.label(
                    RichText::new(format!("{feedback}{named}"))
                        .small()
                        .color(WRONG),
                );
            }
        }
        let steps = a.solution.steps.len();
        let (hints, working_shown) = (a.hints, a.working_shown);
        let mut hint = false;
        let mut show = false;
        ui.horizontal(|ui| {
            if ui
                .button("Check")
                .on_hover_text("Mark each field right or wrong (Enter in a field)")
                .clicked()
            {
                submit = true;
            }
            let more_hints = hints < steps && !working_shown;
            if ui
                .add_enabled(
                    more_hints,
                    egui::Button::new(format!("Hint ({hints} of {steps})")),
                )
                .on_hover_text("Show the next step of the working; the question is then no longer clean")
                .clicked()
            {
                hint = true;
            }
            if ui
                .add_enabled(!working_shown, egui::Button::new("Show working"))
                .on_hover_text("Show every step with the numbers, and your answer beside the right one in the view")
                .clicked()
            {
                show = true;
            }
        });
        if submit {
            self.check();
        }
        if hint {
            self.hint();
        }
        if show {
            self.show_working(view);
        }
        let Some(a) = &self.attempt else { return };
        if let Some(grade) = &a.grade {
            let right = grade.fields.iter().filter(|f| f.correct).count();
            let marks = format!(
                "{} of {} marks ({})",
                grade.marks(),
                grade.out_of(),
                percent(grade.marks(), grade.out_of())
            );
            if grade.correct {
                ui.colored_label(
                    RIGHT,
                    RichText::new(format!("All right: {marks}.")).strong(),
                );
            } else {
                let follows = grade
                    .fields
                    .iter()
                    .filter(|f| f.verdict == Verdict::Follows)
                    .count();
                let ft = if follows > 0 {
                    format!(" and {follows} follow-through (ft)")
                } else {
                    String::new()
                };
                ui.colored_label(
                    WRONG,
                    format!("{right} of {} right{ft}: {marks}.", grade.fields.len()),
                );
                if let Some(step) = &grade.first_wrong_step {
                    ui.label(RichText::new(format!("First wrong step: {step}")).color(WRONG));
                }
            }
        }
        let shown = if a.working_shown {
            a.solution.steps.len()
        } else {
            a.hints
        };
        if shown > 0 {
            ui.add_space(4.0);
            ui.label(RichText::new(if a.working_shown { "Working" } else { "Hints" }).strong());
            let wrong_at = a.grade.as_ref().and_then(|g| g.first_wrong_index);
            for (n, step) in a.solution.steps.iter().take(shown).enumerate() {
                let text = RichText::new(format!("{}. {}", n + 1, step.text));
                ui.label(if Some(n) == wrong_at {
                    text.color(WRONG)
                } else {
                    text
                });
            }
        }
        if a.working_shown {
            ui.add_space(4.0);
            let answer: Vec<String> = a
                .solution
                .answer
                .iter()
                .map(|(f, v)| format!("{} = {} [{}]", f.name, v.text(), f.marks))
                .collect();
            let answer = format!("Answer: {}", answer.join("; "));
            ui.label(RichText::new(&answer).strong());
            ui.horizontal_wrapped(|ui| {
                ui.label(
                    RichText::new(
                        "[n]: the marks a field is worth; ft: follow-through on your own values",
                    )
                    .small()
                    .weak(),
                );
                if crate::widgets::small_button(ui, "Copy working")
                    .on_hover_text("Put the question, its steps and the answer on the clipboard")
                    .clicked()
                {
                    let steps: Vec<String> = a
                        .solution
                        .steps
                        .iter()
                        .enumerate()
                        .map(|(n, step)| format!("{}. {}", n + 1, step.text))
                        .collect();
                    ui.ctx().copy_text(format!(
                        "{}\n\n{}\n\n{answer}\n",
                        a.question.prompt(),
                        steps.join("\n")
                    ));
                }
            });
        }
        ui.label(
            RichText::new(format!(
                "Seed {} \u{b7} {} \u{b7} {}",
                a.seed,
                a.difficulty.id(),
                a.question.kind().id()
            ))
            .small()
            .weak(),
        );
    }
}

/// `marks` of `out_of` as a whole percentage: "85 %" ("no marks yet"
/// before any question is worth some).
pub fn percent(marks: u32, out_of: u32) -> String {
    if out_of == 0 {
        return "no marks yet".to_owned();
    }
    format!(
        "{} %",
        (f64::from(marks) * 100.0 / f64::from(out_of)).round()
    )
}

/// What a field's verdict means, for its hover.
fn verdict_help(verdict: Verdict) -> &'static str {
    match verdict {
        Verdict::Right => "Agrees with the working: the field's marks",
        Verdict::Follows => {
            "Follow-through: not the working's value, but what the working gives from your own \
             earlier answers, so it earns its marks"
        }
        Verdict::Wrong => {
            "Neither the working's value nor one that follows from your earlier answers"
        }
        Verdict::Missing => "Not answered",
    }
}

/// What a field's empty box says.
fn hint_text(field: &Field) -> &'static str {
    match field.shape {
        practice::Shape::Number => "e.g. -10 or 9/16",
        practice::Shape::Count => "a whole number",
        practice::Shape::Point | practice::Shape::Direction => "x, y, z",
        practice::Shape::Name(_) => "miss, behind, outside, inside",
        practice::Shape::List => "w1, w2, \u{2026}",
    }
}

/// A seed for a new question, from the clock (mixed with `salt`, so that
/// two presses in one clock tick differ), short enough to type back.
pub fn seed_from_clock(salt: u64) -> u64 {
    let now = web_time::SystemTime::now()
        .duration_since(web_time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64);
    (now ^ salt.wrapping_mul(0x9E37_79B9_7F4A_7C15)) % 1_000_000
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use gfxlab_core::practice::{Difficulty, Topic, generate};

    use super::*;

    /// Every prompt, label, step and answer a question can show, for all
    /// kinds at both difficulties.
    fn every_text() -> Vec<String> {
        let mut texts = Vec::new();
        for topic in Topic::ALL {
            for difficulty in Difficulty::ALL {
                for q in generate(topic, None, difficulty, 1, 60).unwrap() {
                    texts.push(q.prompt());
                    texts.push(q.kind().title().to_owned());
                    let solution = q.solve().unwrap();
                    for step in &solution.steps {
                        texts.push(step.text.clone());
                        texts.push(step.formula.clone());
                    }
                    for (field, value) in &solution.answer {
                        texts.push(field.label.to_owned());
                        texts.push(hint_text(field).to_owned());
                        texts.push(value.text());
                    }
                }
            }
        }
        texts
    }

    #[test]
    fn every_practice_text_has_its_glyphs_in_the_apps_font() {
        let ctx = egui::Context::default();
        // The fonts are loaded by the first pass.
        let mut output = ctx.run_ui(egui::RawInput::default(), |_| {});
        output.textures_delta.clear();
        let font = egui::FontId::proportional(14.0);
        let mut missing = BTreeSet::new();
        ctx.fonts_mut(|fonts| {
            for text in every_text() {
                for c in text.chars() {
                    if !fonts.has_glyph(&font, c) {
                        missing.insert(c);
                    }
                }
            }
        });
        assert!(missing.is_empty(), "no glyph for {missing:?}");
    }
}
