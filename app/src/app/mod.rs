//! The shell: topic list on the left, the topic's central view, its controls
//! on the right; menus, shortcuts, file opening, notices, themes and saved
//! state. It knows the topics only through [`crate::topics::registry`] and
//! the [`Topic`] trait.

use std::path::PathBuf;
use std::sync::mpsc;

use gfxlab_core::Mesh;

use crate::files::{Chosen, Dialog};
use crate::notices::Notices;
use crate::practice::PracticePanel;
use crate::state::AppState;
use crate::state::display::DisplayState;
use crate::state::link::Link;
use crate::state::walkthrough::WalkthroughState;
use crate::theme::ThemeChoice;
use crate::topic::Topic;
use crate::walkthrough::{self, Part};

mod chrome;
mod frame;
mod opening;

pub use frame::Tab;

/// Files up to this size load on the UI thread (instantly); larger ones on a
/// worker thread with a progress notice and a Cancel button.
const SYNC_LOAD_LIMIT: u64 = 16 * 1024 * 1024;

/// Ctrl+1 … Ctrl+9 pick the topic at that place in the list.
const TOPIC_KEYS: [egui::Key; 9] = [
    egui::Key::Num1,
    egui::Key::Num2,
    egui::Key::Num3,
    egui::Key::Num4,
    egui::Key::Num5,
    egui::Key::Num6,
    egui::Key::Num7,
    egui::Key::Num8,
    egui::Key::Num9,
];

/// A mesh file read on a worker thread, for the topic at `topic` in the list.
struct Loading {
    path: PathBuf,
    topic: usize,
    /// The mesh, and what of the file was left out.
    receiver: mpsc::Receiver<Result<(Mesh, Option<String>), String>>,
}

/// The state saved last time, or the defaults when there is none or it
/// cannot be read (a corrupt or older file never stops the app from starting).
pub fn restore_state(storage: Option<&dyn eframe::Storage>) -> AppState {
    storage
        .and_then(|storage| eframe::get_value::<AppState>(storage, eframe::APP_KEY))
        .unwrap_or_else(first_state)
}

/// The state of a first start: the defaults (in the browser, in the page's
/// preferred colour scheme).
fn first_state() -> AppState {
    #[cfg(target_arch = "wasm32")]
    {
        AppState {
            theme: crate::web::preferred_theme(),
            ..AppState::default()
        }
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        AppState::default()
    }
}

/// The theme, and projector mode's scale and contrast, on `ctx`.
fn apply_display(ctx: &egui::Context, theme: ThemeChoice, display: &DisplayState) {
    ctx.set_theme(theme.egui_theme());
    ctx.set_zoom_factor(display.zoom());
    crate::theme::set_high_contrast(ctx, theme, display.projector);
}

