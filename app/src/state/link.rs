//! A scene as the text of a link: `v1/<topic>/<payload>`, the fragment of
//! `index.html#v1/ray/…`. The payload is the topic's state, the theme and
//! whether to frame the view, as JSON in URL-safe base64. The same text
//! opens in the browser, in `gfxlab --state`, renders with
//! `gfxlab screenshot --state` and is printed by `gfxlab state`: a link and
//! a figure are one thing.
//!
//! Reading a link refuses what typing would refuse (a zero direction, a
//! negative radius, a budget above the cap), keys it does not know, and
//! links from a newer format, each with a message that says which.

use base64::Engine as _;
use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use serde_json::{Map, Value};

use super::AppState;
use crate::theme::ThemeChoice;

/// The format this gfxlab writes and reads.
pub const VERSION: u32 = 1;
/// Longest link text read (a link, or a file holding one).
pub const MAX_LINK_BYTES: usize = 256 * 1024;

/// Why a text is not a link this gfxlab can open.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LinkError {
    #[error("the link is empty")]
    Empty,
    #[error("the link is {bytes} bytes long; links are at most {MAX_LINK_BYTES}")]
    TooLong { bytes: usize },
    #[error("this is not a gfxlab link (it should start with v{VERSION}/ and a topic)")]
    NotALink,
    #[error(
        "this link was made by a newer gfxlab (format v{found}); this one reads format v{VERSION}"
    )]
    FutureVersion { found: u64 },
    #[error("there is no topic called \u{201c}{0}\u{201d} (topics: {1})")]
    UnknownTopic(String, String),
    #[error("the link is cut short or damaged ({0})")]
    Damaged(String),
    #[error("the link has a key gfxlab does not know: \u{201c}{0}\u{201d}")]
    UnknownKey(String),
    #[error("the link has a value gfxlab refuses: {0}")]
    Refused(String),
}

/// A scene read from or written to a link: the state of one topic (the
/// others keep what they had), the theme, and whether to frame the view
/// when it opens (keeping the camera's angles).
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// The topic the link opens; `state.topic` names it too.
    pub state: AppState,
    /// Frame the scene on opening, keeping the camera's yaw and pitch.
    pub frame: bool,
}

/// The keys of a payload besides the topic's own.
const THEME: &str = "theme";
const FRAME: &str = "frame";

impl Link {
    /// The link to the topic on screen in `state`.
    pub fn of(state: AppState) -> Self {
        Self {
            state,
            frame: false,
        }
    }

    /// The text after `#`: `v1/<topic>/<payload>`.
    pub fn fragment(&self) -> String {
        let topic = self.state.topic.as_str();
        let mut payload = Map::new();
        payload.insert(THEME.to_owned(), Value::from(self.state.theme.id()));
        if self.frame {
            payload.insert(FRAME.to_owned(), Value::Bool(true));
        }
        payload.insert(topic.to_owned(), topic_value(&self.state, topic));
        let json = Value::Object(payload).to_string();
        format!("v{VERSION}/{topic}/{}", URL_SAFE_NO_PAD.encode(json))
    }

