//! What the ray–sphere topic saves, a link holds and a figure renders.

use gfxlab_core::ray_sphere::{Precision, Preset, RaySphereQuery, Solver};

use crate::viewport::OrbitCamera;

/// Which views fill the central area.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Layout {
    CrossSection,
    ThreeD,
    Both,
}

/// What the topic saves between runs.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RayState {
    pub query: RaySphereQuery,
    pub solver: Solver,
    pub precision: Precision,
    pub layout: Layout,
    /// Distance of the precision explorer's sphere, in radii.
    pub far_distance_radii: f64,
    pub camera: Option<OrbitCamera>,
}

impl Default for RayState {
    fn default() -> Self {
        Self {
            query: Preset::OutsideHit.query(),
            solver: Solver::Stable,
            precision: Precision::F64,
            layout: Layout::Both,
            far_distance_radii: 4100.0,
            camera: None,
        }
    }
}

impl RayState {
    /// Refuse what the topic's fields refuse: the ray and sphere as
    /// [`RaySphereQuery::validate`] checks them, the precision explorer's
    /// distance outside 1 … 10⁶ radii, a camera that is not a number.
    pub fn validate(&self) -> Result<(), String> {
        self.query.validate().map_err(|e| e.to_string())?;
        if !(1.0..=1e6).contains(&self.far_distance_radii) {
            return Err(format!(
                "the precision explorer's sphere is 1 to 1,000,000 radii away, not {}",
                self.far_distance_radii
            ));
        }
        super::check_camera(self.camera.as_ref())
    }
}
