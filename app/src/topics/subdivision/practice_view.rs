//! What the subdivision view shows for a practice question: the question's
//! points (four along a line of the net, or the 4×4 net around a face)
//! with the new point hidden until the question is answered, then the right
//! new point and the student's beside it.

use egui::Color32;
use glam::{DVec3, Vec3};

use crate::viewport::{Framing, Label, LineSet, PointSet, Scene};

/// The given points.
const GIVEN: Color32 = Color32::from_rgb(110, 170, 255);
/// The lines of the net between them.
const NET: Color32 = Color32::from_rgb(255, 170, 60);
/// The working's new point.
const ANSWER: Color32 = Color32::from_rgb(120, 230, 120);
/// The student's own new point.
const STUDENT: Color32 = crate::practice::STUDENT;

/// A practice question's points in the view.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PracticeScene {
    /// The given points, named ("P0" … or by row and column).
    pub points: Vec<(String, DVec3)>,
    /// The net's edges between them.
    pub edges: Vec<[DVec3; 2]>,
    /// The new point the working gives.
    pub answer: DVec3,
    /// The student's new point, after the working is shown.
    pub student: Option<DVec3>,
    /// The new point is not drawn.
    pub hidden: bool,
}

impl PracticeScene {
    /// Four points in order along a line of the net.
    pub fn line(points: &[DVec3; 4], answer: DVec3) -> Self {
        Self {
            points: points
                .iter()
                .enumerate()
                .map(|(i, p)| (format!("P{i}"), *p))
                .collect(),
            edges: points.windows(2).map(|w| [w[0], w[1]]).collect(),
            answer,
            student: None,
            hidden: true,
        }
    }

    /// The 4×4 net around a face, row by row.
    pub fn net(grid: &[[DVec3; 4]; 4], answer: DVec3) -> Self {
        let mut edges = Vec::new();
        for (i, row) in grid.iter().enumerate() {
            for (j, p) in row.iter().enumerate() {
                if let Some(right) = row.get(j + 1) {
                    edges.push([*p, *right]);
                }
                if let Some(below) = grid.get(i + 1).and_then(|r| r.get(j)) {
                    edges.push([*p, *below]);
                }
            }
        }
        // Only the face's own corners are named, to keep the view readable.
        let points = grid
            .iter()
            .enumerate()
            .flat_map(|(i, row)| {
                row.iter().enumerate().map(move |(j, p)| {
                    let corner = (1..=2).contains(&i) && (1..=2).contains(&j);
                    let name = if corner {
                        format!("row {i}, col {j}")
                    } else {
                        String::new()
                    };
                    (name, *p)
                })
            })
            .collect();
        Self {
            points,
            edges,
            answer,
            student: None,
            hidden: true,
        }
    }

    /// The scene the view draws in place of the mesh.
    pub fn scene(&self) -> Scene {
        let f = |p: DVec3| p.as_vec3();
        let mut scene = Scene::default();
        let mut net = LineSet::new(
            self.edges.iter().map(|[a, b]| [f(*a), f(*b)]).collect(),
            NET,
            2.0,
        );
        // The camera frames the question's points.
        net.framing = Framing::Include;
        scene.lines.push(net);
        let given: Vec<Vec3> = self.points.iter().map(|(_, p)| f(*p)).collect();
        scene.points.push(PointSet::new(given, GIVEN, 6.0).on_top());
        for (name, p) in &self.points {
            if !name.is_empty() {
                scene.labels.push(Label {
                    position: f(*p),
                    text: name.clone(),
                    color: GIVEN,
                });
            }
        }
        if !self.hidden {
            scene
                .points
                .push(PointSet::new(vec![f(self.answer)], ANSWER, 7.0).on_top());
            scene.labels.push(Label {
                position: f(self.answer),
                text: "new point".to_owned(),
                color: ANSWER,
            });
        }
        if let Some(p) = self.student.filter(|p| p.is_finite()) {
            scene
                .points
                .push(PointSet::new(vec![f(p)], STUDENT, 5.0).on_top());
            scene.labels.push(Label {
                position: f(p),
                text: "your point".to_owned(),
                color: STUDENT,
            });
        }
        scene
    }
}

/// A weights question's view: the exam rule's surface (view A) and, once
/// the working is shown, the student's rule's (view B).
#[derive(Clone, Debug, PartialEq)]
pub struct PracticeRules {
    pub valence: usize,
    /// The weights are hidden in the stencil editor.
    pub hidden: bool,
    /// The parameters with the student's weights at `valence`.
    pub student: Option<gfxlab_core::subdivision::Params>,
}

impl PracticeRules {
    pub fn new(valence: usize) -> Self {
        Self {
            valence,
            hidden: true,
            student: None,
        }
    }

    /// Shows the student's weights (`None`: no answer, or the working is
    /// hidden again) as `current` with their rule at the valence asked.
    /// An answer of the wrong length shows nothing beside the exam's: the
    /// grader has said what is wrong with it.
    pub fn show_student(
        &mut self,
        current: &gfxlab_core::subdivision::Params,
        weights: Option<&[f64]>,
    ) {
        use gfxlab_core::subdivision::practice::rule_from_weights;
        self.student = weights
            .and_then(|w| rule_from_weights(self.valence, w).ok())
            .map(|rule| {
                let mut params = current.clone();
                params.rules.entries.insert(self.valence, rule);
                params
            });
    }
}
