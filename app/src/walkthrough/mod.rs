//! Walkthroughs of the exam's model answer: each part's steps in the
//! answer's order, each setting up its topic's view (the scene, the level,
//! the rules, the view mode, the camera) and naming the control that
//! matters, with the formula and the scene's own numbers substituted.
//!
//! The text lives in `app/walkthroughs/{a,b,c}.toml`, embedded here. A
//! step's `state` is a part of its topic's saved state (the same fields a
//! link carries), laid over the topic's defaults and checked as a link is;
//! a name that does not exist (a field, a preset, a highlight, a working's
//! kind or step) is an error that the tests read every file for.

pub mod highlight;
pub mod player;

use gfxlab_core::practice::{Given, Kind, Question};
use serde::Deserialize;

use crate::state::AppState;
use crate::state::link::Link;
use crate::viewport::OrbitCamera;

/// A part of the exam.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Part {
    /// (a) Ray–sphere intersection.
    #[serde(rename = "a")]
    A,
    /// (b) Tessellating a sphere to a budget.
    #[serde(rename = "b")]
    B,
    /// (c) Quad subdivision and extraordinary vertices.
    #[serde(rename = "c")]
    C,
}

impl Part {
    pub const ALL: [Part; 3] = [Part::A, Part::B, Part::C];

    /// `a`, `b` or `c`, as the command line takes it.
    pub fn id(self) -> &'static str {
        match self {
            Part::A => "a",
            Part::B => "b",
            Part::C => "c",
        }
    }

    pub fn from_id(id: &str) -> Option<Part> {
        Part::ALL.into_iter().find(|p| p.id() == id)
    }

    /// The topic its steps show.
    pub fn topic(self) -> &'static str {
        match self {
            Part::A => "ray",
            Part::B => "sphere",
            Part::C => "subdivision",
        }
    }

    /// The part whose steps show `topic`, if any.
    pub fn of_topic(topic: &str) -> Option<Part> {
        Part::ALL.into_iter().find(|p| p.topic() == topic)
    }

    /// The data file's text.
    fn source(self) -> &'static str {
        match self {
            Part::A => include_str!("../../walkthroughs/a.toml"),
            Part::B => include_str!("../../walkthroughs/b.toml"),
            Part::C => include_str!("../../walkthroughs/c.toml"),
        }
    }

    /// The walkthrough, read once; an error says which file and step.
    ///
    /// # Errors
    /// When its file does not read (the tests read every file, so this is
    /// a mistake in the file, never the user's).
    pub fn walkthrough(self) -> Result<&'static Walkthrough, &'static str> {
        use std::sync::OnceLock;
        static READ: [OnceLock<Result<Walkthrough, String>>; 3] =
            [OnceLock::new(), OnceLock::new(), OnceLock::new()];
        let slot = match self {
            Part::A => &READ[0],
            Part::B => &READ[1],
            Part::C => &READ[2],
        };
        slot.get_or_init(|| Walkthrough::read(self))
            .as_ref()
            .map_err(String::as_str)
    }
}

/// A part's walkthrough: its title and steps.
#[derive(Clone, Debug)]
pub struct Walkthrough {
    pub part: Part,
    pub title: String,
    pub steps: Vec<Step>,
}

/// One step: what it says, and the state of its topic it moves the view to.
#[derive(Clone, Debug)]
pub struct Step {
    pub title: String,
    pub text: String,
    /// A formula written out in the file.
    pub formula: Option<String>,
    /// Steps of the practice working for the scene, with its numbers.
    pub working: Option<Working>,
    /// The control that matters (one of [`highlight::TARGETS`]).
    pub highlight: Option<&'static str>,
    /// The whole app state the step opens (its topic's part from the file,
    /// the rest the defaults).
    pub link: Link,
}

/// Which steps of a practice working a step shows.
#[derive(Clone, Debug)]
pub struct Working {
    pub kind: Kind,
    /// 1-based, as the working numbers them.
    pub steps: Vec<usize>,
    /// A fixed given; without it the given comes from the scene on screen.
    pub given: Option<Given>,
}

