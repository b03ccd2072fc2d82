//! Running any method on a sequence and scoring it against truth.

use std::time::Instant;

use serde::Serialize;

use crate::baseline::{Features, Method};
use crate::error::Result;
use crate::metrics::{Scores, score};
use crate::normalise::population_std;
use crate::params::ValidParams;
use crate::pipeline::{Reference, analyse, measure_strains};
use crate::sequence::FrameSource;

/// What the baselines see of each frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FeatureKind {
    /// The normalised strains s̄^p of eq. (1), as the paper's method (default).
    #[default]
    Strains,
    /// Vertex positions rigidly aligned to the reference frame.
    Positions,
}

/// One method's result on one sequence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodRun {
    /// The method.
    pub method: Method,
    /// Its boundaries (first frames, starting with 0).
    pub boundaries: Vec<usize>,
    /// Seconds it took, strains included.
    pub seconds: f64,
}

/// Runs `method` on `source`. The paper's method uses `params` (θ1, θ2, strain, δ); the
/// baselines use the normalised strains (or aligned positions) with their default
/// parameters scaled to the sequence, `tolerance` merging the two-way cuts.
pub fn run_method(
    method: Method,
    source: &dyn FrameSource,
    reference: &Reference,
    params: &ValidParams,
    features: FeatureKind,
    tolerance: usize,
) -> Result<MethodRun> {
    let clock = Instant::now();
    let boundaries = match method {
        Method::Paper => analyse(source, reference, params)?.boundaries(),
        baseline => {
            let vectors = match features {
                FeatureKind::Strains => {
                    let (strains, _) = measure_strains(source, reference, params)?;
                    let sigma = params
                        .sigma()
                        .unwrap_or_else(|| population_std(strains.as_slice()));
                    Features::normalised_strains(&strains, sigma)
                }
                FeatureKind::Positions => {
                    let target = match reference {
                        Reference::Frame(index) => source.frame(*index)?.into_owned(),
                        Reference::Mesh { positions, .. } => positions.clone(),
                    };
                    Features::aligned_positions(source, &target)?
                }
            };
            baseline
                .run_baseline(&vectors, tolerance)
                .expect("every method but the paper's is a baseline")
        }
    };
    Ok(MethodRun {
        method,
        boundaries,
        seconds: clock.elapsed().as_secs_f64(),
    })
}

/// A method's run with its scores against truth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// The run.
    #[serde(flatten)]
    pub run: MethodRun,
    /// Its scores.
    pub scores: Scores,
}

/// Runs every method in `methods` and scores it against `truth` (boundaries with 0).
pub fn evaluate(
    methods: &[Method],
    source: &dyn FrameSource,
    reference: &Reference,
    params: &ValidParams,
    features: FeatureKind,
    truth: &[usize],
    tolerance: usize,
) -> Result<Vec<Evaluation>> {
    methods
        .iter()
        .map(|&method| {
            let run = run_method(method, source, reference, params, features, tolerance)?;
            let scores = score(&run.boundaries, truth, source.frame_count(), tolerance);
            Ok(Evaluation { run, scores })
        })
        .collect()
}
