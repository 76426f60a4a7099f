//! The small trait every topic implements, and what the shell lends it each frame.

use crate::notices::Notices;

/// What the shell lends a topic while it draws.
pub struct TopicContext<'a> {
    /// The GPU, when an adapter exists (`None` shows a message instead of 3D).
    pub render_state: Option<&'a egui_wgpu::RenderState>,
    pub notices: &'a mut Notices,
    pub theme: crate::app::ThemeChoice,
}

/// One teaching topic: a controls/explanation panel and a central view.
pub trait Topic {
    /// Stable identifier used on the command line (`--topic`) and in saved state.
    fn id(&self) -> &'static str;
    /// Name shown in the topic list.
    fn title(&self) -> &'static str;
    /// One sentence shown under the title in the topic list.
    fn summary(&self) -> &'static str;
    /// The right-hand panel: controls and explanation.
    fn controls_ui(&mut self, ui: &mut egui::Ui, cx: &mut TopicContext<'_>);
    /// The central area (usually the shared viewport).
    fn central_ui(&mut self, ui: &mut egui::Ui, cx: &mut TopicContext<'_>);
    /// The topic's 3D view, if it has one (for figures with a chosen camera).
    fn viewport_mut(&mut self) -> Option<&mut crate::viewport::Viewport> {
        None
    }
}