pub struct GfxApp {
    theme: ThemeChoice,
    current: usize,
    topics: Vec<Box<dyn Topic>>,
    notices: Notices,
    render_state: Option<egui_wgpu::RenderState>,
    open_dialog: Option<Dialog<Chosen>>,
    loading: Option<Loading>,
    /// A file dropped on the page, being read by the browser.
    #[cfg(target_arch = "wasm32")]
    dropped: Option<DroppedBytes>,
    /// The page's address without its `#…` (in the browser), for whole links.
    page_url: Option<String>,
    /// The page's `#…` as last seen, to open a link pasted into the address bar.
    #[cfg(target_arch = "wasm32")]
    seen_hash: Option<String>,
    show_about: bool,
    /// The overlay of every key of the topic on screen (F1).
    show_keys: bool,
    /// One practice panel for each exam topic.
    practice: Vec<PracticePanel>,
    /// The practice panel is shown (Ctrl+P).
    practice_open: bool,
    /// The walkthrough on screen and its step (saved).
    walkthrough: WalkthroughState,
    /// Where the topic's view was drawn last frame (figures of the view alone).
    central: egui::Rect,
    /// Where the practice panel was drawn last frame, if it was.
    practice_panel: Option<egui::Rect>,
    /// Where the walkthrough bar was drawn last frame, if it was.
    bar_drawn: Option<egui::Rect>,
    /// Projector mode and the side panels shown (saved).
    display: DisplayState,
    /// The layout of the last frame, for the room the window has.
    layout: crate::layout::Layout,
    /// The medium layout's side panel and the compact layout's sheet.
    sheets: frame::Sheets,
    /// Where the side panel or sheet was drawn last frame, if it was.
    sheet_drawn: Option<egui::Rect>,
    /// A walkthrough asked for from the sheet's controls.
    sheet_start: Option<Part>,
    /// The panels and bars drawn last frame, by name.
    panels_drawn: Vec<(&'static str, egui::Rect)>,
    /// File > Export figure: its window and the figure being written.
    #[cfg(not(target_arch = "wasm32"))]
    figure_export: crate::figure_export::FigureExport,
    /// File > Export figure in the browser.
    #[cfg(target_arch = "wasm32")]
    page_figures: crate::web::figure::PageFigures,
}

/// A dropped file's bytes as the browser delivers them: for the topic at
/// this place in the list, with the file's name.
#[cfg(target_arch = "wasm32")]
type DroppedBytes = mpsc::Receiver<(usize, String, Result<Vec<u8>, String>)>;

impl GfxApp {
    /// Called by eframe: restore the saved state if there is one, then open
    /// `link` (the text of `--state`) over it. A link that cannot be read
    /// changes nothing and says why in a notice.
    pub fn new(cc: &eframe::CreationContext<'_>, link: Option<&str>) -> Self {
        let saved = restore_state(cc.storage);
        let render_state = cc.wgpu_render_state.clone();
        let Some(text) = link else {
            let mut app = Self::from_state(&cc.egui_ctx, render_state, saved);
            app.pose_saved_questions();
            return app;
        };
        let parsed = crate::files::read_link_text(text)
            .and_then(|text| Link::parse(&text).map_err(|e| e.to_string()));
        match parsed {
            Ok(link) => Self::from_link(&cc.egui_ctx, render_state, &saved, &link),
            Err(problem) => {
                let mut app = Self::from_state(&cc.egui_ctx, render_state, saved);
                app.notices.error(format!(
                    "This link could not be opened: {problem}. The scene from last time is shown instead."
                ));
                app
            }
        }
    }

    /// Open `link` over `base` (the saved state, or the defaults): its topic,
    /// with its scene, on screen; the other topics as in `base`.
    pub fn from_link(
        ctx: &egui::Context,
        render_state: Option<egui_wgpu::RenderState>,
        base: &AppState,
        link: &Link,
    ) -> Self {
        let mut app = Self::from_state(ctx, render_state, link.apply_to(base));
        if link.frame
            && let Some(viewport) = app.current_viewport_mut()
        {
            // The link's camera angles, with the scene framed in view.
            viewport.request_frame();
        }
        app
    }

    /// The app at step `step` (from 0) of the walkthrough of `part`, over
    /// the defaults: the step's scene, its bar and its highlight (figures
    /// and handouts of the walkthrough).
    ///
    /// # Errors
    /// When the walkthrough does not read or has no such step (the message
    /// says which steps there are).
    pub fn at_walkthrough_step(
        ctx: &egui::Context,
        render_state: Option<egui_wgpu::RenderState>,
        part: Part,
        step: usize,
    ) -> Result<Self, String> {
        let walkthrough = part.walkthrough()?;
        let at = walkthrough.steps.get(step).ok_or_else(|| {
            format!(
                "walkthrough ({}) has steps 1 to {}, not {}",
                part.id(),
                walkthrough.steps.len(),
                step + 1
            )
        })?;
        let mut app = Self::from_link(ctx, render_state, &AppState::default(), &at.link);
        app.walkthrough = WalkthroughState {
            part: Some(part),
            step,
            trying: false,
        };
        Ok(app)
    }

    /// What is still computed or read in the background for the scene on
    /// screen, in words; `None` when the view shows everything (figures
    /// wait for that).
    pub fn busy(&self) -> Option<String> {
        let reading = self
            .loading
            .as_ref()
            .map(|loading| format!("reading {}", loading.path.display()));
        let topic = self.current_topic().busy();
        match (reading, topic) {
            (Some(a), Some(b)) => Some(format!("{a}; {b}")),
            (a, b) => a.or(b),
        }
    }

