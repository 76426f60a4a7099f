//! Practice mode in the app: the panel in each exam topic before a check,
//! after a wrong check and with the working shown; the answer hidden in the
//! views until then; Ctrl+P; the score saved and restored.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use gfxlab::state::practice::SavedQuestion;
use gfxlab::topics::ray::RayTopic;
use gfxlab::topics::sphere::SphereTopic;
use gfxlab::topics::subdivision::SubdivisionTopic;
use gfxlab::{AppState, GfxApp};
use gfxlab_core::practice::{Kind, Value};
use gfxlab_tests::app_harness;

/// Wide enough for the topic list, the controls, the practice panel and a
/// view of about 450 points between them (the pictures are of the view and
/// the practice panel).
const SIZE: egui::Vec2 = egui::vec2(1240.0, 780.0);

fn harness_on(topic: &str) -> Harness<'static, GfxApp> {
    let mut state = AppState {
        topic: topic.to_owned(),
        ..AppState::default()
    };
    state.practice.open = true;
    let mut harness = app_harness(state, SIZE);
    harness.run();
    harness
}

/// Draws the question of `seed` of `kind` in the topic on screen.
fn pose(harness: &mut Harness<'static, GfxApp>, kind: Kind, seed: u64) {
    harness
        .state_mut()
        .with_practice(|panel, view| {
            panel.set_kind(Some(kind));
            panel.new_question(seed, view);
        })
        .expect("the topic takes practice questions");
    harness.run();
}

/// The working's answers, as text a student would type.
fn typed_answers(harness: &mut Harness<'static, GfxApp>) -> Vec<String> {
    harness
        .state_mut()
        .with_practice(|panel, _| {
            let question = panel.question().expect("a question is on screen");
            let solution = question.solve().expect("it has a working");
            solution
                .answer
                .iter()
                .map(|(_, v)| match v {
                    Value::Nothing => "none".to_owned(),
                    other => other.text(),
                })
                .collect()
        })
        .expect("practice")
}

fn type_in(harness: &mut Harness<'static, GfxApp>, answers: &[String]) {
    harness
        .state_mut()
        .with_practice(|panel, _| {
            for (i, text) in answers.iter().enumerate() {
                panel.set_input(i, text);
            }
        })
        .expect("practice");
    harness.run();
}

fn check(harness: &mut Harness<'static, GfxApp>) {
    harness.get_by_label("Check").click();
    harness.run();
}

/// The three pictures of one topic: before checking, after a check with
/// field `wrong` off, and with the working shown.
fn three_snapshots(
    topic: &str,
    kind: Kind,
    seed: u64,
    wrong: usize,
    wrong_text: &str,
) -> Harness<'static, GfxApp> {
    let mut harness = harness_on(topic);
    pose(&mut harness, kind, seed);
    let region = gfxlab_tests::practice_region(&harness);
    gfxlab_tests::snapshot_region(&mut harness, format!("practice_{topic}_question"), region);

    let mut answers = typed_answers(&mut harness);
    wrong_text.clone_into(&mut answers[wrong]);
    type_in(&mut harness, &answers);
    check(&mut harness);
    let first_wrong = harness
        .state_mut()
        .with_practice(|panel, _| panel.last_grade().and_then(|g| g.first_wrong_step.clone()))
        .expect("practice")
        .expect("a wrong field names its step");
    assert!(
        harness
            .query_by_label_contains("First wrong step")
            .is_some(),
        "the panel names the step: {first_wrong}"
    );
    let region = gfxlab_tests::practice_region(&harness);
    gfxlab_tests::snapshot_region(&mut harness, format!("practice_{topic}_wrong"), region);

    harness.get_by_label("Show working").click();
    harness.run();
    let region = gfxlab_tests::practice_region(&harness);
    gfxlab_tests::snapshot_region(&mut harness, format!("practice_{topic}_working"), region);
    harness
}

#[test]
fn ray_practice_hides_the_answer_until_checked_and_marks_the_students_roots() {
    let _ = three_snapshots("ray", Kind::RaySolve, 11, 4, "123");
}

/// Budget 290 on the icosahedron: level 1 (80 triangles) is right; the
/// student's level 2 (320, over the budget) is drawn beside it.
#[test]
fn sphere_practice_snapshots() {
    use gfxlab_core::tessellation::{Base, SphereSpec};
    let harness = three_snapshots("sphere", Kind::SphereLevel, 4, 0, "2");
    let sphere = harness.state().topic::<SphereTopic>();
    let shown = sphere.shown.as_ref().map(|s| s.spec);
    assert_eq!(
        shown,
        Some(SphereSpec::Split {
            base: Base::Icosahedron,
            level: 1
        }),
        "the right level is on screen"
    );
    let attempt = sphere.attempt.as_ref().expect("the student's sphere");
    assert_eq!(
        attempt.spec,
        SphereSpec::Split {
            base: Base::Icosahedron,
            level: 2
        }
    );
    let mesh = attempt.mesh.as_ref().expect("small enough to draw");
    assert_eq!(mesh.face_count(), 320);
}

