//! Dismissable notices: errors and information in plain words, shown over the
//! central view. Showing one never changes the user's work.

use egui::{Color32, RichText};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    Info,
    Error,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Notice {
    pub level: Level,
    pub text: String,
}

/// The notices currently shown, oldest first.
#[derive(Default)]
pub struct Notices {
    list: Vec<Notice>,
}

/// Never show more than this many at once; the oldest go first.
const MAX_NOTICES: usize = 5;

impl Notices {
    pub fn error(&mut self, text: impl Into<String>) {
        self.push(Level::Error, text.into());
    }

    pub fn info(&mut self, text: impl Into<String>) {
        self.push(Level::Info, text.into());
    }

    /// What a piece of work said: its message as information, or why it
    /// failed as an error.
    pub fn report(&mut self, said: Result<String, String>) {
        match said {
            Ok(message) => self.info(message),
            Err(problem) => self.error(problem),
        }
    }

    fn push(&mut self, level: Level, text: String) {
        // The same message twice in a row is shown once.
        if self.list.last().is_some_and(|n| n.text == text) {
            return;
        }
        self.list.push(Notice { level, text });
        if self.list.len() > MAX_NOTICES {
            self.list.remove(0);
        }
    }

    pub fn list(&self) -> &[Notice] {
        &self.list
    }

    pub fn clear(&mut self) {
        self.list.clear();
    }

    /// Draw the notices as a stack of cards at the top of `ui`; each has a
    /// Dismiss button. Esc dismisses the newest.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        if self.list.is_empty() {
            return;
        }
        if !ui.ctx().egui_wants_keyboard_input() && ui.input(|i| i.key_pressed(egui::Key::Escape)) {
            self.list.pop();
        }
        let mut dismissed = None;
        for (index, notice) in self.list.iter().enumerate() {
            let (fill, stroke, title) = match notice.level {
                Level::Error => (
                    Color32::from_rgb(90, 28, 28),
                    Color32::from_rgb(220, 90, 90),
                    "Problem",
                ),
                Level::Info => (
                    Color32::from_rgb(28, 52, 84),
                    Color32::from_rgb(100, 150, 220),
                    "Note",
                ),
            };
            egui::Frame::new()
                .fill(fill)
                .stroke(egui::Stroke::new(1.0, stroke))
                .corner_radius(4.0)
                .inner_margin(8.0)
                .show(ui, |ui| {
                    ui.set_width(ui.available_width());
                    ui.horizontal(|ui| {
                        ui.label(RichText::new(title).strong().color(Color32::WHITE));
                        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                            if ui.button("Dismiss").clicked() {
                                dismissed = Some(index);
                            }
                        });
                    });
                    ui.label(RichText::new(&notice.text).color(Color32::WHITE));
                });
        }
        if let Some(index) = dismissed {
            self.list.remove(index);
        }
    }
}
/// A subdivision error in plain words.
pub fn plain(error: &gfxlab_core::subdivision::SubdivisionError) -> String {
    match error {
        gfxlab_core::subdivision::SubdivisionError::Topology(t) => {
            format!("This mesh cannot be subdivided: {t}.")
        }
        other => {
            let mut s = other.to_string();
            if let Some(first) = s.get_mut(0..1) {
                first.make_ascii_uppercase();
            }
            format!("{s}.")
        }
    }
}
