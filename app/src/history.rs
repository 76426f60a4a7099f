//! Undo/redo of a topic's edits: snapshots of its (small) model.

/// Snapshots before each edit; redo is cleared by a new edit.
#[derive(Clone, Debug)]
pub struct History<T> {
    undo: Vec<T>,
    redo: Vec<T>,
}

impl<T> Default for History<T> {
    fn default() -> Self {
        Self {
            undo: Vec::new(),
            redo: Vec::new(),
        }
    }
}

/// Older snapshots beyond this many are forgotten.
const LIMIT: usize = 200;

impl<T: Clone + PartialEq> History<T> {
    /// Record `before` as the state an edit started from.
    pub fn record(&mut self, before: &T) {
        if self.undo.last() == Some(before) {
            return;
        }
        self.undo.push(before.clone());
        if self.undo.len() > LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Step back: returns the state to show, given the current one.
    pub fn undo(&mut self, current: &T) -> Option<T> {
        let previous = self.undo.pop()?;
        self.redo.push(current.clone());
        Some(previous)
    }

    pub fn redo(&mut self, current: &T) -> Option<T> {
        let next = self.redo.pop()?;
        self.undo.push(current.clone());
        Some(next)
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Apply Ctrl+Z / Ctrl+Shift+Z (and Ctrl+Y) to `value`; true when it changed.
    pub fn handle_shortcuts(&mut self, ctx: &egui::Context, value: &mut T) -> bool {
        if ctx.egui_wants_keyboard_input() {
            return false;
        }
        let redo_keys = [
            egui::KeyboardShortcut::new(
                egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
                egui::Key::Z,
            ),
            egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::Y),
        ];
        let undo_key = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::Z);
        // Redo first: Ctrl+Shift+Z also matches a plain Ctrl+Z check.
        if redo_keys
            .iter()
            .any(|k| ctx.input_mut(|i| i.consume_shortcut(k)))
        {
            if let Some(next) = self.redo(value) {
                *value = next;
                return true;
            }
            return false;
        }
        if ctx.input_mut(|i| i.consume_shortcut(&undo_key))
            && let Some(previous) = self.undo(value)
        {
            *value = previous;
            return true;
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undo_and_redo_walk_the_edits() {
        let mut history = History::default();
        let mut value = 1;
        for next in [2, 3, 4] {
            history.record(&value);
            value = next;
        }
        assert_eq!(history.undo(&value), Some(3));
        value = 3;
        assert_eq!(history.undo(&value), Some(2));
        value = 2;
        assert_eq!(history.redo(&value), Some(3));
        value = 3;
        // A new edit drops the redo branch.
        history.record(&value);
        value = 10;
        assert!(!history.can_redo());
        assert_eq!(history.undo(&value), Some(3));
        assert_eq!(history.undo(&3), Some(2));
        assert_eq!(history.undo(&2), Some(1));
        assert_eq!(history.undo(&1), None);
    }
}
