//! One frame of the whole app, laid out for the room it has
//! ([`crate::layout`]): the wide layout's topic list, controls and
//! practice panels beside the view; the medium layout's one side panel of
//! tabs; the compact layout's sheet of tabs along the bottom (portrait) or
//! down the right (landscape), the topic's own panels among its tabs.

use super::GfxApp;
use crate::layout::{self, Layout};
use crate::practice::PracticePanel;
use crate::topic::{Topic, TopicContext};
use crate::walkthrough::Part;

/// The wide layout's side panels: the topic list's width, and the controls'
/// and practice panels' widths at first (they can be dragged wider).
const TOPIC_LIST_WIDTH: f32 = 170.0;
const CONTROLS_WIDTH: f32 = 320.0;
const PRACTICE_WIDTH: f32 = 300.0;

/// A tab of the medium layout's side panel or of the compact layout's sheet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tab {
    Topics,
    Controls,
    Practice,
    /// One of the topic's own panels ([`Topic::sheets`]), by name.
    Topic(&'static str),
}

impl Tab {
    fn label(self) -> &'static str {
        match self {
            Self::Topics => "Topics",
            Self::Controls => "Controls",
            Self::Practice => "Practice",
            Self::Topic(name) => name,
        }
    }
}

/// The tabs of the side panel or sheet: which one is shown, and whether it
/// is open. Not saved: a page opened again starts with the view first.
#[derive(Debug)]
pub struct Sheets {
    tab: Tab,
    /// The compact layout's sheet is open (it starts closed: the view first).
    compact_open: bool,
    /// The medium layout's side panel is open (it starts open).
    side_open: bool,
    /// The topic's own panels last frame, to open a sheet that appears
    /// (`None` before the first frame).
    seen: Option<Vec<&'static str>>,
    /// Practice was open last frame, to turn to its tab when it opens.
    practice_was_open: bool,
}

impl Default for Sheets {
    fn default() -> Self {
        Self {
            tab: Tab::Controls,
            compact_open: false,
            side_open: true,
            seen: None,
            practice_was_open: false,
        }
    }
}

impl Sheets {
    fn open(&self, layout: Layout) -> bool {
        if layout.is_compact() {
            self.compact_open
        } else {
            self.side_open
        }
    }

    fn set_open(&mut self, layout: Layout, open: bool) {
        if layout.is_compact() {
            self.compact_open = open;
        } else {
            self.side_open = open;
        }
    }

    /// Shows `tab`, opening the sheet.
    fn show(&mut self, layout: Layout, tab: Tab) {
        self.tab = tab;
        self.set_open(layout, true);
    }
}

impl GfxApp {
    /// The points of side panels the wide layout would put beside the view.
    fn wide_panels(&mut self) -> f32 {
        let mut room = 0.0;
        if self.display.topic_list {
            room += TOPIC_LIST_WIDTH;
        }
        if self.display.controls {
            room += CONTROLS_WIDTH;
        }
        if self.practice_open && self.current_topic_mut().practises().is_some() {
            room += PRACTICE_WIDTH;
        }
        room
    }

    /// The layout for this frame, with the controls' least height it asks for.
    fn lay_out(&mut self, ctx: &egui::Context) -> Layout {
        let wide_panels = self.wide_panels();
        // Projector mode scales the wide layout for a room (its View menu
        // hides panels to make space): the layout is the one of the screen
        // before its zoom.
        let screen = ctx.content_rect().size() * self.display.zoom();
        let layout = Layout::choose(screen, wide_panels * self.display.zoom());
        let height = layout.control_height();
        if (ctx.global_style().spacing.interact_size.y - height).abs() > 0.01 {
            ctx.all_styles_mut(|style| style.spacing.interact_size.y = height);
        }
        layout
    }

    /// One frame of the whole app inside `ui` (the window's root, kittest's or
    /// the headless renderer's).
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.poll_background(&ctx);
        self.handle_dropped_files(&ctx);
        self.shortcuts(&ctx);
        let layout = self.lay_out(&ctx);
        self.layout = layout;
        self.panels_drawn.clear();
        self.sheet_drawn = None;

