//! Small drawing helpers shared by the topics' panels.

use egui::Color32;

/// A button in small text: as small as its text on a desktop, as tall as
/// the layout's controls where it asks for taller ones (a fingertip's in
/// the compact layout).
pub fn small_button(ui: &mut egui::Ui, text: &str) -> egui::Response {
    let tall = ui.spacing().interact_size.y;
    let button = egui::Button::new(text).small();
    if tall > egui::style::Spacing::default().interact_size.y {
        ui.add(button.min_size(egui::vec2(0.0, tall)))
    } else {
        ui.add(button)
    }
}

/// A small coloured square, as a legend key.
pub fn swatch(ui: &mut egui::Ui, color: Color32) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(10.0, 10.0), egui::Sense::hover());
    ui.painter().rect_filled(rect, 2.0, color);
}

/// A striped two-column table of names and values (values in monospace).
pub fn value_grid(ui: &mut egui::Ui, id_salt: &str, rows: &[(&str, String)]) {
    let rows: Vec<(&str, String, &str)> = rows
        .iter()
        .map(|(name, value)| (*name, value.clone(), ""))
        .collect();
    explained_grid(ui, id_salt, &rows);
}

/// [`value_grid`] with each row's definition shown on hover (none where
/// it is empty).
pub fn explained_grid(ui: &mut egui::Ui, id_salt: &str, rows: &[(&str, String, &str)]) {
    egui::Grid::new(id_salt)
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            for (name, value, meaning) in rows {
                let name = ui.label(*name);
                let value = ui.label(egui::RichText::new(value).monospace());
                if !meaning.is_empty() {
                    name.on_hover_text(*meaning);
                    value.on_hover_text(*meaning);
                }
                ui.end_row();
            }
        });
}

/// A painted part of a custom view (a handle, a marked value) as its own
/// node for screen readers, under `id`: its role, what it says ("eye E (0,
/// 0, −5)") and where it is on screen.
pub fn accessible_part(
    ui: &egui::Ui,
    id: egui::Id,
    role: egui::accesskit::Role,
    label: &str,
    rect: egui::Rect,
) {
    ui.ctx().accesskit_node_builder(id, |node| {
        node.set_role(role);
        node.set_label(label);
        node.set_bounds(egui::accesskit::Rect {
            x0: f64::from(rect.min.x),
            y0: f64::from(rect.min.y),
            x1: f64::from(rect.max.x),
            y1: f64::from(rect.max.y),
        });
    });
}

/// A plot at least this wide and tall (points) keeps its legend inside;
/// a smaller one folds it into a [`plot_key`] beside its title, so the
/// legend (about 125 × 110 for five entries) never covers most of the
/// curve: Practice open on a 1366×768 screen leaves the ray topic's f(t)
/// plot about 570 × 170, where it covered the left third; at 1280×720
/// without Practice the plot is about 800 wide and keeps its legend.
pub const LEGEND_ROOM: egui::Vec2 = egui::vec2(640.0, 140.0);

/// Whether a plot filling `size` has room for a legend inside it.
pub fn legend_fits(size: egui::Vec2) -> bool {
    size.x >= LEGEND_ROOM.x && size.y >= LEGEND_ROOM.y
}

/// How a key entry is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyMark {
    /// A solid line.
    Line,
    /// A dashed line.
    Dashed,
    /// A dot (points).
    Dot,
}

impl KeyMark {
    /// The mark as text (glyphs every UI font has).
    fn glyph(self) -> &'static str {
        match self {
            KeyMark::Line => "\u{2014}",
            KeyMark::Dashed => "- -",
            KeyMark::Dot => "\u{2022}",
        }
    }
}

/// A plot's legend folded into one wrapped row of marks and names after
/// the plot's `title` (so the key costs the plot no height where the row
/// has room). Each entry is one label, the mark in its colour, so an
/// entry moves to the next line whole and a screen reader reads it.
pub fn plot_key(ui: &mut egui::Ui, title: egui::RichText, entries: &[(Color32, KeyMark, &str)]) {
    ui.horizontal_wrapped(|ui| {
        ui.label(title);
        ui.add_space(8.0);
        let font = egui::TextStyle::Body.resolve(ui.style());
        let text = ui.visuals().text_color();
        for &(color, mark, name) in entries {
            let mut job = egui::text::LayoutJob::default();
            job.append(
                mark.glyph(),
                0.0,
                egui::TextFormat::simple(font.clone(), color),
            );
            job.append(
                &format!(" {name}"),
                0.0,
                egui::TextFormat::simple(font.clone(), text),
            );
            ui.add(egui::Label::new(job).wrap_mode(egui::TextWrapMode::Extend));
            ui.add_space(6.0);
        }
    });
}
