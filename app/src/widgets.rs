//! Small drawing helpers shared by the topics' panels.

use egui::Color32;

/// A small coloured square, as a legend key.
pub fn swatch(ui: &mut egui::Ui, color: Color32) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(10.0, 10.0), egui::Sense::hover());
    ui.painter().rect_filled(rect, 2.0, color);
}