        let menu = egui::Panel::top("menu bar").show(ui, |ui| self.menu_ui(ui));
        self.panels_drawn.push(("menu", menu.response.rect));
        self.walkthrough_bar(ui);
        if let Some(bar) = self.bar_drawn {
            self.panels_drawn.push(("walkthrough", bar));
        }
        self.sync_practice();
        if layout == Layout::Wide {
            if self.display.topic_list {
                let list = egui::Panel::left("topics")
                    .resizable(false)
                    .exact_size(TOPIC_LIST_WIDTH)
                    .show(ui, |ui| self.topic_list_ui(ui));
                self.panels_drawn.push(("topics", list.response.rect));
            }
        } else {
            self.follow_tabs(layout);
            self.sheet_ui(ui, layout);
        }

        let walkthrough_part = self.walkthrough.part;
        let (show_controls, practice_open) = (self.display.controls, self.practice_open);
        let mut start = None;
        let mut drawn = Vec::new();
        let central = self.with_topic(layout, |topic, practice, cx| {
            if layout == Layout::Wide {
                if show_controls {
                    let shown = egui::Panel::right("controls")
                        .resizable(true)
                        .default_size(CONTROLS_WIDTH)
                        .min_size(240.0)
                        .show(ui, |ui| {
                            controls_ui(topic, ui, cx, walkthrough_part, &mut start);
                        });
                    drawn.push(("controls", shown.response.rect));
                }
                if practice_open && topic.practises().is_some() {
                    let shown = egui::Panel::right("practice")
                        .resizable(true)
                        .default_size(PRACTICE_WIDTH)
                        .min_size(240.0)
                        .show(ui, |ui| practice_page(practice, topic, ui));
                    drawn.push(("practice", shown.response.rect));
                }
            }
            egui::CentralPanel::no_frame()
                .show(ui, |ui| topic.central_ui(ui, cx))
                .response
                .rect
        });
        self.panels_drawn.extend(drawn);
        // The practice panel: beside the view, or the sheet on its tab.
        let practice_panel = self
            .panels_drawn
            .iter()
            .find(|(name, _)| *name == "practice")
            .map(|(_, at)| *at)
            .or(self
                .sheet_drawn
                .filter(|_| self.sheets.tab == Tab::Practice && self.sheets.open(layout)));
        self.central = central;
        self.practice_panel = practice_panel;
        if let Some(part) = start.or(self.sheet_start.take()) {
            self.start_walkthrough(&ctx, part);
        }
        self.overlays_ui(&ctx, central);
    }

    /// Keeps the tabs in step with the app: Practice opened (Ctrl+P, the
    /// View menu) turns to its tab, a panel of the topic's that appears (the
    /// stencil editor opened) to its own, and a tab whose panel went away
    /// (or Practice, closed) back to the controls.
    fn follow_tabs(&mut self, layout: Layout) {
        let practises = self.current_topic_mut().practises().is_some();
        if self.practice_open && !self.sheets.practice_was_open && practises {
            self.sheets.show(layout, Tab::Practice);
        }
        self.sheets.practice_was_open = self.practice_open;
        let now = if layout.sheets_topic_panels() {
            self.current_topic().sheets()
        } else {
            Vec::new()
        };
        // (Not on the first frame: a page opens with the view first.)
        if let Some(seen) = &self.sheets.seen
            && let Some(new) = now.iter().find(|name| !seen.contains(name))
        {
            self.sheets.show(layout, Tab::Topic(new));
        }
        // (Practice closed from the View menu closes its tab too.)
        let gone = match self.sheets.tab {
            Tab::Topic(name) => !now.contains(&name),
            Tab::Practice => !practises || !self.practice_open,
            Tab::Topics | Tab::Controls => false,
        };
        if gone {
            self.sheets.tab = Tab::Controls;
        }
        self.sheets.seen = Some(now);
    }

    /// The tabs the side panel or sheet has for the topic on screen.
    fn tabs(&mut self, layout: Layout) -> Vec<Tab> {
        let mut tabs = vec![Tab::Topics, Tab::Controls];
        if layout.sheets_topic_panels() {
            tabs.extend(self.current_topic().sheets().into_iter().map(Tab::Topic));
        }
        if self.current_topic_mut().practises().is_some() {
            tabs.push(Tab::Practice);
        }
        tabs
    }

    /// The medium layout's side panel or the compact layout's sheet: its
    /// tabs, and the open tab's page.
    fn sheet_ui(&mut self, ui: &mut egui::Ui, layout: Layout) {
        let screen = ui.ctx().content_rect().size();
        let tabs = self.tabs(layout);
        let open = self.sheets.open(layout);
        let along_bottom = layout == Layout::Compact { portrait: true };
        // Its name for the embedding API's layout().
        let name = if layout == Layout::Medium {
            "side"
        } else {
            "sheet"
        };
        let mut picked = None;
        let mut toggle = false;
        let mut tab_strip = |ui: &mut egui::Ui, sheets: &Sheets, vertical: bool| {
            let mut buttons = |ui: &mut egui::Ui| {
                for tab in &tabs {
                    let selected = open && sheets.tab == *tab;
                    if ui.selectable_label(selected, tab.label()).clicked() {
                        picked = Some(*tab);
                    }
                }
                let hover = if along_bottom {
                    "Close the sheet: the view takes the screen (a tab opens it again)"
                } else {
                    "Fold the panel away: the view takes its room (a tab opens it again)"
                };
                if open
                    && ui
                        .add(egui::Button::new("Hide").min_size(egui::vec2(layout::TAP, 0.0)))
                        .on_hover_text(hover)
                        .clicked()
                {
                    toggle = true;
                }
            };
            if vertical {
                ui.vertical_centered_justified(|ui| buttons(ui));
            } else {
                ui.horizontal_wrapped(|ui| buttons(ui));
            }
        };
        let body = |app: &mut Self, ui: &mut egui::Ui| {
            ui.separator();
            app.tab_page_ui(ui, layout);
        };
        let shown = if along_bottom {
            let mut panel = egui::Panel::bottom("sheet").resizable(false);
            if open {
                panel = panel.exact_size((screen.y * layout::SHEET_PORTRAIT).round());
            }
            panel.show(ui, |ui| {
                tab_strip(ui, &self.sheets, false);
                if open {
                    body(self, ui);
                }
            })
        } else {
            let width = match (open, layout) {
                (false, _) => 104.0,
                (true, Layout::Medium) => layout::SIDE_WIDTH,
                (true, _) => (screen.x * layout::SHEET_LANDSCAPE).round().max(300.0),
            };
            egui::Panel::right(name)
                .resizable(false)
                .exact_size(width)
                .show(ui, |ui| {
                    tab_strip(ui, &self.sheets, !open);
                    if open {
                        body(self, ui);
                    }
                })
        };
        let rect = shown.response.rect;
        self.sheet_drawn = Some(rect);
        self.panels_drawn.push((name, rect));
        if let Some(tab) = picked {
            if tab == Tab::Practice && !self.practice_open {
                self.toggle_practice();
                self.sheets.practice_was_open = true;
            }
            self.sheets.show(layout, tab);
        } else if toggle {
            self.sheets.set_open(layout, !open);
        }
    }

    /// The page of the open tab.
    fn tab_page_ui(&mut self, ui: &mut egui::Ui, layout: Layout) {
        let tab = self.sheets.tab;
        if tab == Tab::Topics {
            egui::ScrollArea::vertical()
                .id_salt("sheet topics")
                .show(ui, |ui| self.topic_list_ui(ui));
            return;
        }
        let walkthrough_part = self.walkthrough.part;
        self.sheet_start = self.with_topic(layout, |topic, practice, cx| {
            let mut start = None;
            match tab {
                Tab::Topics => {}
                Tab::Controls => controls_ui(topic, ui, cx, walkthrough_part, &mut start),
                Tab::Practice => practice_page(practice, topic, ui),
                Tab::Topic(name) => topic.sheet_ui(name, ui, cx),
            }
            start
        });
    }

    /// Runs `draw` with the topic on screen, the practice panels and what
    /// the shell lends a topic (the notices it adds kept).
    pub(super) fn with_topic<T>(
        &mut self,
        layout: Layout,
        draw: impl FnOnce(&mut dyn Topic, &mut [PracticePanel], &mut TopicContext<'_>) -> T,
    ) -> T {
        let render_state = self.render_state.clone();
        let mut notices = std::mem::take(&mut self.notices);
        let mut cx = TopicContext {
            render_state: render_state.as_ref(),
            notices: &mut notices,
            theme: self.theme,
            layout,
        };
        let topic = self
            .topics
            .get_mut(self.current)
            .expect("`current` is only ever set to an index of the topic list")
            .as_mut();
        let out = draw(topic, &mut self.practice, &mut cx);
        self.notices = notices;
        out
    }

    /// What floats over the frame: notices over the top of the view, the
    /// F1 list, the Export figure window, About.
    fn overlays_ui(&mut self, ctx: &egui::Context, central: egui::Rect) {
        if !self.notices.list().is_empty() {
            let width = (central.width() - 24.0).clamp(200.0, 560.0);
            let notices = &mut self.notices;
            egui::Area::new(egui::Id::unique("notices"))
                .pivot(egui::Align2::CENTER_TOP)
                .fixed_pos(central.center_top() + egui::vec2(0.0, 10.0))
                .order(egui::Order::Foreground)
                .show(ctx, |ui| {
                    ui.set_width(width);
                    notices.ui(ui);
                });
        }
        if self.show_keys {
            self.keys_ui(ctx);
        }
        #[cfg(not(target_arch = "wasm32"))]
        self.figure_export_ui(ctx);
        #[cfg(target_arch = "wasm32")]
        self.page_figures_ui(ctx);
        if self.show_about {
            egui::Window::new("About gfxlab")
                .collapsible(false)
                .resizable(false)
                .open(&mut self.show_about)
                .show(ctx, |ui| {
                    ui.label(format!("gfxlab {}", env!("CARGO_PKG_VERSION")));
                    ui.label("An interactive companion to an Advanced Graphics exam: ray\u{2013}sphere intersection, sphere tessellation and interpolating subdivision.");
                });
        }
    }

    /// The layout of the last frame.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// The side panels, sheet and bars drawn in the last frame, by name
    /// (`menu`, `walkthrough`, `topics`, `controls`, `practice`, `side`,
    /// `sheet`), with where they were.
    pub fn panels(&self) -> &[(&'static str, egui::Rect)] {
        &self.panels_drawn
    }

    /// The tab shown in the side panel or sheet, and whether it is open.
    pub fn sheet(&self) -> (Tab, bool) {
        (self.sheets.tab, self.sheets.open(self.layout))
    }

    /// The draggable handles of the topic on screen, as drawn in the frame
    /// `ctx` finished last.
    pub fn handles(&self, ctx: &egui::Context) -> Vec<(String, egui::Pos2)> {
        let last = ctx.cumulative_frame_nr().saturating_sub(1);
        self.current_topic().handles(last)
    }

    /// The handles as drawn in the frame `ctx` is making (after its UI pass).
    pub fn handles_this_frame(&self, ctx: &egui::Context) -> Vec<(String, egui::Pos2)> {
        self.current_topic().handles(ctx.cumulative_frame_nr())
    }
}

/// The practice panel of the topic on screen, scrolling (nothing for a
/// topic without practice).
fn practice_page(practice: &mut [PracticePanel], topic: &mut dyn Topic, ui: &mut egui::Ui) {
    let Some(view) = topic.practises() else {
        return;
    };
    let which = view.practice_topic();
    if let Some(panel) = practice.iter_mut().find(|p| p.topic() == which) {
        egui::ScrollArea::vertical()
            .id_salt("practice scroll")
            .show(ui, |ui| panel.ui(ui, view));
    }
}

/// The controls: the walkthrough of the topic's exam part (unless it is on)
/// above the topic's own controls, scrolling.
fn controls_ui(
    topic: &mut dyn Topic,
    ui: &mut egui::Ui,
    cx: &mut TopicContext<'_>,
    walkthrough_part: Option<Part>,
    start: &mut Option<Part>,
) {
    if let Some(part) = Part::of_topic(topic.id())
        && walkthrough_part != Some(part)
        && ui
            .button(format!("Walkthrough of part ({})", part.id()))
            .on_hover_text("The exam's model answer for this topic, step by step")
            .clicked()
    {
        *start = Some(part);
    }
    egui::ScrollArea::vertical()
        .id_salt("controls scroll")
        .show(ui, |ui| topic.controls_ui(ui, cx));
}
