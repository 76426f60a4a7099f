//! Where the student is in a walkthrough, saved between runs (never part of
//! a link).

use crate::walkthrough::Part;

#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WalkthroughState {
    /// The walkthrough on screen, if any.
    pub part: Option<Part>,
    /// Its step, from 0.
    pub step: usize,
    /// "Try it": the controls are the student's, the step's highlight off.
    pub trying: bool,
}

impl WalkthroughState {
    /// Refuse a step past the end of its walkthrough.
    pub fn validate(&self) -> Result<(), String> {
        let Some(part) = self.part else {
            return Ok(());
        };
        let steps = part.walkthrough().map_or(0, |w| w.steps.len());
        if self.step >= steps {
            return Err(format!(
                "walkthrough ({}) has {steps} steps, not {}",
                part.id(),
                self.step + 1
            ));
        }
        Ok(())
    }
}