    /// The link to the scene on screen.
    pub fn link(&self) -> Link {
        Link::of(self.state())
    }

    /// Open a link in the running app: its topic comes on screen with the
    /// link's scene; the other topics, and their undo history, stay as they
    /// are. A link that cannot be read changes nothing and says why.
    pub fn open_link(&mut self, ctx: &egui::Context, text: &str) {
        match Link::parse(text) {
            Ok(link) => self.show_link(ctx, &link),
            Err(problem) => {
                self.notices.error(format!(
                    "This link could not be opened: {problem}. Nothing was changed."
                ));
            }
        }
    }

    /// Put `link`'s topic on screen with its scene (and its theme); the
    /// other topics, and their undo history, stay as they are.
    fn show_link(&mut self, ctx: &egui::Context, link: &Link) {
        let mut fresh = crate::topics::registry(link.apply_to(&self.state()), &mut self.notices);
        let Some(index) = fresh.iter().position(|t| t.id() == link.state.topic) else {
            return;
        };
        let topic = fresh.swap_remove(index);
        let slot = self
            .topics
            .get_mut(index)
            .expect("the registry lists the same topics in the same order every time");
        *slot = topic;
        self.current = index;
        self.set_theme(ctx, link.state.theme);
        if link.frame
            && let Some(viewport) = self.current_viewport_mut()
        {
            viewport.request_frame();
        }
    }

    /// Put the link to the scene on screen on the clipboard.
    fn copy_link(&mut self, ctx: &egui::Context) {
        let fragment = self.link().fragment();
        if let Some(url) = &self.page_url {
            ctx.copy_text(format!("{url}#{fragment}"));
            self.notices.info("Copied the link to this scene.");
        } else {
            ctx.copy_text(format!("#{fragment}"));
            self.notices.info(
                "Copied the link to this scene. Put it after the web page's address, or open it with gfxlab --state.",
            );
        }
    }

    /// Build the app from a given state (used by the headless renderer and tests too).
    pub fn from_state(
        ctx: &egui::Context,
        render_state: Option<egui_wgpu::RenderState>,
        state: AppState,
    ) -> Self {
        let mut notices = Notices::default();
        let (theme, topic) = (state.theme, state.topic.clone());
        let practice = gfxlab_core::practice::Topic::ALL
            .into_iter()
            .map(|t| PracticePanel::new(t, state.practice.of(t)))
            .collect();
        let practice_open = state.practice.open;
        let walkthrough = state.walkthrough.clone();
        let display = state.display.clone();
        apply_display(ctx, theme, &display);
        let topics = crate::topics::registry(state, &mut notices);
        if render_state.is_none() {
            notices.error(
                "No graphics adapter was found, so the 3D view is off. Everything else works.",
            );
        }
        let current = topics.iter().position(|t| t.id() == topic).unwrap_or(0);
        Self {
            theme,
            current,
            topics,
            notices,
            render_state,
            open_dialog: None,
            loading: None,
            #[cfg(target_arch = "wasm32")]
            dropped: None,
            page_url: None,
            #[cfg(target_arch = "wasm32")]
            seen_hash: None,
            show_about: false,
            show_keys: false,
            practice,
            practice_open,
            walkthrough,
            central: egui::Rect::NOTHING,
            practice_panel: None,
            bar_drawn: None,
            display,
            layout: crate::layout::Layout::Wide,
            sheets: frame::Sheets::default(),
            sheet_drawn: None,
            sheet_start: None,
            panels_drawn: Vec::new(),
            #[cfg(not(target_arch = "wasm32"))]
            figure_export: crate::figure_export::FigureExport::default(),
            #[cfg(target_arch = "wasm32")]
            page_figures: crate::web::figure::PageFigures::default(),
        }
    }

    pub fn state(&self) -> AppState {
        let mut state = AppState {
            theme: self.theme,
            topic: self.topic_id().to_owned(),
            ..AppState::default()
        };
        for topic in &self.topics {
            topic.save(&mut state);
        }
        state.practice.open = self.practice_open;
        state.walkthrough = self.walkthrough.clone();
        state.display = self.display.clone();
        for panel in &self.practice {
            *state.practice.of_mut(panel.topic()) = panel.state();
        }
        state
    }

