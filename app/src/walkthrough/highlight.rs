//! The control a walkthrough step points at: a ring drawn around it.
//!
//! The step names one of [`TARGETS`]; the panels wrap the matching control
//! in [`section`] (or call [`mark`] with its rect), which draws the ring
//! while that target is the one highlighted.

use egui::{Id, Rect, Stroke};

/// Every control a step can highlight, by topic.
pub const TARGETS: &[&str] = &[
    RAY_PRESETS,
    RAY_SOLVER,
    RAY_SCENE,
    RAY_QUADRATIC,
    RAY_PRECISION,
    SPHERE_METHOD,
    SPHERE_BUDGET,
    SPHERE_STEP,
    SPHERE_MEASURES,
    SPHERE_COMPARISON,
    SUBDIVISION_SCHEME,
    SUBDIVISION_RULES,
    SUBDIVISION_EDITOR,
    SUBDIVISION_SPECTRUM,
];

pub const RAY_PRESETS: &str = "ray.presets";
pub const RAY_SOLVER: &str = "ray.solver";
pub const RAY_SCENE: &str = "ray.scene";
pub const RAY_QUADRATIC: &str = "ray.quadratic";
pub const RAY_PRECISION: &str = "ray.precision";
pub const SPHERE_METHOD: &str = "sphere.method";
pub const SPHERE_BUDGET: &str = "sphere.budget";
pub const SPHERE_STEP: &str = "sphere.step";
pub const SPHERE_MEASURES: &str = "sphere.measures";
pub const SPHERE_COMPARISON: &str = "sphere.comparison";
pub const SUBDIVISION_SCHEME: &str = "subdivision.scheme";
pub const SUBDIVISION_RULES: &str = "subdivision.rules";
pub const SUBDIVISION_EDITOR: &str = "subdivision.editor";
pub const SUBDIVISION_SPECTRUM: &str = "subdivision.spectrum";

/// The ring's colour: the walkthrough bar's accent.
pub const COLOR: egui::Color32 = egui::Color32::from_rgb(255, 200, 60);

fn key() -> Id {
    Id::unique("walkthrough highlight")
}

/// Highlights `target` from now on (`None`: nothing).
pub fn set(ctx: &egui::Context, target: Option<&'static str>) {
    ctx.data_mut(|d| d.insert_temp(key(), target));
}

/// The target highlighted now.
pub fn current(ctx: &egui::Context) -> Option<&'static str> {
    ctx.data(|d| d.get_temp::<Option<&'static str>>(key()).flatten())
}

/// Draws the ring around `rect` when `target` is highlighted.
pub fn mark(ui: &egui::Ui, rect: Rect, target: &str) {
    if current(ui.ctx()) == Some(target) {
        ui.painter().rect_stroke(
            rect.expand(3.0),
            4.0,
            Stroke::new(2.5, COLOR),
            egui::StrokeKind::Outside,
        );
    }
}

/// Lays out `add` as one block and rings it when `target` is highlighted.
pub fn section<R>(ui: &mut egui::Ui, target: &str, add: impl FnOnce(&mut egui::Ui) -> R) -> R {
    let scoped = ui.scope(add);
    mark(ui, scoped.response.rect, target);
    scoped.inner
}