    /// Read a link: a fragment, `#` and a fragment, or a whole address
    /// ending in one. The topics not in the link get their defaults (see
    /// [`Link::apply_to`] to keep what they had instead).
    pub fn parse(text: &str) -> Result<Self, LinkError> {
        if text.len() > MAX_LINK_BYTES {
            return Err(LinkError::TooLong { bytes: text.len() });
        }
        let text = text.trim();
        let fragment = text.split_once('#').map_or(text, |(_, after)| after).trim();
        if fragment.is_empty() {
            return Err(LinkError::Empty);
        }
        let mut parts = fragment.splitn(3, '/');
        let version = parts.next().unwrap_or_default();
        let number: u64 = version
            .strip_prefix('v')
            .and_then(|n| n.parse().ok())
            .ok_or(LinkError::NotALink)?;
        if number > u64::from(VERSION) {
            return Err(LinkError::FutureVersion { found: number });
        }
        if number != u64::from(VERSION) {
            return Err(LinkError::NotALink);
        }
        let (Some(topic), Some(payload)) = (parts.next(), parts.next()) else {
            return Err(LinkError::Damaged(
                "no topic and scene after the version".to_owned(),
            ));
        };
        let topics = topic_ids();
        if !topics.iter().any(|t| t == topic) {
            return Err(LinkError::UnknownTopic(topic.to_owned(), topics.join(", ")));
        }
        let bytes = URL_SAFE_NO_PAD
            .decode(payload.trim_end_matches('='))
            .map_err(|e| LinkError::Damaged(e.to_string()))?;
        let Value::Object(mut payload) =
            serde_json::from_slice(&bytes).map_err(|e| LinkError::Damaged(e.to_string()))?
        else {
            return Err(LinkError::Damaged(
                "the scene is not a set of keys".to_owned(),
            ));
        };
        if let Some(key) = payload
            .keys()
            .find(|key| ![THEME, FRAME, topic].contains(&key.as_str()))
        {
            return Err(LinkError::UnknownKey(key.clone()));
        }
        let frame = match payload.remove(FRAME) {
            None => false,
            Some(Value::Bool(frame)) => frame,
            Some(other) => {
                return Err(LinkError::Refused(format!(
                    "frame must be true or false, not {other}"
                )));
            }
        };
        let theme = match payload.remove(THEME) {
            None => ThemeChoice::default(),
            Some(value) => {
                let id = value.as_str().unwrap_or_default();
                ThemeChoice::ALL
                    .into_iter()
                    .find(|theme| theme.id() == id)
                    .ok_or_else(|| {
                        LinkError::Refused(format!("the theme is dark or light, not {value}"))
                    })?
            }
        };
        let mut state = Map::new();
        state.insert("topic".to_owned(), Value::from(topic));
        if let Some(value) = payload.remove(topic) {
            state.insert(topic.to_owned(), value);
        }
        let mut state: AppState = serde_json::from_value(Value::Object(state))
            .map_err(|e| LinkError::Refused(e.to_string()))?;
        state.theme = theme;
        state.validate().map_err(LinkError::Refused)?;
        Ok(Self { state, frame })
    }

    /// `base` with this link's topic, theme and that topic's state: what
    /// opening the link in a running app (or over saved settings) shows,
    /// the other topics keeping their own.
    pub fn apply_to(&self, base: &AppState) -> AppState {
        let topic = self.state.topic.as_str();
        let mut merged = state_map(base);
        merged.insert(topic.to_owned(), topic_value(&self.state, topic));
        let mut state: AppState = serde_json::from_value(Value::Object(merged))
            .expect("a state serialised by gfxlab reads back");
        state.topic.clone_from(&self.state.topic);
        state.theme = self.state.theme;
        state
    }
}

/// The topics a link can name, in alphabetical order: the keys of
/// [`AppState`] that hold a topic's state (all but the shell's `theme` and
/// `topic`, practice mode's scores, the walkthrough's place and the
/// window's layout).
pub fn topic_ids() -> Vec<String> {
    state_map(&AppState::default())
        .into_iter()
        .map(|(key, _)| key)
        .filter(|key| {
            !["theme", "topic", "practice", "walkthrough", "display"].contains(&key.as_str())
        })
        .collect()
}

/// `state` as a JSON map of its fields.
fn state_map(state: &AppState) -> Map<String, Value> {
    serde_json::to_value(state)
        .expect("every field of AppState serialises to JSON")
        .as_object()
        .cloned()
        .expect("a struct serialises as a JSON map of its fields")
}

/// `state`'s part for `topic` as JSON.
fn topic_value(state: &AppState, topic: &str) -> Value {
    state_map(state).remove(topic).unwrap_or(Value::Null)
}

#[cfg(test)]
mod tests {
    use gfxlab_core::ray_sphere::Preset as RayPreset;
    use gfxlab_core::subdivision::{Preset, RuleSet};
    use gfxlab_core::tessellation::{Base, Fit, Method};

    use super::*;
    use crate::meshes::MeshSource;
    use crate::state::subdivision::{Compare, Part, View};
    use crate::viewport::{OrbitCamera, Shading};

    fn camera() -> OrbitCamera {
        OrbitCamera {
            target: glam::Vec3::new(0.25, -0.5, 1.0),
            yaw: 0.7,
            pitch: -0.2,
            distance: 4.5,
            ..OrbitCamera::default()
        }
    }