    /// Runs `act` on the practice panel of the topic on screen and the
    /// topic (tests drive the panel through this).
    pub fn with_practice<T>(
        &mut self,
        act: impl FnOnce(&mut PracticePanel, &mut dyn crate::practice::Practises) -> T,
    ) -> Option<T> {
        let topic = self.topics.get_mut(self.current)?;
        let view = topic.practises()?;
        let which = view.practice_topic();
        let panel = self.practice.iter_mut().find(|p| p.topic() == which)?;
        Some(act(panel, view))
    }

    /// With the practice panel open, puts each saved question's scene back
    /// into its topic's view (on a start without a link: a link's scene is
    /// never replaced).
    pub fn pose_saved_questions(&mut self) {
        if !self.practice_open {
            return;
        }
        for topic in &mut self.topics {
            if let Some(view) = topic.practises() {
                let which = view.practice_topic();
                if let Some(panel) = self.practice.iter().find(|p| p.topic() == which) {
                    panel.pose(view);
                }
            }
        }
        self.sync_practice();
    }

    /// Shows or hides the practice panel (Ctrl+P). Closing it shows every
    /// answer in the views again and clears the marks of the student's.
    pub fn toggle_practice(&mut self) {
        self.practice_open = !self.practice_open;
        if !self.practice_open {
            for topic in &mut self.topics {
                if let Some(view) = topic.practises() {
                    view.leave();
                }
            }
        }
        self.sync_practice();
    }

    /// Whether the practice panel is shown.
    pub fn practice_open(&self) -> bool {
        self.practice_open
    }

    /// Each topic that takes questions hides its answer exactly while the
    /// panel is open on an unanswered question of it.
    fn sync_practice(&mut self) {
        for topic in &mut self.topics {
            if let Some(view) = topic.practises() {
                let which = view.practice_topic();
                let hidden = self.practice_open
                    && self
                        .practice
                        .iter()
                        .any(|p| p.topic() == which && p.hides_answer());
                view.hide_answer(hidden);
            }
        }
    }

    /// The ids of the registered topics, in list order.
    pub fn topic_ids(&self) -> Vec<&'static str> {
        self.topics.iter().map(|topic| topic.id()).collect()
    }

