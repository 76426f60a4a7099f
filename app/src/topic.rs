//! The trait every topic implements, and what the shell lends it each frame.

use gfxlab_core::Mesh;

use crate::meshes::MeshSource;
use crate::notices::Notices;
use crate::state::AppState;
use crate::theme::ThemeChoice;

/// What the shell lends a topic while it draws.
pub struct TopicContext<'a> {
    /// The GPU, when an adapter exists (`None` shows a message instead of 3D).
    pub render_state: Option<&'a egui_wgpu::RenderState>,
    pub notices: &'a mut Notices,
    pub theme: ThemeChoice,
    /// How the window is laid out: in the compact layout the topic's own
    /// panels ([`Topic::sheets`]) are the shell's sheets, not beside the view.
    pub layout: crate::layout::Layout,
}

/// One teaching topic: a controls/explanation panel and a central view.
/// Topics are registered in one list, [`crate::topics::registry`].
pub trait Topic: std::any::Any {
    /// Stable identifier used on the command line (`--topic`) and in saved state.
    fn id(&self) -> &'static str;
    /// Name shown in the topic list.
    fn title(&self) -> &'static str;
    /// One sentence shown under the title in the topic list.
    fn summary(&self) -> &'static str;
    /// Write this topic's part of the state that is saved and reproduced.
    fn save(&self, state: &mut AppState);
    /// The right-hand panel: controls and explanation.
    fn controls_ui(&mut self, ui: &mut egui::Ui, cx: &mut TopicContext<'_>);
    /// The central area (usually the shared viewport).
    fn central_ui(&mut self, ui: &mut egui::Ui, cx: &mut TopicContext<'_>);
    /// The topic's 3D view, if it has one (for figures with a chosen camera).
    fn viewport_mut(&mut self) -> Option<&mut crate::viewport::Viewport> {
        None
    }
    /// The topic as a home for meshes the user opens or drops, if it is one.
    fn meshes(&mut self) -> Option<&mut dyn OpensMeshes> {
        None
    }
    /// What the topic is still computing in the background for the scene
    /// on screen, in words ("building icosahedron, level 9"); `None` when
    /// its view shows everything. Figures wait until it is `None`.
    fn busy(&self) -> Option<String> {
        None
    }
    /// The topic as a place for practice questions, if it takes them.
    fn practises(&mut self) -> Option<&mut dyn crate::practice::Practises> {
        None
    }
    /// The topic's own keys and what they do, for the F1 overlay (keys
    /// first, in the words a user reads them: "Ctrl+Z", "Left / Right").
    fn shortcuts(&self) -> &'static [(&'static str, &'static str)] {
        &[]
    }
    /// The 2D diagrams the topic can draw on their own, for figures
    /// (`gfxlab figure --diagram`, File > Export figure).
    fn diagrams(&self) -> &'static [Diagram] {
        &[]
    }
    /// Draw diagram `id` filling `ui` as a figure shows it, with what it
    /// needs to stand alone (a legend where the panel's table gave the
    /// colours). False, drawing nothing, for an id not in
    /// [`Topic::diagrams`].
    fn diagram_ui(&mut self, id: &str, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) -> bool {
        let _ = (id, ui, cx);
        false
    }
    /// The names of the topic's own panels around its view that are shown
    /// now (the f(t) plot, the stencil editor): beside the view in the wide
    /// and medium layouts, drawn by [`Topic::central_ui`]; in the compact
    /// layout sheets of the shell's, drawn by [`Topic::sheet_ui`].
    fn sheets(&self) -> Vec<&'static str> {
        Vec::new()
    }
    /// Draw the panel `name` of [`Topic::sheets`] as a sheet filling `ui`.
    fn sheet_ui(&mut self, name: &str, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) {
        let _ = (name, ui, cx);
    }
    /// The draggable handles as drawn in frame number `frame`
    /// (`Context::cumulative_frame_nr`), by name, with their centres in
    /// points (the ray's E, D, C and r in the cross-section; the stencil's
    /// nodes by their labels). Empty when none were on screen.
    fn handles(&self, frame: u64) -> Vec<(String, egui::Pos2)> {
        let _ = frame;
        Vec::new()
    }
}

/// A 2D diagram of a topic, for figures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Diagram {
    /// Its name on the command line (`--diagram section`).
    pub id: &'static str,
    /// What it shows, in menus.
    pub title: &'static str,
}

/// The keys of every 3D view.
pub const VIEW_SHORTCUTS: &[(&str, &str)] = &[
    ("Left-drag", "rotate the 3D view"),
    ("Right- or middle-drag, Shift+drag", "pan"),
    ("Wheel", "zoom toward the pointer"),
    ("F or double-click", "frame the scene"),
    ("R", "reset the view"),
];

/// A topic that shows a mesh the user opens (a file, dropped bytes or a
/// built-in mesh); the shell reads the file and hands over the result.
pub trait OpensMeshes {
    /// Show `mesh`, read from `source`, in place of the current one.
    fn show_mesh(&mut self, source: MeshSource, mesh: Mesh);
}
