//! The corpus study chooses its parameters on the development split only.

use deformseg::evaluation::corpus::{Entry, Family, Generator, Split, corpus};
use deformseg::evaluation::study::run_on;
use deformseg::progress::Silent;
use std::path::Path;

/// Short creatures of `split` (24 or 30 fps), the first `count`.
fn short_creatures(split: Split, count: usize) -> Vec<Entry> {
    corpus()
        .into_iter()
        .filter(|e| e.split == split && e.family == Family::Creatures)
        .filter(|e| matches!(&e.generator, Generator::Creature(c) if c.frame_rate <= 30.0))
        .take(count)
        .collect()
}

#[test]
fn validation_sequences_never_change_what_is_learned() {
    let development = short_creatures(Split::Development, 2);
    let validation = short_creatures(Split::Validation, 2);
    let none = Path::new("/nonexistent");
    let with_first: Vec<Entry> = development
        .iter()
        .cloned()
        .chain([validation[0].clone()])
        .collect();
    let with_second: Vec<Entry> = development
        .iter()
        .cloned()
        .chain([validation[1].clone()])
        .collect();
    let a = run_on(&with_first, none, 3, &Silent).unwrap();
    let b = run_on(&with_second, none, 3, &Silent).unwrap();
    assert_eq!(a.learned, b.learned);
    assert_eq!(a.penalty_models, b.penalty_models);
    // The labels carry what was learned (θ1, β, the consensus's persistence).
    let labels = |s: &deformseg::evaluation::study::Study| -> Vec<String> {
        s.candidates.iter().map(|c| c.label.clone()).collect()
    };
    assert_eq!(labels(&a), labels(&b));
    assert!(labels(&a).iter().any(|l| l.contains("interval regression")));
    assert!(labels(&a).iter().any(|l| l.contains("consensus")));
    // Every candidate is measured on both splits, and the shipped method is among them.
    let shipped = a
        .candidates
        .iter()
        .find(|c| c.label == "auto, as shipped")
        .expect("the shipped method is a candidate");
    assert!(shipped.mean(Split::Validation, Family::Creatures).is_some());
    assert!(
        shipped
            .mean(Split::Development, Family::Creatures)
            .is_some()
    );
    assert!(a.to_markdown().contains("### validation"));
}