    /// The id of the topic on screen.
    pub fn topic_id(&self) -> &'static str {
        self.current_topic().id()
    }

    fn current_topic(&self) -> &dyn Topic {
        self.topics
            .get(self.current)
            .expect("`current` is only ever set to an index of the topic list")
            .as_ref()
    }

    fn current_topic_mut(&mut self) -> &mut dyn Topic {
        self.topics
            .get_mut(self.current)
            .expect("`current` is only ever set to an index of the topic list")
            .as_mut()
    }

    /// Switch topic by id; false when no topic has that id.
    pub fn select_topic(&mut self, id: &str) -> bool {
        match self.topics.iter().position(|topic| topic.id() == id) {
            Some(index) => {
                self.current = index;
                true
            }
            None => false,
        }
    }

    /// The registered topic of type `T`, to read it (tests and figures).
    ///
    /// # Panics
    /// When `T` is not a registered topic type: a mistake in the caller.
    pub fn topic<T: Topic>(&self) -> &T {
        self.topics
            .iter()
            .find_map(|topic| (topic.as_ref() as &dyn std::any::Any).downcast_ref::<T>())
            .expect("every topic type is registered once in `topics::registry`")
    }

    /// The registered topic of type `T`, to change it (tests and figures).
    ///
    /// # Panics
    /// When `T` is not a registered topic type: a mistake in the caller.
    pub fn topic_mut<T: Topic>(&mut self) -> &mut T {
        self.topics
            .iter_mut()
            .find_map(|topic| (topic.as_mut() as &mut dyn std::any::Any).downcast_mut::<T>())
            .expect("every topic type is registered once in `topics::registry`")
    }

    pub fn notices(&self) -> &Notices {
        &self.notices
    }

    pub fn set_theme(&mut self, ctx: &egui::Context, theme: ThemeChoice) {
        self.theme = theme;
        apply_display(ctx, theme, &self.display);
    }

    /// Projector mode and the side panels (View menu, F5).
    pub fn display(&self) -> &DisplayState {
        &self.display
    }

    /// Changes projector mode or the panels shown, at once.
    pub fn set_display(&mut self, ctx: &egui::Context, display: DisplayState) {
        self.display = display;
        apply_display(ctx, self.theme, &self.display);
    }

    /// The 3D view of the topic on screen, if it has one.
    pub fn current_viewport_mut(&mut self) -> Option<&mut crate::viewport::Viewport> {
        self.current_topic_mut().viewport_mut()
    }

    /// Opens the walkthrough of `part` at its first step (or, when it is
    /// the one on screen, where the student is).
    pub fn start_walkthrough(&mut self, ctx: &egui::Context, part: Part) {
        if self.walkthrough.part == Some(part) {
            return;
        }
        self.walkthrough = WalkthroughState {
            part: Some(part),
            step: 0,
            trying: false,
        };
        self.walkthrough_act(ctx, walkthrough::player::Action::Go(0));
    }

    /// The walkthrough on screen and its step (tests and figures read it).
    pub fn walkthrough(&self) -> &WalkthroughState {
        &self.walkthrough
    }

    /// Every topic's id and 2D diagrams, in the topic list's order.
    pub fn all_diagrams(&self) -> Vec<(&'static str, &'static [crate::topic::Diagram])> {
        self.topics.iter().map(|t| (t.id(), t.diagrams())).collect()
    }

    /// The 2D diagrams of the topic on screen, for figures.
    pub fn diagrams(&self) -> &'static [crate::topic::Diagram] {
        self.current_topic().diagrams()
    }

    /// A frame that shows one diagram of the topic on screen and nothing
    /// else, filling `ui` (a figure of it); `background` fills it with the
    /// panels' colour, otherwise only the diagram's own parts are drawn.
    /// False, drawing nothing, when the topic has no diagram `id`.
    pub fn diagram_ui(&mut self, ui: &mut egui::Ui, id: &str, background: bool) -> bool {
        let ctx = ui.ctx().clone();
        self.poll_background(&ctx);
        if !self.diagrams().iter().any(|d| d.id == id) {
            return false;
        }
        let frame = if background {
            egui::Frame::central_panel(ui.style())
        } else {
            egui::Frame::NONE.inner_margin(egui::Margin::same(8))
        };
        // A diagram alone is drawn as the wide layout draws it.
        self.with_topic(crate::layout::Layout::Wide, |topic, _, cx| {
            let mut drawn = false;
            egui::CentralPanel::default()
                .frame(frame)
                .show(ui, |ui| drawn = topic.diagram_ui(id, ui, cx));
            drawn
        })
    }

    /// Where the topic's 3D view was drawn in the frame `ctx` finished
    /// last; `None` for a topic without one, or showing another view.
    pub fn viewport_rect(&mut self, ctx: &egui::Context) -> Option<egui::Rect> {
        self.current_topic_mut()
            .viewport_mut()?
            .drawn_in_last_frame(ctx)
    }

    /// Whether the topic on screen has a 3D view.
    pub fn has_viewport(&mut self) -> bool {
        self.current_topic_mut().viewport_mut().is_some()
    }

    /// Where the topic's view was drawn in the last frame.
    pub fn view_rect(&self) -> egui::Rect {
        self.central
    }

    /// Where the practice panel was drawn in the last frame; `None` when it
    /// was not shown.
    pub fn practice_rect(&self) -> Option<egui::Rect> {
        self.practice_panel
    }

    /// Where the walkthrough bar was drawn in the last frame; `None` when no
    /// walkthrough is on.
    pub fn walkthrough_bar_rect(&self) -> Option<egui::Rect> {
        self.bar_drawn
    }

    /// Carries out what the walkthrough bar (or a key) asked for.
    pub fn walkthrough_act(&mut self, ctx: &egui::Context, action: walkthrough::player::Action) {
        use walkthrough::player::Action;
        let Some(part) = self.walkthrough.part else {
            return;
        };
        let walkthrough = match part.walkthrough() {
            Ok(walkthrough) => walkthrough,
            Err(problem) => {
                self.notices.error(format!(
                    "The walkthrough could not be read ({problem}); nothing was changed."
                ));
                self.walkthrough = WalkthroughState::default();
                return;
            }
        };
        let go = match action {
            Action::Go(step) => step,
            Action::Again => self.walkthrough.step,
            Action::Try => {
                self.walkthrough.trying = true;
                return;
            }
            Action::Leave => {
                self.walkthrough = WalkthroughState::default();
                walkthrough::highlight::set(ctx, None);
                return;
            }
        };
        let Some(step) = walkthrough.steps.get(go) else {
            return;
        };
        self.walkthrough.step = go;
        self.walkthrough.trying = false;
        let mut link = step.link.clone();
        // The student's theme stays; the step sets up the topic only.
        link.state.theme = self.theme;
        self.show_link(ctx, &link);
    }
}

