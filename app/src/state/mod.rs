//! The state of each topic as plain data: what the app saves between runs,
//! what a screenshot renders and what a link reproduces. The topics, the
//! shell and the command line all build on it; nothing here draws.

pub mod display;
pub mod link;
pub mod practice;
pub mod ray;
pub mod sphere;
pub mod subdivision;
pub mod viewer;
pub mod walkthrough;

use crate::meshes::MeshSource;
use crate::theme::ThemeChoice;
use crate::viewport::OrbitCamera;

/// Everything saved between runs (window size is saved by eframe itself).
#[derive(Clone, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AppState {
    pub theme: ThemeChoice,
    /// Id of the topic that was open.
    pub topic: String,
    pub viewer: viewer::ViewerState,
    pub ray: ray::RayState,
    pub sphere: sphere::SphereState,
    pub subdivision: subdivision::SubdivisionState,
    /// Practice mode's scores and questions (never part of a link).
    pub practice: practice::PracticeState,
    /// The walkthrough and step on screen (never part of a link).
    pub walkthrough: walkthrough::WalkthroughState,
    /// Projector mode and the side panels shown (never part of a link).
    pub display: display::DisplayState,
}

impl AppState {
    /// Refuse what typing would refuse, in every topic's state: the check a
    /// link passes before it opens. The defaults pass.
    pub fn validate(&self) -> Result<(), String> {
        self.viewer.validate()?;
        self.ray.validate()?;
        self.sphere.validate()?;
        self.subdivision.validate()?;
        self.practice.validate()?;
        self.walkthrough.validate()
    }

    /// The saved camera of `topic`'s view, to set (figures from the command line).
    pub fn camera_mut(&mut self, topic: &str) -> Option<&mut Option<OrbitCamera>> {
        match topic {
            "viewer" => Some(&mut self.viewer.camera),
            "ray" => Some(&mut self.ray.camera),
            "sphere" => Some(&mut self.sphere.camera),
            "subdivision" => Some(&mut self.subdivision.camera),
            _ => None,
        }
    }
}

/// A saved camera that is a number everywhere, or why not.
pub(crate) fn check_camera(camera: Option<&OrbitCamera>) -> Result<(), String> {
    match camera {
        Some(c)
            if !(c.target.is_finite()
                && c.yaw.is_finite()
                && c.pitch.is_finite()
                && c.distance.is_finite()
                && c.distance > 0.0
                && c.fov_y.is_finite()
                && c.fov_y > 0.0) =>
        {
            Err("the camera has a value that is not a positive, finite number".to_owned())
        }
        _ => Ok(()),
    }
}

/// A mesh source that a link or a saved state can name, or why not.
pub(crate) fn check_source(source: &MeshSource) -> Result<(), String> {
    match source {
        MeshSource::Asset(id) if gfxlab_core::assets::asset(id).is_none() => Err(format!(
            "there is no built-in mesh called \u{201c}{id}\u{201d}"
        )),
        MeshSource::Dropped(name) => Err(format!(
            "{name} was dropped without a path and cannot be reopened"
        )),
        _ => Ok(()),
    }
}