    /// A state unlike the defaults in every topic, on `topic`.
    fn scene(topic: &str) -> AppState {
        let mut state = AppState {
            theme: ThemeChoice::Light,
            topic: topic.to_owned(),
            ..AppState::default()
        };
        state.viewer.source = MeshSource::Asset("grid".to_owned());
        state.viewer.options.shading = Shading::Flat;
        state.viewer.options.face_normals = true;
        state.viewer.camera = Some(camera());
        state.ray.query = RayPreset::InsideHit.query();
        state.ray.query.direction = glam::DVec3::new(0.1, 0.2, 1.0);
        state.ray.far_distance_radii = 12_345.0;
        state.ray.camera = Some(camera());
        state.sphere.method = Method::Geodesic(Base::Octahedron);
        state.sphere.budget = 5000;
        state.sphere.fit = Fit::Nearest;
        state.sphere.camera = Some(camera());
        let mut rules = RuleSet::preset(Preset::Kobbelt { omega: 0.7 });
        let mut rule = rules.rule(5);
        rule.straight.q[2] += 0.125;
        rules.entries.insert(5, rule);
        state.subdivision.source = MeshSource::Asset("patch_v5".to_owned());
        state.subdivision.level = 4;
        state.subdivision.params.rules = rules;
        state.subdivision.params.tension = 0.05;
        state.subdivision.view = View::Zebra;
        state.subdivision.compare = Some(Compare::CatmullClark);
        state.subdivision.editor_open = true;
        state.subdivision.editor_valence = 5;
        state.subdivision.editor_part = Part::Diagonal;
        state.subdivision.camera = Some(camera());
        state
    }

    #[test]
    fn every_topic_comes_back_from_its_link() {
        assert_eq!(topic_ids(), ["ray", "sphere", "subdivision", "viewer"]);
        for topic in topic_ids() {
            let state = scene(&topic);
            let fragment = Link::of(state.clone()).fragment();
            assert!(fragment.starts_with(&format!("v1/{topic}/")), "{fragment}");
            let read = Link::parse(&fragment).expect("a link gfxlab wrote reads back");
            assert!(!read.frame);
            assert_eq!(read.state.topic, topic);
            assert_eq!(read.state.theme, ThemeChoice::Light);
            // The link's topic is the state's; the others are the defaults.
            let mut expected = AppState {
                theme: ThemeChoice::Light,
                topic: topic.clone(),
                ..AppState::default()
            };
            expected = Link::of(state.clone()).apply_to(&expected);
            assert_eq!(read.state, expected, "{topic}");
            // Text around the fragment: a whole link, a `#`, spaces, a newline.
            for text in [
                format!("https://example.org/gfxlab/index.html#{fragment}"),
                format!("#{fragment}"),
                format!("  {fragment}\n"),
            ] {
                assert_eq!(Link::parse(&text).expect("the same link").state, read.state);
            }
        }
    }

    #[test]
    fn applying_a_link_keeps_the_other_topics() {
        let base = scene("viewer");
        let mut ray = AppState {
            topic: "ray".to_owned(),
            ..AppState::default()
        };
        ray.ray.query = RayPreset::Miss.query();
        let link = Link::parse(&Link::of(ray).fragment()).expect("reads");
        let opened = link.apply_to(&base);
        assert_eq!(opened.topic, "ray");
        assert_eq!(opened.ray.query, RayPreset::Miss.query());
        assert_eq!(opened.viewer, base.viewer);
        assert_eq!(opened.subdivision, base.subdivision);
        assert_eq!(opened.sphere, base.sphere);
    }

    #[test]
    fn the_frame_flag_round_trips() {
        let link = Link {
            state: scene("sphere"),
            frame: true,
        };
        assert!(Link::parse(&link.fragment()).expect("reads").frame);
    }

    /// A link whose payload is this JSON.
    fn with_payload(topic: &str, json: &str) -> String {
        format!("v1/{topic}/{}", URL_SAFE_NO_PAD.encode(json))
    }

    #[test]
    fn malformed_links_say_what_is_wrong() {
        let good = Link::of(scene("ray")).fragment();
        assert_eq!(Link::parse(""), Err(LinkError::Empty));
        assert_eq!(Link::parse("https://example.org/#"), Err(LinkError::Empty));
        assert_eq!(Link::parse("hello"), Err(LinkError::NotALink));
        assert_eq!(Link::parse("v0/ray/e30"), Err(LinkError::NotALink));
        assert_eq!(
            Link::parse("v2/ray/anything"),
            Err(LinkError::FutureVersion { found: 2 })
        );
        assert!(matches!(
            Link::parse("v1/teapot/e30"),
            Err(LinkError::UnknownTopic(t, _)) if t == "teapot"
        ));
        assert!(matches!(Link::parse("v1/ray"), Err(LinkError::Damaged(_))));
        // Cut short anywhere in the payload.
        let start = "v1/ray/".len();
        for end in [start + 1, start + 10, good.len() / 2, good.len() - 3] {
            let cut = good.get(..end).expect("ASCII");
            assert!(
                matches!(
                    Link::parse(cut),
                    Err(LinkError::Damaged(_) | LinkError::Refused(_))
                ),
                "{cut}: {:?}",
                Link::parse(cut)
            );
        }
        assert!(matches!(
            Link::parse("v1/ray/!!!"),
            Err(LinkError::Damaged(_))
        ));
        assert!(matches!(
            Link::parse(&with_payload("ray", "[1, 2]")),
            Err(LinkError::Damaged(_))
        ));
        let long = "v1/ray/".to_owned() + &"A".repeat(MAX_LINK_BYTES);
        assert!(matches!(Link::parse(&long), Err(LinkError::TooLong { .. })));
    }

