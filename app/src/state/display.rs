//! How the window is laid out for the room it is shown in: projector mode
//! (the whole UI scaled up, high contrast) and which side panels are shown.
//! Saved between runs, never part of a link.

/// How much projector mode scales the UI.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ProjectorScale {
    #[default]
    OneAndHalf,
    Double,
}

impl ProjectorScale {
    pub const ALL: [ProjectorScale; 2] = [ProjectorScale::OneAndHalf, ProjectorScale::Double];

    pub fn factor(self) -> f32 {
        match self {
            Self::OneAndHalf => 1.5,
            Self::Double => 2.0,
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Self::OneAndHalf => "1.5\u{d7}",
            Self::Double => "2\u{d7}",
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DisplayState {
    /// Projector mode (F5): the UI scaled by `scale`, high contrast.
    pub projector: bool,
    pub scale: ProjectorScale,
    /// The topic list on the left is shown.
    pub topic_list: bool,
    /// The topic's controls on the right are shown.
    pub controls: bool,
}

impl Default for DisplayState {
    fn default() -> Self {
        Self {
            projector: false,
            scale: ProjectorScale::default(),
            topic_list: true,
            controls: true,
        }
    }
}

impl DisplayState {
    /// The zoom the UI is drawn at.
    pub fn zoom(&self) -> f32 {
        if self.projector {
            self.scale.factor()
        } else {
            1.0
        }
    }
}
