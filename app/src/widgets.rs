//! Small drawing helpers shared by the topics' panels.

use egui::Color32;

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
