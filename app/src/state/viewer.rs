//! What the mesh viewer saves, a link holds and a figure renders.

use crate::meshes::MeshSource;
use crate::viewport::{OrbitCamera, Shading};

/// The asset shown when nothing else was opened.
pub const DEFAULT_ASSET: &str = "torus";

/// Display options; saved between runs.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
#[expect(
    clippy::struct_excessive_bools,
    reason = "independent on/off overlays, each behind its own checkbox"
)]
pub struct ViewerOptions {
    pub shading: Shading,
    pub wireframe: bool,
    pub vertex_points: bool,
    pub face_normals: bool,
    pub ground_grid: bool,
}

impl Default for ViewerOptions {
    fn default() -> Self {
        Self {
            shading: Shading::Smooth,
            wireframe: true,
            vertex_points: false,
            face_normals: false,
            ground_grid: true,
        }
    }
}

/// What the viewer saves between runs.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ViewerState {
    pub source: MeshSource,
    pub options: ViewerOptions,
    pub camera: Option<OrbitCamera>,
}

impl Default for ViewerState {
    fn default() -> Self {
        Self {
            source: MeshSource::Asset(DEFAULT_ASSET.to_owned()),
            options: ViewerOptions::default(),
            camera: None,
        }
    }
}

impl ViewerState {
    /// Refuse a source that cannot open and a camera that is not a number.
    pub fn validate(&self) -> Result<(), String> {
        super::check_source(&self.source)?;
        super::check_camera(self.camera.as_ref())
    }
}
