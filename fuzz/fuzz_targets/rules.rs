//! Rule-set files: arbitrary bytes to `RuleSet::from_json`. A file that is
//! accepted must be valid, write out and read back as the same rule set, and
//! give finite effective weights.
#![no_main]

use gfxlab_core::subdivision::{
    DEFAULT_TENSION, RuleSet, TENSION_RANGE, edge_point_weights, face_point_weights,
};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(set) = RuleSet::from_json(text) else {
        return;
    };
    set.validate().expect("an accepted rule set is valid");
    let json = set.to_json();
    let back = RuleSet::from_json(&json)
        .unwrap_or_else(|e| panic!("a written rule set does not read back: {e}\n{json}"));
    assert_eq!(back, set, "the rule set changed on the way through JSON");
    assert_eq!(back.to_json(), json, "writing is not deterministic");
    let _ = set.id();
    let _ = set.worst_sum();
    for (&v, rule) in &set.entries {
        let table = set.rule(v);
        assert_eq!(&table, rule);
        for tension in [TENSION_RANGE.0, DEFAULT_TENSION, TENSION_RANGE.1] {
            for weights in [
                edge_point_weights(rule, tension),
                face_point_weights(rule, tension),
            ] {
                assert_eq!(weights.q.len(), v);
                assert_eq!(weights.r.len(), v);
                assert!(weights.sum().is_finite(), "valence {v}: {weights:?}");
            }
        }
    }
});