/// Valence 8: the exam gives q2 … q6 −1/80 each; the student spreads the
/// −1/16 over all seven neighbours, and view B subdivides with that.
#[test]
fn subdivision_practice_snapshots() {
    let seven = ["-1/112"; 7].join(", ");
    let harness = three_snapshots("subdivision", Kind::EvWeights, 2, 0, &seven);
    let topic = harness.state().topic::<SubdivisionTopic>();
    let rules = topic.practice_rules.as_ref().expect("a weights question");
    assert_eq!(rules.valence, 8);
    let student = rules.student.as_ref().expect("the student's rule");
    // Shares of the stencil: (−1/112)/(−1/16) = 1/7 on each of q1 … q7.
    let shares = student.rules.rule(8).straight.q;
    assert_eq!(shares.len(), 8);
    assert!(shares[0].abs() < 1e-15, "q0 gets none");
    assert!(
        shares[1..].iter().all(|s| (s - 1.0 / 7.0).abs() < 1e-12),
        "{shares:?}"
    );
    let (a, b) = (
        topic.built.as_ref().expect("the exam's surface"),
        topic.compare_built.as_ref().expect("the student's surface"),
    );
    assert_eq!(a.faces, b.faces, "the same patch and level");
}

#[test]
fn the_answer_shows_in_the_ray_views_only_after_a_right_check() {
    let mut harness = harness_on("ray");
    pose(&mut harness, Kind::RaySolve, 11);
    let hidden = |h: &Harness<'static, GfxApp>| {
        h.state().topic::<RayTopic>().intersection().is_some()
            && h.query_by_label("Practice: the answer is hidden until you check it")
                .is_some()
    };
    assert!(hidden(&harness));
    let answers = typed_answers(&mut harness);
    // The scene in the view is the question's.
    let given = harness
        .state_mut()
        .with_practice(|panel, _| panel.question().map(|q| q.given.clone()))
        .flatten()
        .expect("a question");
    let gfxlab_core::practice::Given::RaySolve(query) = given else {
        panic!("a ray question")
    };
    assert_eq!(harness.state().topic::<RayTopic>().query(), &query);

    type_in(&mut harness, &answers);
    check(&mut harness);
    assert!(!hidden(&harness), "a right answer shows the views again");
    let score = harness
        .state_mut()
        .with_practice(|panel, _| panel.score())
        .expect("practice");
    assert_eq!(
        (score.answered, score.right, score.clean, score.streak),
        (1, 1, 1, 1)
    );

    // Ctrl+P closes the panel; the state saves its score and question.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::P);
    harness.run();
    assert!(!harness.state().practice_open());
    assert!(harness.query_by_label("Show working").is_none());
    let saved = harness.state().state();
    assert_eq!(saved.practice.ray.score.right, 1);
    assert_eq!(
        saved.practice.ray.question,
        Some(SavedQuestion {
            kind: "ray.solve".into(),
            difficulty: "exam".into(),
            seed: 11
        })
    );
    // A link never carries the score.
    let link = harness.state().link().fragment();
    assert!(!link.contains("practice"), "{link}");

    // Restored: the same question and score.
    let mut restored = app_harness(saved, SIZE);
    restored.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::P);
    restored.run();
    let (score, seed) = restored
        .state_mut()
        .with_practice(|panel, _| (panel.score(), panel.question().map(|q| q.given.clone())))
        .expect("practice");
    assert_eq!(score.right, 1);
    assert_eq!(seed, Some(gfxlab_core::practice::Given::RaySolve(query)));
}

#[test]
fn hints_cost_the_clean_mark_and_showing_the_working_ends_the_streak() {
    let mut harness = harness_on("sphere");
    pose(&mut harness, Kind::SphereCounts, 9);
    let answers = typed_answers(&mut harness);
    harness.get_by_label_contains("Hint (0 of").click();
    harness.run();
    assert!(harness.query_by_label_contains("Hint (1 of").is_some());
    type_in(&mut harness, &answers);
    check(&mut harness);
    pose(&mut harness, Kind::SphereCounts, 10);
    harness.get_by_label("Show working").click();
    harness.run();
    let score = harness
        .state_mut()
        .with_practice(|panel, _| panel.score())
        .expect("practice");
    assert_eq!(
        (
            score.answered,
            score.right,
            score.clean,
            score.streak,
            score.best_streak
        ),
        (2, 1, 0, 0, 1)
    );
    harness.get_by_label("Reset score").click();
    harness.run();
    let score = harness
        .state_mut()
        .with_practice(|panel, _| panel.score())
        .expect("practice");
    assert_eq!(score, gfxlab::state::practice::Score::default());
}

