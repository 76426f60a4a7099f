//! Which layout the window gets for the room it has, and the sizes that
//! decide it:
//! - wide: the topic list, the view and the side panels side by side, as on
//!   a desktop;
//! - medium (tablets, small windows): the view beside one side panel of
//!   tabs (topics, controls, practice) that folds away;
//! - compact (phones): the view first, everything else in a sheet of tabs
//!   (the topic's own panels among them: the f(t) plot, the comparison, the
//!   stencil editor) that opens and closes, along the bottom in portrait
//!   and down the right side in landscape; every control at least
//!   [`TAP`] points tall.
//!
//! The layout is chosen each frame from the window's size in points, so
//! turning a device re-lays out the same state.

/// How the shell arranges the window.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    Wide,
    Medium,
    Compact {
        /// Taller than wide: the sheet runs along the bottom.
        portrait: bool,
    },
}

/// The narrowest the view may be beside the wide layout's panels. The
/// wide layout's topic list and controls take 490 points, so with both
/// shown a window under 850 points wide gets the medium layout, and with
/// the practice panel open too (300 more) one under 1,150.
pub const MIN_WIDE_VIEW: f32 = 360.0;

/// Below this width (a phone held upright: 360–430 points) or this height
/// (a phone on its side: 360–430 points) the layout is compact. A tablet's
/// narrowest side is 744 points or more.
pub const COMPACT_WIDTH: f32 = 600.0;
pub const COMPACT_HEIGHT: f32 = 480.0;

/// The least height of a control in the compact layout: the 44 CSS pixels
/// a fingertip needs (a point is a CSS pixel at the page's zoom 1).
pub const TAP: f32 = 44.0;

/// The share of the screen the compact layout's sheet takes when open: in
/// portrait of the height (the view keeps more than half of the screen),
/// in landscape of the width.
pub const SHEET_PORTRAIT: f32 = 0.4;
pub const SHEET_LANDSCAPE: f32 = 0.38;

/// The medium layout's side panel, open.
pub const SIDE_WIDTH: f32 = 340.0;

impl Layout {
    /// The layout of a window of `screen` points whose wide layout would
    /// put `wide_panels` points of side panels beside the view.
    pub fn choose(screen: egui::Vec2, wide_panels: f32) -> Self {
        if screen.x < COMPACT_WIDTH || screen.y < COMPACT_HEIGHT {
            Self::Compact {
                portrait: screen.y >= screen.x,
            }
        } else if screen.x - wide_panels < MIN_WIDE_VIEW {
            Self::Medium
        } else {
            Self::Wide
        }
    }

    pub fn is_compact(self) -> bool {
        matches!(self, Self::Compact { .. })
    }

    /// The topic's own panels around its view (the f(t) plot, the
    /// comparison, the stencil editor) are sheets of the shell's instead.
    pub fn sheets_topic_panels(self) -> bool {
        self.is_compact()
    }

    /// The least height of a control.
    pub fn control_height(self) -> f32 {
        if self.is_compact() {
            TAP
        } else {
            egui::style::Spacing::default().interact_size.y
        }
    }

    /// Its name, as the embedding API and tests read it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Wide => "wide",
            Self::Medium => "medium",
            Self::Compact { portrait: true } => "compact-portrait",
            Self::Compact { portrait: false } => "compact-landscape",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PANELS: f32 = 170.0 + 320.0;

    #[test]
    fn phones_tablets_and_desktops_get_their_layouts() {
        let cases = [
            ((390.0, 844.0), PANELS, Layout::Compact { portrait: true }),
            ((844.0, 390.0), PANELS, Layout::Compact { portrait: false }),
            ((820.0, 1180.0), PANELS, Layout::Medium),
            ((1024.0, 768.0), PANELS, Layout::Wide),
            ((1024.0, 768.0), PANELS + 300.0, Layout::Medium),
            ((1280.0, 720.0), PANELS + 300.0, Layout::Wide),
            ((1100.0, 700.0), PANELS, Layout::Wide),
            ((960.0, 540.0), PANELS, Layout::Wide),
            ((849.0, 700.0), PANELS, Layout::Medium),
            ((850.0, 700.0), PANELS, Layout::Wide),
        ];
        for ((w, h), panels, want) in cases {
            assert_eq!(
                Layout::choose(egui::vec2(w, h), panels),
                want,
                "{w}x{h} with {panels} points of panels"
            );
        }
    }

    #[test]
    fn compact_controls_are_a_fingertip_tall() {
        assert!((Layout::Compact { portrait: true }.control_height() - 44.0).abs() < 1e-6);
        // Elsewhere egui's own height, as the desktop's pictures were made.
        let egui = egui::style::Spacing::default().interact_size.y;
        assert!(egui < 44.0);
        assert!((Layout::Wide.control_height() - egui).abs() < 1e-6);
        assert!((Layout::Medium.control_height() - egui).abs() < 1e-6);
    }
}