/// How many steps a walkthrough has, at least and at most.
pub const STEPS: std::ops::RangeInclusive<usize> = 6..=12;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileText {
    title: String,
    topic: String,
    steps: Vec<StepText>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StepText {
    title: String,
    text: String,
    formula: Option<String>,
    working: Option<WorkingText>,
    highlight: Option<String>,
    /// Ray: one of the presets' ids (the scene).
    preset: Option<String>,
    /// Subdivision: a preset rule set's id.
    rules: Option<String>,
    /// The 3D view's camera angles, degrees.
    yaw: Option<f32>,
    pitch: Option<f32>,
    #[serde(default)]
    state: toml::Table,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WorkingText {
    kind: String,
    steps: Vec<usize>,
    given: Option<toml::Table>,
}

impl Walkthrough {
    fn read(part: Part) -> Result<Walkthrough, String> {
        let file = format!("walkthroughs/{}.toml", part.id());
        let text: FileText =
            toml::from_str(part.source()).map_err(|e| format!("{file}: {}", e.message()))?;
        if text.topic != part.topic() {
            return Err(format!(
                "{file}: its topic is {:?}, but part ({}) is about {:?}",
                text.topic,
                part.id(),
                part.topic()
            ));
        }
        if !STEPS.contains(&text.steps.len()) {
            return Err(format!(
                "{file}: {} steps; a walkthrough has {} to {}",
                text.steps.len(),
                STEPS.start(),
                STEPS.end()
            ));
        }
        let steps = text
            .steps
            .into_iter()
            .enumerate()
            .map(|(i, step)| {
                Step::read(part, step).map_err(|e| format!("{file}, step {}: {e}", i + 1))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Walkthrough {
            part,
            title: text.title,
            steps,
        })
    }
}

impl Step {
    fn read(part: Part, text: StepText) -> Result<Step, String> {
        let topic = part.topic();
        let highlight = text
            .highlight
            .as_deref()
            .map(|h| {
                highlight::TARGETS
                    .iter()
                    .copied()
                    .find(|t| *t == h && t.starts_with(topic))
                    .ok_or_else(|| {
                        format!(
                            "there is no control {h:?} to highlight in the {topic} topic (there are: {})",
                            highlight::TARGETS
                                .iter()
                                .filter(|t| t.starts_with(topic))
                                .copied()
                                .collect::<Vec<_>>()
                                .join(", ")
                        )
                    })
            })
            .transpose()?;
        let link = step_link(part, &text)?;
        let working = text
            .working
            .map(|w| Working::read(part, w, &link.state))
            .transpose()?;
        if text.formula.is_none() && working.is_none() && text.text.trim().is_empty() {
            return Err("the step says nothing".to_owned());
        }
        Ok(Step {
            title: text.title,
            text: text.text.trim().to_owned(),
            formula: text.formula,
            working,
            highlight,
            link,
        })
    }

    /// The formula lines to show for the scene in `state` (the live one,
    /// so the numbers follow the student's changes): the written formula,
    /// then each working step with its numbers. A scene the working cannot
    /// use (a sphere method without levels, say) gives the written formula
    /// only, and a line saying so.
    pub fn formula_lines(&self, state: &AppState) -> Vec<String> {
        let mut lines: Vec<String> = self.formula.iter().cloned().collect();
        lines.extend(self.working_lines(state));
        lines
    }

    /// The working's steps for the scene in `state`, numbers substituted
    /// (none when the step shows no working).
    pub fn working_lines(&self, state: &AppState) -> Vec<String> {
        let mut lines = Vec::new();
        let Some(working) = &self.working else {
            return lines;
        };
        let solved = working
            .given
            .clone()
            .or_else(|| given_from_scene(working.kind, state))
            .ok_or_else(|| "this scene has no such working".to_owned())
            .and_then(|given| {
                Question {
                    id: "walkthrough".to_owned(),
                    given,
                }
                .solve()
                .map_err(|e| e.message)
            });
        match solved {
            Ok(solution) => lines.extend(
                working
                    .steps
                    .iter()
                    .filter_map(|&n| solution.steps.get(n - 1).map(|s| s.text.clone())),
            ),
            Err(why) => lines.push(format!("(The working is not shown: {why}.)")),
        }
        lines
    }
}

impl Working {
    fn read(part: Part, text: WorkingText, state: &AppState) -> Result<Working, String> {
        let kind = Kind::from_id(&text.kind)
            .ok_or_else(|| format!("there is no working of kind {:?}", text.kind))?;
        if kind.topic().id() != part.topic() {
            return Err(format!(
                "the working {:?} belongs to another topic",
                text.kind
            ));
        }
        let given = text
            .given
            .map(|table| {
                let json = serde_json::to_value(table).map_err(|e| e.to_string())?;
                Given::from_json(kind, &json).map_err(|e| format!("working.given: {e}"))
            })
            .transpose()?;
        let working = Working {
            kind,
            steps: text.steps,
            given,
        };
        // Every step named exists for the step's own scene.
        let given = working
            .given
            .clone()
            .or_else(|| given_from_scene(kind, state))
            .ok_or_else(|| format!("the step's scene gives no {:?} question", text.kind))?;
        let solution = Question {
            id: "check".to_owned(),
            given,
        }
        .solve()
        .map_err(|e| e.to_string())?;
        if working.steps.is_empty()
            || working
                .steps
                .iter()
                .any(|&n| n == 0 || n > solution.steps.len())
        {
            return Err(format!(
                "working.steps {:?}: the working of {:?} has steps 1 to {}",
                working.steps,
                text.kind,
                solution.steps.len()
            ));
        }
        Ok(working)
    }
}

/// The question the scene in `state` poses, for the workings that read
/// their given off the scene.
pub fn given_from_scene(kind: Kind, state: &AppState) -> Option<Given> {
    use gfxlab_core::tessellation::{Method, SphereSpec, plan};
    let sphere = &state.sphere;
    match kind {
        Kind::RaySolve => Some(Given::RaySolve(state.ray.query)),
        Kind::SphereLevel => match sphere.method {
            Method::Split(base) => Some(Given::SphereLevel {
                base,
                budget: sphere.budget,
            }),
            _ => None,
        },
        Kind::SphereUv => (sphere.method == Method::Uv).then_some(Given::SphereUv {
            budget: sphere.budget,
        }),
        Kind::SphereCounts => match plan(sphere.method, sphere.budget, sphere.fit).ok()? {
            SphereSpec::Split { base, level } => Some(Given::SphereCounts {
                base,
                level: sphere.shown_level.map_or(level, |shown| shown.min(level)),
            }),
            _ => None,
        },
        Kind::EvWeights => Some(Given::EvWeights {
            valence: state.subdivision.editor_valence,
        }),
        Kind::Spectrum => {
            let valence = state.subdivision.editor_valence;
            let a =
                gfxlab_core::subdivision::analyse(valence, &state.subdivision.params.to_params())
                    .ok()?;
            Some(Given::Spectrum {
                valence,
                eigenvalues: a
                    .spectrum
                    .eigenvalues
                    .iter()
                    .take(5)
                    .map(|e| e.pair())
                    .collect(),
            })
        }
        Kind::EdgePoint | Kind::FacePoint => None,
    }
}

/// The link a step opens: its topic's defaults with the step's state laid
/// over them (and its preset, rules and camera), checked as a link is.
fn step_link(part: Part, text: &StepText) -> Result<Link, String> {
    let topic = part.topic();
    let defaults = AppState {
        topic: topic.to_owned(),
        ..AppState::default()
    };
    let mut whole = serde_json::to_value(&defaults).map_err(|e| e.to_string())?;
    let over = serde_json::to_value(&text.state).map_err(|e| e.to_string())?;
    let slot = whole
        .get_mut(topic)
        .ok_or_else(|| format!("the app has no topic {topic:?}"))?;
    merge(slot, over);
    let mut state: AppState = serde_json::from_value(whole).map_err(|e| format!("state: {e}"))?;
    if let Some(id) = &text.preset {
        if topic != "ray" {
            return Err("preset: only the ray topic has presets".to_owned());
        }
        let preset = gfxlab_core::ray_sphere::Preset::ALL
            .into_iter()
            .find(|p| p.id() == id)
            .ok_or_else(|| format!("preset: there is no ray preset {id:?}"))?;
        state.ray.query = preset.query();
    }
    if let Some(id) = &text.rules {
        if topic != "subdivision" {
            return Err("rules: only the subdivision topic has rule sets".to_owned());
        }
        let preset = gfxlab_core::subdivision::rules::Preset::from_id(id)
            .ok_or_else(|| format!("rules: there is no rule set {id:?}"))?;
        state.subdivision.params.rules = gfxlab_core::subdivision::RuleSet::preset(preset);
    }
    let frame = text.yaw.is_some() || text.pitch.is_some();
    if frame && let Some(camera) = state.camera_mut(topic) {
        let mut angles = OrbitCamera::default();
        if let Some(yaw) = text.yaw {
            angles.yaw = yaw.to_radians();
        }
        if let Some(pitch) = text.pitch {
            angles.pitch = pitch.to_radians();
        }
        *camera = Some(angles);
    }
    state.validate()?;
    Ok(Link { state, frame })
}

/// Lays `over` onto `base`: objects key by key (deeply), anything else
/// replaced.
fn merge(base: &mut serde_json::Value, over: serde_json::Value) {
    match (base, over) {
        (serde_json::Value::Object(base), serde_json::Value::Object(over)) => {
            for (key, value) in over {
                match base.get_mut(&key) {
                    // An enum's variant (`{"Split": …}`) replaces the old one whole.
                    Some(slot) if slot.is_object() && is_struct(&value) => merge(slot, value),
                    _ => {
                        base.insert(key, value);
                    }
                }
            }
        }
        (base, over) => *base = over,
    }
}

/// A table of fields (merged key by key) rather than an enum's one variant.
fn is_struct(value: &serde_json::Value) -> bool {
    value
        .as_object()
        .is_some_and(|map| map.len() != 1 || map.keys().all(|k| k.starts_with(char::is_lowercase)))
}

#[cfg(test)]
mod tests;