#[test]
fn a_face_point_question_shows_its_net_then_the_new_point_beside_the_students() {
    let mut harness = harness_on("subdivision");
    pose(&mut harness, Kind::FacePoint, 3);
    assert!(
        harness
            .state()
            .topic::<SubdivisionTopic>()
            .shows_practice_points()
    );
    let region = gfxlab_tests::practice_region(&harness);
    gfxlab_tests::snapshot_region(&mut harness, "practice_subdivision_net_question", region);
    // The midpoint of the face, a common slip: the heights are left out.
    type_in(&mut harness, &["1.5, 0, 1.5".to_owned()]);
    check(&mut harness);
    harness.get_by_label("Show working").click();
    harness.run();
    let region = gfxlab_tests::practice_region(&harness);
    gfxlab_tests::snapshot_region(&mut harness, "practice_subdivision_net_working", region);
    // Closing the panel brings the mesh back.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::P);
    harness.run();
    assert!(
        !harness
            .state()
            .topic::<SubdivisionTopic>()
            .shows_practice_points()
    );
}

#[test]
fn a_saved_question_comes_back_with_its_scene() {
    let mut harness = harness_on("subdivision");
    pose(&mut harness, Kind::EdgePoint, 5);
    let saved = harness.state().state();
    let mut restored = app_harness(saved, SIZE);
    restored.run();
    assert!(
        !restored
            .state()
            .topic::<SubdivisionTopic>()
            .shows_practice_points()
    );
    restored.state_mut().pose_saved_questions();
    restored.run();
    assert!(
        restored
            .state()
            .topic::<SubdivisionTopic>()
            .shows_practice_points()
    );
}

/// A UV sphere's lines could be counted, so the view leaves it out until
/// the question is answered; then the student's sphere (one segment too
/// many here) is drawn beside the right one.
#[test]
fn a_uv_question_hides_the_sphere_then_draws_the_students_beside_it() {
    use gfxlab_core::tessellation::SphereSpec;
    let mut harness = harness_on("sphere");
    pose(&mut harness, Kind::SphereUv, 1);
    harness.get_by_label_contains("the UV sphere is hidden until you answer");
    let answers = typed_answers(&mut harness);
    let number = |i: usize| answers[i].parse::<u32>().expect("a whole number");
    let (segments, rings) = (number(0), number(1));
    let mut mine = answers.clone();
    mine[0] = (segments + 1).to_string();
    type_in(&mut harness, &mine);
    check(&mut harness);
    harness.get_by_label("Show working").click();
    harness.run();
    assert!(
        harness
            .query_by_label_contains("the UV sphere is hidden")
            .is_none()
    );
    let sphere = harness.state().topic::<SphereTopic>();
    assert_eq!(
        sphere.shown.as_ref().map(|s| s.spec),
        Some(SphereSpec::Uv { rings, segments })
    );
    let attempt = sphere.attempt.as_ref().expect("the student's sphere");
    assert_eq!(
        attempt.spec,
        SphereSpec::Uv {
            rings,
            segments: segments + 1
        }
    );
    assert!(attempt.mesh.is_some());
    let region = gfxlab_tests::practice_region(&harness);
    gfxlab_tests::snapshot_region(&mut harness, "practice_sphere_uv_working", region);
}

/// `subdivision.spectrum`: the right names grade right; "no" where the
/// spectrum says C1 is marked at the C1 step; the working lists Reif's
/// conditions and μ against λ1².
#[test]
fn subdivision_spectrum_practice() {
    let mut harness = harness_on("subdivision");
    // Seed 6: Kobbelt's rules at valence 6, C1 with unbounded curvature.
    pose(&mut harness, Kind::Spectrum, 6);
    let answers = typed_answers(&mut harness);
    assert_eq!(answers, ["yes", "unbounded"]);
    type_in(&mut harness, &answers);
    check(&mut harness);
    let grade = |harness: &mut Harness<'static, GfxApp>| {
        harness
            .state_mut()
            .with_practice(|panel, _| panel.last_grade().cloned())
            .expect("practice")
            .expect("graded")
    };
    assert!(grade(&mut harness).correct);
    type_in(&mut harness, &["no".to_owned(), "unbounded".to_owned()]);
    check(&mut harness);
    let g = grade(&mut harness);
    assert!(!g.correct);
    let step = g.first_wrong_step.expect("the wrong field's step");
    assert!(
        step.starts_with("C1 when all three hold (with a regular characteristic map): you have no"),
        "{step}"
    );
    harness.get_by_label("Show working").click();
    harness.run();
    let region = gfxlab_tests::practice_region(&harness);
    gfxlab_tests::snapshot_region(
        &mut harness,
        "practice_subdivision_spectrum_working",
        region,
    );
}

