//! What the sphere-tessellation topic saves, a link holds and a figure renders.

use gfxlab_core::tessellation::{Base, Fit, Method};

use crate::viewport::OrbitCamera;

/// How the triangles are coloured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Coloring {
    Plain,
    /// Triangle area relative to the mean (slivers and big faces stand out).
    Area,
    /// Largest distance of the triangle from the true sphere.
    Deviation,
}

/// The two halves of a 1-to-4 split step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Stage {
    /// New midpoints still on the flat faces.
    Split,
    /// Midpoints pushed onto the sphere.
    Pushed,
}

/// What the topic saves between runs.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct SphereState {
    pub method: Method,
    pub budget: u64,
    pub fit: Fit,
    /// Level shown by the step-through (split methods); `None` = the planned level.
    pub shown_level: Option<u32>,
    pub stage: Stage,
    pub coloring: Coloring,
    pub reference_sphere: bool,
    pub camera: Option<OrbitCamera>,
}

impl Default for SphereState {
    fn default() -> Self {
        Self {
            method: Method::Split(Base::Icosahedron),
            budget: 2000,
            fit: Fit::Under,
            shown_level: None,
            stage: Stage::Pushed,
            coloring: Coloring::Plain,
            reference_sphere: true,
            camera: None,
        }
    }
}
