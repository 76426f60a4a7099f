//! What the sphere-tessellation topic saves, a link holds and a figure renders.

use gfxlab_core::tessellation::{Base, Fit, Method, SphereSpec, plan};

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
#[serde(default, deny_unknown_fields)]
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

impl SphereState {
    /// Refuse a budget the planner refuses (too small, above the cap), a
    /// step-through level beyond the planned one, a camera that is not a number.
    pub fn validate(&self) -> Result<(), String> {
        let planned = plan(self.method, self.budget, self.fit).map_err(|e| e.to_string())?;
        if let (Some(shown), SphereSpec::Split { level, .. }) = (self.shown_level, planned)
            && shown > level
        {
            return Err(format!(
                "the step-through shows levels 0 to {level} for this budget, not {shown}"
            ));
        }
        super::check_camera(self.camera.as_ref())
    }
}
