//! Every walkthrough file reads, with every name in it real.

use super::*;

#[test]
fn every_walkthrough_reads_and_every_step_is_a_valid_scene() {
    for part in Part::ALL {
        let walkthrough = part
            .walkthrough()
            .unwrap_or_else(|e| panic!("part ({}): {e}", part.id()));
        assert!(STEPS.contains(&walkthrough.steps.len()));
        for (i, step) in walkthrough.steps.iter().enumerate() {
            let at = format!("part ({}) step {}", part.id(), i + 1);
            assert_eq!(step.link.state.topic, part.topic(), "{at}");
            assert_eq!(step.link.state.validate(), Ok(()), "{at}");
            let lines = step.formula_lines(&step.link.state);
            assert!(
                !lines.is_empty() || step.highlight.is_some(),
                "{at}: shows no formula and points at nothing"
            );
            assert!(
                lines
                    .iter()
                    .all(|l| !l.starts_with("(The working is not shown")),
                "{at}: {lines:?}"
            );
        }
    }
}
