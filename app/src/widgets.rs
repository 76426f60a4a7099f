//! Small drawing helpers shared by the topics' panels.

use egui::Color32;

/// A small coloured square, as a legend key.
pub fn swatch(ui: &mut egui::Ui, color: Color32) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(10.0, 10.0), egui::Sense::hover());
    ui.painter().rect_filled(rect, 2.0, color);
}

/// A striped two-column table of names and values (values in monospace).
pub fn value_grid(ui: &mut egui::Ui, id_salt: &str, rows: &[(&str, String)]) {
    egui::Grid::new(id_salt)
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            for (name, value) in rows {
                ui.label(*name);
                ui.label(egui::RichText::new(value).monospace());
                ui.end_row();
            }
        });
}
