//! The shell's own parts around the topics: the keys, the menu bar, the
//! topic list, the walkthrough bar and the F1 list of keys.

use egui::RichText;

use super::{GfxApp, TOPIC_KEYS};
use crate::state::display::ProjectorScale;
use crate::theme::ThemeChoice;
use crate::walkthrough::{self, Part};

impl GfxApp {
    pub(super) fn shortcuts(&mut self, ctx: &egui::Context) {
        let open = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::O);
        let quit = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::Q);
        let theme = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::T);
        let copy_link = egui::KeyboardShortcut::new(
            egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
            egui::Key::C,
        );
        if ctx.input_mut(|i| i.consume_shortcut(&copy_link)) {
            self.copy_link(ctx);
        }
        let export = egui::KeyboardShortcut::new(
            egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
            egui::Key::E,
        );
        if ctx.input_mut(|i| i.consume_shortcut(&export)) {
            let open = self.figure_export_open();
            *open = !*open;
        }
        if ctx.input_mut(|i| i.consume_shortcut(&open)) {
            self.start_open_dialog();
        }
        if ctx.input_mut(|i| i.consume_shortcut(&quit)) {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        if ctx.input_mut(|i| i.consume_shortcut(&theme)) {
            self.set_theme(ctx, self.theme.toggled());
        }
        if ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::F1)) {
            self.show_keys = !self.show_keys;
        }
        if ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::F5)) {
            let mut display = self.display.clone();
            display.projector = !display.projector;
            self.set_display(ctx, display);
        }
        let practice = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::P);
        if ctx.input_mut(|i| i.consume_shortcut(&practice)) {
            self.toggle_practice();
        }
        let steps = self
            .walkthrough
            .part
            .and_then(|p| p.walkthrough().ok())
            .map_or(0, |w| w.steps.len());
        if let Some(action) = walkthrough::player::keys(ctx, &self.walkthrough, steps) {
            self.walkthrough_act(ctx, action);
        }
        for (index, key) in TOPIC_KEYS.into_iter().enumerate().take(self.topics.len()) {
            let shortcut = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, key);
            if ctx.input_mut(|i| i.consume_shortcut(&shortcut)) {
                self.current = index;
            }
        }
    }

    /// Whether the Export figure window is open: the desktop's, or the
    /// browser's.
    fn figure_export_open(&mut self) -> &mut bool {
        #[cfg(not(target_arch = "wasm32"))]
        return &mut self.figure_export.open;
        #[cfg(target_arch = "wasm32")]
        &mut self.page_figures.open
    }

    pub(super) fn menu_ui(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui
                    .add(egui::Button::new("Open\u{2026}").shortcut_text("Ctrl+O"))
                    .clicked()
                {
                    self.start_open_dialog();
                }
                if ui
                    .add(egui::Button::new("Copy link").shortcut_text("Ctrl+Shift+C"))
                    .on_hover_text("A link that opens this scene: topic, settings and camera")
                    .clicked()
                {
                    self.copy_link(ui.ctx());
                }
                #[cfg(not(target_arch = "wasm32"))]
                let what = "The window, the view or a diagram as PNG at 1\u{d7}, 2\u{d7} or 4\u{d7}, or a diagram as SVG";
                #[cfg(target_arch = "wasm32")]
                let what = "The window or the view as PNG, or a diagram as SVG, saved as a download";
                if ui
                    .add(egui::Button::new("Export figure\u{2026}").shortcut_text("Ctrl+Shift+E"))
                    .on_hover_text(what)
                    .clicked()
                {
                    *self.figure_export_open() = true;
                }
                ui.menu_button("Built-in meshes", |ui| {
                    for asset in gfxlab_core::assets::ASSETS {
                        if ui.button(asset.title).clicked() {
                            self.open_asset(asset.id);
                        }
                    }
                });
                ui.separator();
                if ui
                    .add(egui::Button::new("Quit").shortcut_text("Ctrl+Q"))
                    .clicked()
                {
                    ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
                }
            });
            ui.menu_button("View", |ui| {
                let ctx = ui.ctx().clone();
                for (theme, label) in [
                    (ThemeChoice::Dark, "Dark theme"),
                    (ThemeChoice::Light, "Light theme"),
                ] {
                    if ui.radio(self.theme == theme, label).clicked() {
                        self.set_theme(&ctx, theme);
                    }
                }
                ui.label(RichText::new("Ctrl+T switches theme").small().weak());
                ui.separator();
                let mut open = self.practice_open;
                if ui
                    .checkbox(&mut open, "Practice panel")
                    .on_hover_text("Exam-style questions for the topic on screen (Ctrl+P)")
                    .changed()
                {
                    self.toggle_practice();
                }
                ui.separator();
                let mut display = self.display.clone();
                ui.checkbox(&mut display.projector, "Projector mode (F5)")
                    .on_hover_text(
                        "The whole UI larger, with thicker lines and high contrast, for a lecture hall",
                    );
                ui.horizontal(|ui| {
                    ui.label("Scale:");
                    for scale in ProjectorScale::ALL {
                        ui.radio_value(&mut display.scale, scale, scale.label());
                    }
                });
                ui.checkbox(&mut display.topic_list, "Topic list")
                    .on_hover_text("Hide it to give the view more room (Ctrl+1 … still switch topics)");
                ui.checkbox(&mut display.controls, "Controls panel")
                    .on_hover_text("Hide it to give the view more room");
                if display != self.display {
                    self.set_display(&ctx, display);
                }
            });
            ui.menu_button("Help", |ui| {
                ui.menu_button("Walkthroughs", |ui| {
                    for part in Part::ALL {
                        if ui
                            .button(walkthrough::player::menu_title(part))
                            .on_hover_text("The exam's model answer, step by step in the live view")
                            .clicked()
                        {
                            let ctx = ui.ctx().clone();
                            self.start_walkthrough(&ctx, part);
                        }
                    }
                });
                if ui
                    .add(egui::Button::new("Keys of this topic").shortcut_text("F1"))
                    .clicked()
                {
                    self.show_keys = true;
                }
                if ui.button("About gfxlab").clicked() {
                    self.show_about = true;
                }
            });
        });
    }

    pub(super) fn topic_list_ui(&mut self, ui: &mut egui::Ui) {
        ui.add_space(4.0);
        ui.label(RichText::new("gfxlab").heading().strong());
        ui.label(RichText::new("Advanced graphics, hands on").small().weak());
        ui.separator();
        ui.label(RichText::new("Topics").strong());
        let mut picked = None;
        for (index, topic) in self.topics.iter().enumerate() {
            let hover = match index {
                0..9 => format!("{}\nCtrl+{}", topic.summary(), index + 1),
                _ => topic.summary().to_owned(),
            };
            let response = ui
                .selectable_label(self.current == index, topic.title())
                .on_hover_text(hover);
            if response.clicked() {
                picked = Some(index);
            }
        }
        if let Some(index) = picked {
            self.current = index;
        }
        if let Some(loading) = &self.loading {
            ui.separator();
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label(format!(
                    "Loading {}",
                    loading
                        .path
                        .file_name()
                        .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
                ));
            });
            if ui.button("Cancel").clicked() {
                self.loading = None;
            }
        }
    }

    /// The walkthrough bar across the top, and the step's highlight.
    pub(super) fn walkthrough_bar(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.bar_drawn = None;
        let Some(walkthrough) = self.walkthrough.part.and_then(|p| p.walkthrough().ok()) else {
            walkthrough::highlight::set(&ctx, None);
            return;
        };
        let highlighted = walkthrough
            .steps
            .get(self.walkthrough.step)
            .and_then(|s| s.highlight)
            .filter(|_| !self.walkthrough.trying);
        walkthrough::highlight::set(&ctx, highlighted);
        let live = self.state();
        let bar = egui::Panel::top("walkthrough").show(ui, |ui| {
            walkthrough::player::bar_ui(ui, walkthrough, &self.walkthrough, &live)
        });
        self.bar_drawn = Some(bar.response.rect);
        if let Some(action) = bar.inner {
            self.walkthrough_act(&ctx, action);
        }
    }

    /// The F1 overlay: every key of the app and of the topic on screen.
    pub(super) fn keys_ui(&mut self, ctx: &egui::Context) {
        const APP: &[(&str, &str)] = &[
            ("F1", "show or hide this list"),
            ("Ctrl+1 \u{2026} Ctrl+4", "choose a topic"),
            ("Ctrl+O", "open a mesh or a rule set"),
            ("Ctrl+Shift+C", "copy a link to this scene"),
            (
                "Ctrl+Shift+E",
                "export a figure: the window, the view or a diagram",
            ),
            ("Ctrl+P", "show or hide the practice panel"),
            ("Ctrl+T", "switch between the dark and light theme"),
            ("F5", "projector mode"),
            ("Ctrl+Q", "quit"),
        ];
        const WALKTHROUGH: &[(&str, &str)] = &[
            ("Right or Page Down", "next step of the walkthrough"),
            ("Left or Page Up", "previous step"),
            ("Esc", "leave the walkthrough, keeping its scene"),
        ];
        let topic = self.current_topic();
        let (title, own) = (topic.title(), topic.shortcuts());
        let walkthrough = self.walkthrough.part.is_some();
        let mut open = true;
        egui::Window::new(format!("Keys \u{b7} {title}"))
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
            .open(&mut open)
            .show(ctx, |ui| {
                let section = |ui: &mut egui::Ui, heading: &str, keys: &[(&str, &str)]| {
                    if keys.is_empty() {
                        return;
                    }
                    ui.strong(heading);
                    egui::Grid::new(heading)
                        .num_columns(2)
                        .striped(true)
                        .show(ui, |ui| {
                            for (key, what) in keys {
                                ui.label(RichText::new(*key).monospace());
                                ui.label(*what);
                                ui.end_row();
                            }
                        });
                    ui.add_space(6.0);
                };
                section(ui, title, own);
                // Every topic has a 3D view.
                section(ui, "3D view", crate::topic::VIEW_SHORTCUTS);
                if walkthrough {
                    section(ui, "Walkthrough", WALKTHROUGH);
                }
                section(ui, "Everywhere", APP);
            });
        if !open {
            self.show_keys = false;
        }
    }
}