    #[test]
    fn unknown_keys_are_refused_at_every_level() {
        assert_eq!(
            Link::parse(&with_payload("ray", r#"{"ray": {}, "colour": 3}"#)),
            Err(LinkError::UnknownKey("colour".to_owned()))
        );
        // Another topic's state in a ray link.
        assert_eq!(
            Link::parse(&with_payload("ray", r#"{"sphere": {}}"#)),
            Err(LinkError::UnknownKey("sphere".to_owned()))
        );
        for json in [
            r#"{"ray": {"speed": 1}}"#,
            r#"{"ray": {"camera": {"target": [0, 0, 0], "yaw": 0, "pitch": 0, "distance": 3, "fov_y": 1, "roll": 0}}}"#,
        ] {
            assert!(
                matches!(Link::parse(&with_payload("ray", json)), Err(LinkError::Refused(m)) if m.contains("unknown field")),
                "{json}"
            );
        }
        // An empty scene is the topic's defaults.
        let empty = Link::parse(&with_payload("ray", "{}")).expect("defaults");
        assert_eq!(empty.state.ray, AppState::default().ray);
    }

    #[test]
    fn values_refused_when_typed_are_refused_in_a_link() {
        let refused = |topic: &str, change: &dyn Fn(&mut AppState)| {
            let mut state = scene(topic);
            change(&mut state);
            match Link::parse(&Link::of(state).fragment()) {
                Err(LinkError::Refused(message)) => message,
                other => panic!("{topic}: expected a refusal, got {other:?}"),
            }
        };
        let m = refused("ray", &|s| s.ray.query.direction = glam::DVec3::ZERO);
        assert!(m.contains("direction"), "{m}");
        let m = refused("ray", &|s| s.ray.query.radius = -1.0);
        assert!(m.contains("radius"), "{m}");
        let m = refused("ray", &|s| s.ray.far_distance_radii = 0.5);
        assert!(m.contains("radii"), "{m}");
        let m = refused("sphere", &|s| s.sphere.budget = u64::MAX);
        assert!(!m.is_empty());
        let m = refused("sphere", &|s| s.sphere.budget = 3);
        assert!(!m.is_empty());
        let m = refused("subdivision", &|s| s.subdivision.level = 9);
        assert!(m.contains("levels 0 to 6"), "{m}");
        let m = refused("subdivision", &|s| s.subdivision.params.tension = 0.5);
        assert!(!m.is_empty());
        let m = refused("subdivision", &|s| s.subdivision.editor_valence = 4);
        assert!(m.contains("valences"), "{m}");
        let m = refused("viewer", &|s| {
            s.viewer.source = MeshSource::Asset("teapot".to_owned());
        });
        assert!(m.contains("teapot"), "{m}");
        let m = refused("viewer", &|s| {
            s.viewer.camera = Some(OrbitCamera {
                distance: -1.0,
                ..OrbitCamera::default()
            });
        });
        assert!(m.contains("camera"), "{m}");
        // A NaN cannot be written as JSON; it reads back as a refused null.
        let m = refused("ray", &|s| s.ray.query.radius = f64::NAN);
        assert!(!m.is_empty());
        assert!(matches!(
            Link::parse(&with_payload("ray", r#"{"theme": "purple"}"#)),
            Err(LinkError::Refused(m)) if m.contains("dark or light")
        ));
    }

    proptest::proptest! {
        #[test]
        fn random_text_never_panics(text in ".{0,300}") {
            let _ = Link::parse(&text);
        }

        #[test]
        fn damaged_links_never_panic_and_what_opens_is_valid(
            topic in 0usize..4,
            cut in 0usize..2000,
            flips in proptest::collection::vec((0usize..2000, 0u8..=255), 0..4),
        ) {
            let topic = topic_ids().swap_remove(topic);
            let mut bytes = Link::of(scene(&topic)).fragment().into_bytes();
            for (at, byte) in flips {
                let len = bytes.len();
                if let Some(b) = bytes.get_mut(at % len) {
                    *b = byte;
                }
            }
            bytes.truncate(cut.max(1));
            let text = String::from_utf8_lossy(&bytes);
            if let Ok(link) = Link::parse(&text) {
                proptest::prop_assert!(link.state.validate().is_ok());
            }
        }
    }
}