/// Marking as an examiner: with b = 4 for 8 (the 2 of b dropped) and the
/// discriminant worked from that 4, the panel marks b wrong and names the
/// mistake, the discriminant "ft" with its mark, and the score counts 11 of
/// 13 marks; a second check with b mended raises the question's marks to
/// 13 without counting the mistake twice; the kind's record keeps it until
/// Reset score.
#[test]
fn the_panel_marks_follow_through_and_names_the_mistake() {
    let mut harness = harness_on("ray");
    // Seed 7: a = 6, b = 8, c = 47, b² − 4ac = −1064, a miss.
    pose(&mut harness, Kind::RaySolve, 7);
    let mut answers = typed_answers(&mut harness);
    assert_eq!(answers[..4], ["6", "8", "47", "\u{2212}1064"]);
    answers[1] = "4".to_owned();
    // 4² − 4·6·47 = −1112.
    answers[3] = "-1112".to_owned();
    type_in(&mut harness, &answers);
    check(&mut harness);
    assert!(
        harness.query_by_label("ft 1/1").is_some(),
        "the discriminant follows"
    );
    assert!(harness.query_by_label("wrong 0/2").is_some(), "b is wrong");
    assert!(
        harness
            .query_by_label_contains("so b is twice (E \u{2212} C)\u{b7}D. (ray.b_factor)")
            .is_some(),
        "the mistake is named with its feedback"
    );
    assert!(
        harness
            .query_by_label_contains(
                "7 of 9 right and 1 follow-through (ft): 11 of 13 marks (85 %)."
            )
            .is_some()
    );
    let region = gfxlab_tests::practice_region(&harness);
    gfxlab_tests::snapshot_region(&mut harness, "practice_ray_follow_through", region);
    let record = |harness: &mut Harness<'static, GfxApp>| {
        harness
            .state_mut()
            .with_practice(|panel, _| {
                (
                    panel.score(),
                    panel
                        .history()
                        .get("ray.solve")
                        .cloned()
                        .unwrap_or_default(),
                )
            })
            .expect("practice")
    };
    let (score, history) = record(&mut harness);
    assert_eq!((score.answered, score.marks, score.out_of), (1, 11, 13));
    assert_eq!(
        (history.answered, history.marks, history.out_of),
        (1, 11, 13)
    );
    assert_eq!(history.mistakes.get("ray.b_factor"), Some(&1));

    // Mended: all right, 13 marks, the mistake counted once.
    answers[1] = "8".to_owned();
    answers[3] = "-1064".to_owned();
    type_in(&mut harness, &answers);
    check(&mut harness);
    let (score, history) = record(&mut harness);
    assert_eq!(
        (score.answered, score.right, score.marks, score.out_of),
        (1, 1, 13, 13)
    );
    assert_eq!((history.right, history.marks), (1, 13));
    assert_eq!(history.mistakes.get("ray.b_factor"), Some(&1));
    // Saved with the app, and cleared with the score.
    let saved = harness.state().state().practice.ray.clone();
    assert_eq!(saved.history.get("ray.solve"), Some(&history));
    assert_eq!(saved.score.marks, 13);
    harness.get_by_label("Reset score").click();
    harness.run();
    let (score, history) = record(&mut harness);
    assert_eq!((score.marks, score.out_of, history.answered), (0, 0, 0));
}

/// Copy working puts the question, its numbered steps and the answer with
/// its marks on the clipboard (the desktop's own with eframe's clipboard).
#[test]
fn copy_working_puts_the_worked_answer_on_the_clipboard() {
    // A short working, so that the button is in view.
    let mut harness = harness_on("sphere");
    pose(&mut harness, Kind::SphereLevel, 4);
    harness.get_by_label("Show working").click();
    harness.run();
    harness.get_by_label("Copy working").click();
    let mut copied: Vec<String> = Vec::new();
    for _ in 0..3 {
        harness.step();
        copied.extend(
            harness
                .output()
                .platform_output
                .commands
                .iter()
                .filter_map(|c| match c {
                    egui::OutputCommand::CopyText(text) => Some(text.clone()),
                    _ => None,
                }),
        );
    }
    assert_eq!(copied.len(), 1, "{copied:?}");
    let text = &copied[0];
    assert!(
        text.starts_with("A sphere is made from the icosahedron (20 faces)"),
        "{text}"
    );
    assert!(
        text.contains("\n1. N0 = 20, the faces of the icosahedron\n"),
        "{text}"
    );
    assert!(
        text.ends_with("\n\nAnswer: level = 1 [2]; triangles = 80 [1]\n"),
        "{text}"
    );
}
