//! What the subdivision topic saves, a link holds and a figure renders.

use gfxlab_core::subdivision::{Params, Preset, RuleSet, Scheme};

use crate::meshes::MeshSource;
use crate::viewport::OrbitCamera;

/// What the stencil editor's right-hand column shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum DetailsTab {
    /// Sum, buttons, weights and effective weights.
    Weights,
    /// The local subdivision matrix's spectrum and Reif's conditions.
    Spectrum,
    /// The tuner: weights found against a spectral target.
    Tune,
}

/// The mesh shown when nothing else was chosen.
pub const DEFAULT_ASSET: &str = "cube";
/// Highest level the slider offers.
pub const MAX_LEVEL: u32 = 6;

/// How the surface is shaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum View {
    /// Plain lighting.
    Lit,
    /// Reflection lines: kinks show tangent breaks, width jumps curvature breaks.
    Zebra,
    /// Curvature estimate as colour.
    Curvature,
    /// Normals as colour.
    Normals,
}

impl View {
    pub const ALL: [View; 4] = [View::Lit, View::Zebra, View::Curvature, View::Normals];

    pub fn id(self) -> &'static str {
        match self {
            View::Lit => "lit",
            View::Zebra => "zebra",
            View::Curvature => "curvature",
            View::Normals => "normals",
        }
    }

    pub fn title(self) -> &'static str {
        match self {
            View::Lit => "Shaded",
            View::Zebra => "Zebra (reflection lines)",
            View::Curvature => "Curvature",
            View::Normals => "Normals",
        }
    }

    pub fn short_title(self) -> &'static str {
        match self {
            View::Lit => "Shaded",
            View::Zebra => "Zebra",
            View::Curvature => "Curvature",
            View::Normals => "Normals",
        }
    }
}

/// Which of a valence's two stencils is edited.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Part {
    /// The vertex straight on beyond p (edge points, and the −9/256 terms).
    Straight,
    /// The vertex diagonally beyond p (the 1/256 term of face points).
    Diagonal,
}

impl Part {
    pub const ALL: [Part; 2] = [Part::Straight, Part::Diagonal];

    /// The id used on the command line (`--stencil-part`).
    pub fn id(self) -> &'static str {
        match self {
            Part::Straight => "straight",
            Part::Diagonal => "diagonal",
        }
    }
}

/// What the sweep varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum SweepChoice {
    /// Kobbelt's ω.
    Omega,
    /// The exam preset's share on the far neighbours.
    ExamFar,
    /// The 4-point tension.
    Tension,
    /// The weight last selected in the ring diagram.
    Selected,
}

impl SweepChoice {
    pub const ALL: [SweepChoice; 4] = [
        SweepChoice::Omega,
        SweepChoice::ExamFar,
        SweepChoice::Tension,
        SweepChoice::Selected,
    ];

    pub fn title(self) -> &'static str {
        match self {
            SweepChoice::Omega => "Kobbelt's \u{3c9}",
            SweepChoice::ExamFar => "exam far share t",
            SweepChoice::Tension => "tension w",
            SweepChoice::Selected => "selected weight",
        }
    }
}

/// What the right-hand view of an A/B comparison shows.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Compare {
    /// Catmull–Clark on the same mesh and level.
    CatmullClark,
    /// The interpolating scheme under another preset.
    Preset(Preset),
}

impl Compare {
    /// The comparisons offered: Catmull–Clark and each preset (Kobbelt's at ω = 1).
    pub const ALL: [Compare; 5] = [
        Compare::CatmullClark,
        Compare::Preset(Preset::Exam),
        Compare::Preset(Preset::Kobbelt { omega: 1.0 }),
        Compare::Preset(Preset::Opposite),
        Compare::Preset(Preset::LiMaBao),
    ];

