//! Running any method on a sequence and scoring it against truth.

use std::time::Instant;

use serde::Serialize;

use crate::error::Result;
use crate::evaluation::metrics::{Scores, score};
use crate::params::ValidParams;
use crate::pipeline::{Reference, analyse, measure_strains, normalise_descriptors};
use crate::progress::{Progress, Silent, Stage};
use crate::segmenter::auto;
use crate::segmenter::baseline::{BaselineOptions, Features, Method};
use crate::segmenter::kernel::KernelParams;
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

impl FeatureKind {
    /// The name on the command line (`--features`) and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            FeatureKind::Strains => "strains",
            FeatureKind::Positions => "positions",
        }
    }

    /// The kind named `name` ([`Self::name`]).
    pub fn parse(name: &str) -> Option<Self> {
        [FeatureKind::Strains, FeatureKind::Positions]
            .into_iter()
            .find(|k| k.name() == name)
    }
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
    /// What the user should know of the run (the descriptors below the rounding floor, a
    /// mesh of rigid parts), as the JSON's `notices`; absent when there is nothing to say.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notices: Vec<String>,
}

/// How a method runs: the paper's parameters, what the baselines see, their options, and the
/// tolerance that merges two-way cuts.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions<'a> {
    /// The paper's parameters (θ1, θ2, strain, δ, matrices); the strain and δ also shape
    /// the baselines' strain features.
    pub params: &'a ValidParams,
    /// What the baselines see of each frame.
    pub features: FeatureKind,
    /// The baselines' parameters.
    pub baselines: BaselineOptions,
    /// The automatic method's settings.
    pub kernel: KernelParams,
    /// Frames within which the two-way cuts merge.
    pub tolerance: usize,
}

/// Runs `method` on `source`.
pub fn run_method(
    method: Method,
    source: &dyn FrameSource,
    reference: &Reference,
    options: &RunOptions<'_>,
) -> Result<MethodRun> {
    let (params, features, tolerance) = (options.params, options.features, options.tolerance);
    let clock = Instant::now();
    let (boundaries, notices) = match method {
        Method::Paper => {
            let analysis = analyse(source, reference, params)?;
            (analysis.boundaries(), analysis.notices)
        }
        Method::Auto => {
            let run = auto::segment(source, reference, params, &options.kernel, &Silent)?;
            (run.found.boundaries, run.notices)
        }
        baseline => {
            let (vectors, notices) = baseline_features(features, source, reference, params)?;
            let boundaries = baseline
                .run_baseline(&vectors, &options.baselines, tolerance)
                .expect("every method but the paper's is a baseline");
            (boundaries, notices)
        }
    };
    Ok(MethodRun {
        method,
        boundaries,
        seconds: clock.elapsed().as_secs_f64(),
        notices,
    })
}

/// What a baseline segments, with the notices of its measurement. The strains are the
/// paper's frame vectors exactly (eq. 1 per kind, after the rounding floor: a mesh that
/// only moves rigidly is one segment, not its rounding cut into pieces); the positions are
/// aligned to the reference, and taken as the reference itself when every aligned vertex
/// lies within the rounding floor of it, relative to the reference's size.
fn baseline_features(
    kind: FeatureKind,
    source: &dyn FrameSource,
    reference: &Reference,
    params: &ValidParams,
) -> Result<(Features, Vec<String>)> {
    match kind {
        FeatureKind::Strains => {
            let (strains, _) = measure_strains(source, reference, params)?;
            let normalised = normalise_descriptors(strains, params);
            Ok((
                Features::from_normalised(&normalised.values),
                normalised.notices,
            ))
        }
        FeatureKind::Positions => {
            let target = match reference {
                Reference::Frame(index) => source.frame(*index)?.into_owned(),
                Reference::Mesh { positions, .. } => positions.clone(),
            };
            let aligned = Features::aligned_positions(source, &target)?;
            Ok(aligned.or_still(&target, params.strain_floor()))
        }
    }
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

/// Runs every method in `methods` and scores it against `truth` (boundaries with 0), within
/// ±`options.tolerance` frames, telling `progress` of each method done ([`Stage::Methods`]).
pub fn evaluate(
    methods: &[Method],
    source: &dyn FrameSource,
    reference: &Reference,
    options: &RunOptions<'_>,
    truth: &[usize],
    progress: &dyn Progress,
) -> Result<Vec<Evaluation>> {
    progress.start(Stage::Methods, methods.len() as u64);
    methods
        .iter()
        .map(|&method| {
            let run = run_method(method, source, reference, options)?;
            let frames = source.frame_count();
            let scores = score(&run.boundaries, truth, frames, options.tolerance);
            progress.advance(1);
            Ok(Evaluation { run, scores })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;
    use crate::progress::record::Recorded;
    use crate::synth::{SynthConfig, creature};

    #[test]
    fn evaluation_reports_each_method_once() {
        let animation = creature(&SynthConfig::default());
        let params = Params::default().validate().unwrap();
        let options = RunOptions {
            params: &params,
            features: FeatureKind::Strains,
            baselines: BaselineOptions::default(),
            kernel: KernelParams::default(),
            tolerance: 3,
        };
        let recorded = Recorded::default();
        let methods = [Method::Paper, Method::Pelt];
        let source = &animation.sequence;
        let results = evaluate(
            &methods,
            source,
            &Reference::default(),
            &options,
            &animation.boundaries,
            &recorded,
        )
        .unwrap();
        assert_eq!(results.len(), 2);
        let stages = recorded.stages.into_inner().unwrap();
        assert_eq!(stages, vec![(Stage::Methods, 2, 2)]);
    }

    /// Regression: the baselines read strains without the rounding floor and positions
    /// whose alignment left rounding, so a mesh that only turns rigidly (or stands still)
    /// was cut into 2–6 pieces of rounding, with no notice. Now every method gives one
    /// segment, and says why.
    #[test]
    fn baselines_give_a_rigidly_moving_mesh_one_segment_and_say_so() {
        let pose = creature(&SynthConfig {
            frames: Some(2),
            triangles: Some(200),
            ..SynthConfig::default()
        })
        .sequence;
        let turning = crate::synth::rigid_motion::turning(&pose.frames()[0], pose.topology(), 60);
        let still = crate::sequence::Sequence::new(
            pose.topology().clone(),
            vec![pose.frames()[0].clone(); 30],
        )
        .unwrap();
        let params = Params::default().validate().unwrap();
        for source in [&turning, &still] {
            for features in [FeatureKind::Strains, FeatureKind::Positions] {
                let options = RunOptions {
                    params: &params,
                    features,
                    baselines: BaselineOptions::default(),
                    kernel: KernelParams::default(),
                    tolerance: 3,
                };
                for method in Method::ALL {
                    let run = run_method(method, source, &Reference::default(), &options).unwrap();
                    let name = method.name();
                    assert_eq!(run.boundaries, vec![0], "{name} on {features:?}");
                    assert_eq!(run.notices.len(), 1, "{name}: {:?}", run.notices);
                    assert!(
                        run.notices[0].starts_with("no deformation"),
                        "{:?}",
                        run.notices
                    );
                }
            }
        }
    }
}
