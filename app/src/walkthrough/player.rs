//! The walkthrough bar: the step's title, text and formula, and Back,
//! Next, Try it and Leave. The shell owns it and carries out what it asks.

use egui::RichText;

use super::{Part, Walkthrough};
use crate::state::AppState;
use crate::state::walkthrough::WalkthroughState;

/// What the student asked for in the bar (or with a key).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Go to this step (from 0) and set up its view.
    Go(usize),
    /// Hand the controls over, staying on the step.
    Try,
    /// Set the step's view up again (after trying).
    Again,
    /// Leave the walkthrough; the view stays as it is.
    Leave,
}

/// The keys of the bar: Right or Page Down for Next, Left or Page Up for
/// Back, Esc to leave. Only while not trying (then the topic's own keys
/// are the student's) and while no text field has the keyboard.
pub fn keys(ctx: &egui::Context, state: &WalkthroughState, steps: usize) -> Option<Action> {
    if state.part.is_none() || ctx.egui_wants_keyboard_input() {
        return None;
    }
    let pressed = |key| ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, key));
    if pressed(egui::Key::Escape) {
        return Some(Action::Leave);
    }
    if state.trying {
        return None;
    }
    if pressed(egui::Key::ArrowRight) || pressed(egui::Key::PageDown) {
        return (state.step + 1 < steps).then_some(Action::Go(state.step + 1));
    }
    if pressed(egui::Key::ArrowLeft) || pressed(egui::Key::PageUp) {
        return state.step.checked_sub(1).map(Action::Go);
    }
    None
}

/// The bar for `walkthrough` at `state`'s step, with the formula for the
/// scene in `live` (what is on screen, so its numbers follow changes).
/// The bar's buttons.
#[derive(Clone, Copy)]
enum Button {
    Back,
    Next,
    Try,
    Leave,
}

/// Below this width the bar's title goes above its buttons.
const NARROW: f32 = 640.0;

pub fn bar_ui(
    ui: &mut egui::Ui,
    walkthrough: &Walkthrough,
    state: &WalkthroughState,
    live: &AppState,
) -> Option<Action> {
    let mut action = None;
    let count = walkthrough.steps.len();
    let Some(step) = walkthrough.steps.get(state.step) else {
        return Some(Action::Leave);
    };
    ui.add_space(4.0);
    let title = RichText::new(format!(
        "Walkthrough ({}) {} \u{b7} step {} of {count}",
        walkthrough.part.id(),
        walkthrough.title,
        state.step + 1
    ))
    .color(super::highlight::COLOR);
    // The buttons in the order they read, left to right.
    let buttons = |ui: &mut egui::Ui, action: &mut Option<Action>, order: &[Button]| {
        for button in order {
            match button {
                Button::Back => {
                    let back = ui.add_enabled(state.step > 0, egui::Button::new("< Back"));
                    if back
                        .on_hover_text("Previous step (Left or Page Up)")
                        .clicked()
                    {
                        *action = state.step.checked_sub(1).map(Action::Go);
                    }
                }
                Button::Next => {
                    let next = ui.add_enabled(state.step + 1 < count, egui::Button::new("Next >"));
                    if next
                        .on_hover_text("Next step (Right or Page Down)")
                        .clicked()
                    {
                        *action = Some(Action::Go(state.step + 1));
                    }
                }
                Button::Try if state.trying => {
                    if ui
                        .button("Set the step up again")
                        .on_hover_text("Back to this step's scene")
                        .clicked()
                    {
                        *action = Some(Action::Again);
                    }
                }
                Button::Try => {
                    if ui
                        .button("Try it")
                        .on_hover_text("The controls are yours; the walkthrough waits on this step")
                        .clicked()
                    {
                        *action = Some(Action::Try);
                    }
                }
                Button::Leave => {
                    if ui
                        .button("Leave")
                        .on_hover_text("Leave the walkthrough; the view stays as it is (Esc)")
                        .clicked()
                    {
                        *action = Some(Action::Leave);
                    }
                }
            }
        }
    };
    if ui.available_width() < NARROW {
        // A phone: the title on its own lines, the buttons under it.
        ui.label(title);
        ui.horizontal_wrapped(|ui| {
            buttons(
                ui,
                &mut action,
                &[Button::Back, Button::Next, Button::Try, Button::Leave],
            );
        });
    } else {
        ui.horizontal(|ui| {
            ui.label(title);
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                buttons(
                    ui,
                    &mut action,
                    &[Button::Leave, Button::Try, Button::Next, Button::Back],
                );
            });
        });
    }
    ui.label(RichText::new(&step.title).heading().strong());
    ui.label(&step.text);
    if let Some(formula) = &step.formula {
        ui.label(RichText::new(formula).monospace().strong());
    }
    for line in step.working_lines(live) {
        ui.label(RichText::new(line).color(ui.visuals().strong_text_color()));
    }
    if state.trying {
        ui.label(
            RichText::new(
                "Trying it: the controls are yours. Next and Back go on with the walkthrough.",
            )
            .italics()
            .weak(),
        );
    }
    ui.add_space(4.0);
    action
}

/// The Help menu's entries, and the button at the top of an exam topic.
pub fn menu_title(part: Part) -> String {
    match part.walkthrough() {
        Ok(walkthrough) => format!("({}) {}", part.id(), walkthrough.title),
        Err(_) => format!("({})", part.id()),
    }
}
