//! The state of each topic as plain data: what the app saves between runs,
//! what a screenshot renders and what a link reproduces. The topics, the
//! shell and the command line all build on it; nothing here draws.

pub mod ray;
pub mod sphere;
pub mod subdivision;
pub mod viewer;

use crate::theme::ThemeChoice;

/// Everything saved between runs (window size is saved by eframe itself).
#[derive(Clone, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct AppState {
    pub theme: ThemeChoice,
    /// Id of the topic that was open.
    pub topic: String,
    pub viewer: viewer::ViewerState,
    pub ray: ray::RayState,
    pub sphere: sphere::SphereState,
    pub subdivision: subdivision::SubdivisionState,
}