impl GfxApp {
    /// The Export figure window, with the scene on screen.
    #[cfg(not(target_arch = "wasm32"))]
    fn figure_export_ui(&mut self, ctx: &egui::Context) {
        if !self.figure_export.open && !self.figure_export.busy() {
            return;
        }
        let scene = crate::figure_export::Scene {
            state: self.state(),
            topic: self.topic_id(),
            diagrams: self.diagrams(),
            window: ctx.content_rect().size(),
            has_3d: self.has_viewport(),
            render_state: self.render_state.as_ref(),
        };
        let notices = &mut self.notices;
        self.figure_export
            .ui(ctx, &scene, &mut |result| notices.report(result));
    }

    /// File > Export figure in the browser, with the scene on screen.
    #[cfg(target_arch = "wasm32")]
    fn page_figures_ui(&mut self, ctx: &egui::Context) {
        if !self.page_figures.open && !self.page_figures.busy() {
            return;
        }
        let scene = crate::web::figure::Scene {
            link: self.link(),
            topic: self.topic_id(),
            diagrams: self.diagrams(),
            view: self.view_rect(),
        };
        let notices = &mut self.notices;
        self.page_figures
            .ui(ctx, &scene, &mut |result| notices.report(result));
    }

    /// In the browser, before a frame: the links the page set through the
    /// embedding API, opened.
    #[cfg(target_arch = "wasm32")]
    fn page_before_frame(&mut self, ctx: &egui::Context) {
        for link in crate::web::embed::take_links() {
            self.open_link(ctx, &link);
        }
    }

    /// In the browser, after a frame: its time, what it showed for the
    /// embedding API, and the address (not in the middle of a drag: the
    /// address follows each edit once it is made).
    #[cfg(target_arch = "wasm32")]
    fn page_after_frame(&mut self, ctx: &egui::Context, work: web_time::Duration) {
        crate::web::frame_done(work);
        let fragment = self.link().fragment();
        if !ctx.input(|i| i.pointer.any_down()) {
            crate::web::show_in_address(&fragment);
        }
        let score = self.with_practice(|panel, _| (panel.topic().id(), panel.score()));
        crate::web::embed::publish(crate::web::embed::Frame {
            fragment,
            layout: self.layout().name(),
            view: self.view_rect(),
            panels: self.panels(),
            handles: self.handles_this_frame(ctx),
            // eframe lays the page out at this many CSS pixels a point.
            css_per_point: ctx.zoom_factor(),
            score,
        });
    }

    /// In the browser: remember the page's address, and open a link that was
    /// put into the address bar since the last frame.
    #[cfg(target_arch = "wasm32")]
    fn follow_address(&mut self, ctx: &egui::Context, location: &eframe::Location) {
        if self.page_url.as_deref() != Some(location.url.as_str()) {
            self.page_url = Some(location.url.clone());
        }
        if self.seen_hash.as_deref() == Some(location.hash.as_str()) {
            return;
        }
        // The page's first link was opened when the app started.
        let first = self.seen_hash.is_none();
        self.seen_hash = Some(location.hash.clone());
        let link = location.hash.trim_start_matches('#');
        if !first && !link.is_empty() {
            self.open_link(ctx, link);
        }
    }
}

