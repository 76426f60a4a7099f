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

/// Projector mode's high contrast (`on`), or the plain look: text in pure
/// white on dark (black on light), stronger outlines and separators, and
/// the selection filled brighter, so the back row can read it.
pub fn set_high_contrast(ctx: &egui::Context, theme: ThemeChoice, on: bool) {
    let egui_theme = theme.egui_theme();
    let mut visuals = match theme {
        ThemeChoice::Dark => egui::Visuals::dark(),
        ThemeChoice::Light => egui::Visuals::light(),
    };
    if on {
        let (text, line) = match theme {
            ThemeChoice::Dark => (Color32::WHITE, Color32::from_gray(200)),
            ThemeChoice::Light => (Color32::BLACK, Color32::from_gray(40)),
        };
        visuals.override_text_color = Some(text);
        visuals.widgets.noninteractive.bg_stroke = egui::Stroke::new(1.5, line);
        for widget in [
            &mut visuals.widgets.inactive,
            &mut visuals.widgets.hovered,
            &mut visuals.widgets.active,
            &mut visuals.widgets.open,
        ] {
            widget.fg_stroke = egui::Stroke::new(widget.fg_stroke.width.max(1.5), text);
            widget.bg_stroke = egui::Stroke::new(widget.bg_stroke.width.max(1.5), line);
        }
        visuals.selection.stroke = egui::Stroke::new(2.0, text);
    }
    ctx.set_visuals_of(egui_theme, visuals);
}
