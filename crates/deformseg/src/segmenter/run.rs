//! One call from a sequence to its segmentation, whatever the method: what `deformseg
//! segment` prints, the Python package's `segment` and many sequences at once all go through
//! [`segment`], so they agree by construction.

use crate::error::{Error, Result};
use crate::evaluation::evaluate::{FeatureKind, RunOptions, run_method};
use crate::evaluation::fit_theta::analyse_with_auto_theta1;
use crate::io::summary::Summary;
use crate::params::ValidParams;
use crate::pipeline::{Analysis, Reference, analyse_reporting};
use crate::progress::Progress;
use crate::segmenter::auto;
use crate::segmenter::baseline::{BaselineOptions, Method};
use crate::segmenter::kernel::KernelParams;
use crate::segmenter::paper::algorithm1::Segment;
use crate::sequence::FrameSource;

/// How a segmentation is asked for, beyond the method's parameters.
#[derive(Debug, Clone, Copy)]
pub struct Request<'a> {
    /// The paper's method or a baseline.
    pub method: Method,
    /// θ1, θ2, the descriptor and the path.
    pub params: &'a ValidParams,
    /// For the paper's method: choose θ1 without truth ([`analyse_with_auto_theta1`])
    /// instead of the params' θ1 (needs the dense matrices).
    pub auto_theta1: bool,
    /// The baselines' own options (ignored by the paper's method).
    pub baselines: BaselineOptions,
    /// What the baselines segment: normalised strains or aligned positions.
    pub features: FeatureKind,
    /// The automatic method's settings (ignored by the others).
    pub kernel: KernelParams,
}

/// A segmentation: the JSON document, and for the paper's method everything it computed
/// and the parameters it ran with (θ1 as chosen when it was `auto`).
#[derive(Debug, Clone)]
pub struct Segmentation {
    /// What `deformseg segment --json` prints.
    pub summary: Summary,
    /// The paper's method's analysis (D_f, D_s, ρ, …); `None` for the others.
    pub analysis: Option<Analysis>,
    /// The parameters used.
    pub params: ValidParams,
}

/// Segments `source` as `request` says. Baselines tolerate boundaries within ±3 frames of
/// each other when they deduplicate, as everywhere else.
pub fn segment(
    source: &dyn FrameSource,
    reference: &Reference,
    request: &Request<'_>,
    progress: &dyn Progress,
) -> Result<Segmentation> {
    let params = request.params;
    if request.method == Method::Auto {
        let run = auto::segment(source, reference, params, &request.kernel, progress)?;
        return Ok(Segmentation {
            summary: Summary::from_auto(&run, source, reference, params),
            analysis: None,
            params: *params,
        });
    }
    if request.method != Method::Paper {
        let options = RunOptions {
            params,
            features: request.features,
            baselines: request.baselines,
            kernel: request.kernel,
            tolerance: 3,
        };
        let run = run_method(request.method, source, reference, &options)?;
        let mut summary = Summary::from_boundaries(request.method, &run.boundaries, source, 0);
        summary.notices = run.notices;
        return Ok(Segmentation {
            summary,
            analysis: None,
            params: *params,
        });
    }
    let (analysis, params) = if request.auto_theta1 {
        let (analysis, theta1) = analyse_with_auto_theta1(source, reference, params, progress)?;
        (analysis, params.dense().with_theta1(theta1)?)
    } else {
        (
            analyse_reporting(source, reference, params, progress)?,
            *params,
        )
    };
    Ok(Segmentation {
        summary: Summary::new(&analysis, source, reference, &params),
        analysis: Some(analysis),
        params,
    })
}

/// The paper's matrices (D_f of eq. 2, D_s of eq. 3, on the dense path) of the descriptors an
/// automatic segmentation `summary` was found on, with its segments in place of Algorithm
/// 1's: what its pictures (heatmap, report, matrices) show. ρ and max D_s are the paper's
/// at `params`' θ1, which the automatic method does not use; the pictures leave ρ out. The
/// frames are read again, and the dense matrices are checked against the memory budget
/// before they are.
///
/// ```
/// use deformseg::params::Params;
/// use deformseg::pipeline::Reference;
/// use deformseg::progress::Silent;
/// use deformseg::segmenter::baseline::{BaselineOptions, Method};
/// use deformseg::segmenter::kernel::KernelParams;
/// use deformseg::segmenter::run::{Request, matrices_for_auto, segment};
/// use deformseg::synth::{SynthConfig, creature};
/// use deformseg::evaluation::evaluate::FeatureKind;
/// let sequence = creature(&SynthConfig { frames: Some(120), triangles: Some(200), ..SynthConfig::default() }).sequence;
/// let params = Params::default().validate().unwrap();
/// let request = Request {
///     method: Method::Auto,
///     params: &params,
///     auto_theta1: false,
///     baselines: BaselineOptions::default(),
///     features: FeatureKind::Strains,
///     kernel: KernelParams::default(),
/// };
/// let found = segment(&sequence, &Reference::Frame(0), &request, &Silent).unwrap();
/// let analysis = matrices_for_auto(&sequence, &Reference::Frame(0), &params, &found.summary, &Silent).unwrap();
/// assert_eq!(analysis.segments.len(), found.summary.segments.len());
/// assert_eq!(analysis.frame_dissimilarity.unwrap().size(), 120);
/// ```
pub fn matrices_for_auto(
    source: &dyn FrameSource,
    reference: &Reference,
    params: &ValidParams,
    summary: &Summary,
    progress: &dyn Progress,
) -> Result<Analysis> {
    let auto = summary
        .auto
        .as_ref()
        .ok_or_else(|| Error::InvalidParameter {
            name: "method",
            value: summary.method.name().to_owned(),
            reason: "the matrices of an automatic segmentation need one",
        })?;
    let params = params
        .with_descriptor(auto.descriptor)
        .dense_with_frame_dissimilarity();
    let mut analysis = analyse_reporting(source, reference, &params, progress)?;
    let segments: Vec<Segment> = summary
        .segments
        .iter()
        .map(|s| Segment {
            start: s.start,
            end: s.end,
        })
        .collect();
    analysis.unmerged.clone_from(&segments);
    analysis.segments = segments;
    Ok(analysis)
}
