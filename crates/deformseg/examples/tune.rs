use deformseg::{
    params::Params,
    pipeline::{Reference, analyse},
    synth,
};
fn main() {
    let theta1: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.8);
    for seed in 1..=40u64 {
        let c = synth::creature(&synth::SynthConfig {
            seed,
            ..Default::default()
        });
        let p = Params {
            theta1,
            ..Params::default()
        }
        .validate()
        .unwrap();
        let a = analyse(&c.sequence, &Reference::Frame(0), &p).unwrap();
        let found = a.boundaries();
        let ok = c
            .boundaries
            .iter()
            .all(|t| found.iter().any(|f| (*f as i64 - *t as i64).abs() <= 3));
        let labels: Vec<_> = c
            .actions
            .iter()
            .map(|a| a.label.split(' ').next().unwrap().to_string())
            .collect();
        println!(
            "seed {seed} ok={ok} truth {:?}\n        found {:?} unmerged {:?} {:?}",
            c.boundaries,
            found,
            a.unmerged.len(),
            labels
        );
    }
}