impl eframe::App for GfxApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        #[cfg(target_arch = "wasm32")]
        self.follow_address(ui.ctx(), &frame.info().web_info.location);
        #[cfg(not(target_arch = "wasm32"))]
        let _ = frame;
        #[cfg(target_arch = "wasm32")]
        let started = web_time::Instant::now();
        #[cfg(target_arch = "wasm32")]
        self.page_before_frame(ui.ctx());
        self.frame_ui(ui);
        #[cfg(target_arch = "wasm32")]
        self.page_after_frame(ui.ctx(), started.elapsed());
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.state());
    }

    /// Save often: a crash loses at most a few seconds of view changes.
    fn auto_save_interval(&self) -> std::time::Duration {
        std::time::Duration::from_secs(5)
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;
    use crate::meshes::MeshSource;
    use crate::state::practice::{PracticeState, SavedQuestion, Score};
    use crate::state::ray::RayState;
    use crate::state::sphere::SphereState;
    use crate::state::subdivision::{SavedParams, SubdivisionState, View};
    use crate::state::viewer::{DEFAULT_ASSET, ViewerOptions, ViewerState};
    use crate::topics::viewer::MeshViewer;
    use crate::viewport::{OrbitCamera, Shading};

    #[derive(Default)]
    struct MemoryStorage(HashMap<String, String>);

    impl eframe::Storage for MemoryStorage {
        fn get_string(&self, key: &str) -> Option<String> {
            self.0.get(key).cloned()
        }

        fn set_string(&mut self, key: &str, value: String) {
            self.0.insert(key.to_owned(), value);
        }

        fn remove_string(&mut self, key: &str) {
            self.0.remove(key);
        }

        fn flush(&mut self) {}
    }

    fn custom_state() -> AppState {
        AppState {
            theme: ThemeChoice::Light,
            topic: "viewer".to_owned(),
            viewer: ViewerState {
                source: MeshSource::Asset("grid".to_owned()),
                options: ViewerOptions {
                    shading: Shading::Flat,
                    wireframe: false,
                    vertex_points: true,
                    face_normals: true,
                    ground_grid: false,
                },
                camera: Some(OrbitCamera {
                    target: glam::Vec3::new(0.5, -1.0, 2.0),
                    yaw: 1.0,
                    pitch: -0.3,
                    distance: 7.5,
                    ..OrbitCamera::default()
                }),
            },
            ray: RayState::default(),
            sphere: SphereState::default(),
            subdivision: custom_subdivision(),
            practice: custom_practice(),
            walkthrough: crate::state::walkthrough::WalkthroughState {
                part: Some(crate::walkthrough::Part::B),
                step: 3,
                trying: true,
            },
            display: crate::state::display::DisplayState {
                projector: true,
                scale: crate::state::display::ProjectorScale::Double,
                topic_list: false,
                controls: true,
            },
        }
    }

    /// A score, a chosen kind and difficulty, and a question on screen,
    /// drawn again from its seed.
    fn custom_practice() -> PracticeState {
        let mut practice = PracticeState {
            open: true,
            ..PracticeState::default()
        };
        practice.ray.score = Score {
            answered: 4,
            right: 3,
            clean: 2,
            streak: 1,
            best_streak: 2,
            marks: 41,
            out_of: 52,
        };
        practice.sphere.difficulty = "harder".to_owned();
        practice.sphere.kind = Some("sphere.uv".to_owned());
        practice.subdivision.question = Some(SavedQuestion {
            kind: "subdivision.face_point".to_owned(),
            difficulty: "harder".to_owned(),
            seed: 77,
        });
        practice
    }

    /// Edited rules, a finer level and other views must all come back.
    fn custom_subdivision() -> SubdivisionState {
        use gfxlab_core::subdivision::{Preset, RuleSet, Scheme};
        let mut rules = RuleSet::preset(Preset::Kobbelt { omega: 0.7 });
        if let Some(rule) = rules.entries.get_mut(&5) {
            rule.straight.q[2] += 0.1;
        }
        SubdivisionState {
            source: MeshSource::Asset("patch_v5".to_owned()),
            level: 4,
            params: SavedParams {
                scheme: Scheme::Interpolating,
                tension: 0.05,
                rules,
            },
            view: View::Zebra,
            editor_open: true,
            editor_valence: 5,
            ..SubdivisionState::default()
        }
    }

    #[test]
    fn saved_state_comes_back_on_the_next_start() {
        let ctx = egui::Context::default();
        let mut app = GfxApp::from_state(&ctx, None, custom_state());
        let mut storage = MemoryStorage::default();
        eframe::App::save(&mut app, &mut storage);

        let restored = restore_state(Some(&storage));
        assert_eq!(restored, custom_state());
        let app = GfxApp::from_state(&ctx, None, restored);
        assert_eq!(
            app.topic::<MeshViewer>().source(),
            &MeshSource::Asset("grid".to_owned())
        );
        assert_eq!(
            app.topic::<MeshViewer>().viewport.camera,
            custom_state().viewer.camera.unwrap()
        );
        assert_eq!(ctx.theme(), egui::Theme::Light);
    }

    #[test]
    fn every_registered_topic_has_its_state_and_its_links() {
        let app = GfxApp::from_state(&egui::Context::default(), None, AppState::default());
        let mut ids = app.topic_ids();
        ids.sort_unstable();
        assert_eq!(ids, crate::state::link::topic_ids());
    }

    #[test]
    fn a_link_opened_in_the_running_app_changes_only_its_topic() {
        let ctx = egui::Context::default();
        let mut app = GfxApp::from_state(&ctx, None, custom_state());
        let before = app.state();
        let mut ray = AppState {
            topic: "ray".to_owned(),
            theme: ThemeChoice::Dark,
            ..AppState::default()
        };
        ray.ray.query = gfxlab_core::ray_sphere::Preset::Behind.query();
        app.open_link(&ctx, &format!("#{}", Link::of(ray).fragment()));
        let after = app.state();
        assert_eq!(app.topic_id(), "ray");
        assert_eq!(
            after.ray.query,
            gfxlab_core::ray_sphere::Preset::Behind.query()
        );
        assert_eq!(after.theme, ThemeChoice::Dark);
        assert_eq!(after.viewer, before.viewer);
        assert_eq!(after.subdivision, before.subdivision);
        // A bad link changes nothing and says why.
        app.open_link(&ctx, "v9/ray/xyz");
        assert_eq!(app.state(), after);
        assert!(
            app.notices()
                .list()
                .iter()
                .any(|n| n.text.contains("newer gfxlab")),
            "{:?}",
            app.notices().list()
        );
    }

    #[test]
    fn corrupt_saved_state_gives_the_defaults() {
        let mut storage = MemoryStorage::default();
        eframe::Storage::set_string(&mut storage, eframe::APP_KEY, "(theme: Purple, ".to_owned());
        assert_eq!(restore_state(Some(&storage)), AppState::default());
        assert_eq!(restore_state(None), AppState::default());
    }

    #[test]
    fn a_missing_file_from_last_time_falls_back_with_a_notice() {
        let ctx = egui::Context::default();
        let mut state = custom_state();
        state.viewer.source = MeshSource::File("/nonexistent/mesh.glb".into());
        let app = GfxApp::from_state(&ctx, None, state);
        assert_eq!(
            app.topic::<MeshViewer>().source(),
            &MeshSource::Asset(DEFAULT_ASSET.to_owned())
        );
        let texts: Vec<&str> = app
            .notices()
            .list()
            .iter()
            .map(|n| n.text.as_str())
            .collect();
        assert!(texts.iter().any(|t| t.contains("mesh.glb")), "{texts:?}");
        // The display options survive even when the file does not.
        assert_eq!(
            app.topic::<MeshViewer>().options,
            custom_state().viewer.options
        );
    }

    #[test]
    fn nonsense_camera_from_a_saved_state_is_sanitised() {
        let ctx = egui::Context::default();
        let mut state = custom_state();
        state.viewer.camera = Some(OrbitCamera {
            distance: f32::NAN,
            pitch: 9.0,
            ..OrbitCamera::default()
        });
        let app = GfxApp::from_state(&ctx, None, state);
        let camera = app.topic::<MeshViewer>().viewport.camera;
        assert!(camera.distance.is_finite() && camera.pitch < 1.6);
    }
}