    /// The id used on the command line (`--compare`): `catmull-clark` or the preset's id.
    pub fn id(self) -> &'static str {
        match self {
            Compare::CatmullClark => "catmull-clark",
            Compare::Preset(p) => p.id(),
        }
    }

    pub fn title(self) -> String {
        match self {
            Compare::CatmullClark => "Catmull–Clark".to_owned(),
            Compare::Preset(p) => format!("Interpolating, {}", p.title()),
        }
    }

    pub fn params(self, current: &Params) -> Params {
        match self {
            Compare::CatmullClark => Params {
                scheme: Scheme::CatmullClark,
                ..current.clone()
            },
            Compare::Preset(p) => Params {
                scheme: Scheme::Interpolating,
                tension: current.tension,
                rules: RuleSet::preset(p),
            },
        }
    }
}

/// What the topic saves between runs.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
#[allow(clippy::struct_excessive_bools)] // independent view toggles, saved as they are
pub struct SubdivisionState {
    pub source: MeshSource,
    pub level: u32,
    pub params: SavedParams,
    pub view: View,
    /// Zebra stripes across the half circle.
    pub stripes: f32,
    pub wireframe: bool,
    pub control_net: bool,
    pub mark_extraordinary: bool,
    pub compare: Option<Compare>,
    /// The stencil editor is open.
    pub editor_open: bool,
    /// The valence whose stencil the editor shows.
    pub editor_valence: usize,
    pub editor_part: Part,
    pub details_tab: DetailsTab,
    /// What the spectrum panel's sweep varies.
    pub sweep: SweepChoice,
    /// Edits apply to mirror-image weights too.
    pub mirror: bool,
    pub camera: Option<OrbitCamera>,
    /// Start a tune towards this target when the topic is next shown
    /// (`gfxlab screenshot --tune`, or a link made with `gfxlab state
    /// --tune`); taken when the tune starts, so never saved after it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tune_on_open: Option<gfxlab_core::subdivision::analysis::tune::Target>,
}

/// The scheme parameters in saved form.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SavedParams {
    pub scheme: Scheme,
    pub tension: f64,
    pub rules: RuleSet,
}

impl Default for SavedParams {
    fn default() -> Self {
        let p = Params::default();
        Self {
            scheme: p.scheme,
            tension: p.tension,
            rules: p.rules,
        }
    }
}

impl SavedParams {
    pub fn to_params(&self) -> Params {
        Params {
            scheme: self.scheme,
            tension: self.tension,
            rules: self.rules.clone(),
        }
    }
}

impl Default for SubdivisionState {
    fn default() -> Self {
        Self {
            source: MeshSource::Asset(DEFAULT_ASSET.to_owned()),
            level: 3,
            params: SavedParams::default(),
            view: View::Lit,
            stripes: 20.0,
            wireframe: true,
            control_net: true,
            mark_extraordinary: true,
            compare: None,
            editor_open: false,
            editor_valence: 3,
            editor_part: Part::Straight,
            details_tab: DetailsTab::Weights,
            sweep: SweepChoice::Tension,
            mirror: true,
            camera: None,
            tune_on_open: None,
        }
    }
}

impl SubdivisionState {
    /// Refuse what the topic's controls refuse: parameters
    /// [`Params::validate`] refuses, a level above [`MAX_LEVEL`], an editor
    /// valence outside 3 and 5 … 16, stripes outside 4 … 40, a source that
    /// cannot open, a camera that is not a number.
    pub fn validate(&self) -> Result<(), String> {
        super::check_source(&self.source)?;
        self.params
            .to_params()
            .validate()
            .map_err(|e| e.to_string())?;
        if self.level > MAX_LEVEL {
            return Err(format!(
                "the topic shows levels 0 to {MAX_LEVEL}, not {}",
                self.level
            ));
        }
        if !(3..=16).contains(&self.editor_valence) || self.editor_valence == 4 {
            return Err(format!(
                "the stencil editor shows valences 3 and 5 to 16, not {}",
                self.editor_valence
            ));
        }
        if !(4.0..=40.0).contains(&self.stripes) {
            return Err(format!(
                "the zebra view has 4 to 40 stripes, not {}",
                self.stripes
            ));
        }
        super::check_camera(self.camera.as_ref())
    }
}
