//! One-off: the second pass on another descriptor than the first, development split.
use deformseg::descriptor::Descriptor;
use deformseg::evaluation::corpus::{Split, corpus};
use deformseg::evaluation::metrics::score;
use deformseg::params::Params;
use deformseg::pipeline::{Reference, normalised_descriptors};
use deformseg::progress::Silent;
use deformseg::segmenter::auto;
use deformseg::segmenter::kernel::penalty::Penalty;
use deformseg::segmenter::kernel::{KernelParams, segment};
use rayon::prelude::*;
use std::path::Path;

fn env(name: &str, default: f64) -> f64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn main() {
    let shared = Path::new("/work/shared/data");
    let split = if std::env::var("VAL").is_ok() { Split::Validation } else { Split::Development };
    let second = match std::env::var("SECOND").as_deref() {
        Ok("rotation") => Descriptor::Rotation,
        Ok("strain") => Descriptor::Strain,
        _ => Descriptor::StrainAndRotation,
    };
    let entries: Vec<_> = corpus().into_iter().filter(|e| e.split == split).collect();
    let rows: Vec<_> = entries
        .par_iter()
        .map(|entry| {
            let opened = entry.open(shared).unwrap().unwrap();
            let source = opened.source.as_ref();
            let frames = source.frame_count();
            let params = Params::default().validate().unwrap();
            let shipped = auto::segment(source, &Reference::Frame(0), &params, &KernelParams::default(), &Silent).unwrap();
            let found = if shipped.descriptor != Descriptor::Strain || shipped.found.through_rest {
                shipped.found.boundaries.clone()
            } else {
                let used = Params { descriptor: second, ..Params::default() }.validate().unwrap();
                let values = normalised_descriptors(source, &Reference::Frame(0), &used, &Silent).unwrap().values;
                let base = KernelParams::for_descriptor(second);
                let pass = base.second_pass().unwrap();
                let pass = KernelParams {
                    penalty: Penalty::PerSegment(env("BETA2", match base.off_rest.unwrap().penalty { Penalty::PerSegment(b) => b, _ => 3.0 })),
                    transition_ratio: env("RATIO", base.transition_ratio),
                    ..pass
                };
                segment(&values, &pass).boundaries
            };
            let f1 = score(&found, &opened.truth, frames, 3).f1;
            (entry.family.name().to_owned(), entry.name.clone(), f1)
        })
        .collect();
    let mut families: std::collections::BTreeMap<String, Vec<f64>> = Default::default();
    for (family, name, f1) in &rows {
        if std::env::var("V").is_ok() { println!("{family:<10} {name:<70} {f1:.2}"); }
        families.entry(family.clone()).or_default().push(*f1);
    }
    let mut total = 0.0;
    for (k, v) in &families {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        total += mean;
        print!("{k} {mean:.3}  ");
    }
    println!("mean {:.3}", total / families.len() as f64);
}
