//! The light and dark looks, shared by the shell (which switches them) and
//! the topics (which colour their scenes by them).

use egui::Color32;

/// Light or dark look, for the UI and the viewport background.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum ThemeChoice {
    #[default]
    Dark,
    Light,
}

impl ThemeChoice {
    /// Both looks, in menu order.
    pub const ALL: [ThemeChoice; 2] = [ThemeChoice::Dark, ThemeChoice::Light];

    /// The id used on the command line (`--theme`).
    pub fn id(self) -> &'static str {
        match self {
            Self::Dark => "dark",
            Self::Light => "light",
        }
    }

    #[must_use]
    pub fn toggled(self) -> Self {
        match self {
            Self::Dark => Self::Light,
            Self::Light => Self::Dark,
        }
    }

    pub fn is_dark(self) -> bool {
        self == Self::Dark
    }

    pub fn egui_theme(self) -> egui::Theme {
        match self {
            Self::Dark => egui::Theme::Dark,
            Self::Light => egui::Theme::Light,
        }
    }

    pub fn viewport_background(self) -> Color32 {
        match self {
            Self::Dark => Color32::from_rgb(30, 32, 38),
            Self::Light => Color32::from_rgb(236, 237, 240),
        }
    }
}
