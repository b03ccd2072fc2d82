//! Baselines to compare the paper's method with, on the same per-frame vectors.
//!
//! - [`pca`]: the PCA segmentation of Barbič et al. (2004), with the mesh's triangles as
//!   the primitives, as the paper applies it;
//! - [`ppca`]: Barbič et al.'s probabilistic-PCA variant;
//! - [`both_ways`]: PCA forwards and backwards, the cuts united (Lin et al. 2011);
//! - [`pelt`]: PELT change-point detection with a piecewise-constant-mean cost, the general
//!   method a user might pick instead.
//!
//! Every method returns boundaries: sorted first frames of segments, starting with 0.

pub mod both_ways;
pub mod features;
pub mod pca;
pub mod pelt;
pub mod ppca;
pub mod window;

pub use features::Features;

/// The segmentation methods `deformseg` offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The paper: Algorithm 1 on D_s.
    Paper,
    /// Barbič et al.'s PCA.
    Pca,
    /// Barbič et al.'s probabilistic PCA.
    Ppca,
    /// PCA forwards and backwards (Lin et al.).
    PcaBoth,
    /// PELT with an L2 cost and a BIC penalty.
    Pelt,
}

impl Method {
    /// Every method, in the order tables list them.
    pub const ALL: [Method; 5] = [
        Method::Paper,
        Method::Pca,
        Method::Ppca,
        Method::PcaBoth,
        Method::Pelt,
    ];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Method::Paper => "paper",
            Method::Pca => "pca",
            Method::Ppca => "ppca",
            Method::PcaBoth => "pca-both",
            Method::Pelt => "pelt",
        }
    }

    /// Runs a baseline (not [`Method::Paper`], which needs the pipeline) with its default
    /// parameters scaled to the sequence, `tolerance` frames merging the two-way cuts.
    pub fn run_baseline(self, features: &Features, tolerance: usize) -> Option<Vec<usize>> {
        let frames = features.frames();
        Some(match self {
            Method::Paper => return None,
            Method::Pca => pca::segment(features, &pca::PcaParams::scaled(frames)),
            Method::Ppca => ppca::segment(features, &ppca::PpcaParams::scaled(frames)),
            Method::PcaBoth => {
                both_ways::segment(features, &pca::PcaParams::scaled(frames), tolerance)
            }
            Method::Pelt => pelt::segment(features, None),
        })
    }
}
