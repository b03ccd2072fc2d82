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

/// The first window of Barbič's methods scaled to M frames: M/7 (the paper used 7 for its
/// 51-frame Camel), within Barbič's 240 frames and at least 4.
pub fn scaled_initial(frames: usize) -> usize {
    (frames / 7).clamp(4, 240)
}

/// The segmentation methods `deformseg` offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The paper: Algorithm 1 on D_s.
    Paper,
    /// Kernel change-point detection with the slope heuristic: no per-sequence parameter.
    Auto,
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
    pub const ALL: [Method; 6] = [
        Method::Paper,
        Method::Auto,
        Method::Pca,
        Method::Ppca,
        Method::PcaBoth,
        Method::Pelt,
    ];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Method::Paper => "paper",
            Method::Auto => "auto",
            Method::Pca => "pca",
            Method::Ppca => "ppca",
            Method::PcaBoth => "pca-both",
            Method::Pelt => "pelt",
        }
    }

    /// The method named `name` ([`Self::name`]).
    ///
    /// ```
    /// use deformseg::segmenter::baseline::Method;
    /// assert_eq!(Method::parse("pca-both"), Some(Method::PcaBoth));
    /// assert_eq!(Method::parse("kmeans"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Method> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Runs a baseline (not [`Method::Paper`] nor [`Method::Auto`], which need the
    /// pipeline's descriptors) with `options`
    /// (defaults scaled to the sequence where unset), `tolerance` frames merging the two-way
    /// cuts. Frames that are all equal are one segment: each baseline's test compares
    /// quantities that are then rounding alone (a window's centred values, its eigenvalues),
    /// which would cut them anywhere.
    pub fn run_baseline(
        self,
        features: &Features,
        options: &BaselineOptions,
        tolerance: usize,
    ) -> Option<Vec<usize>> {
        let frames = features.frames();
        Some(match self {
            Method::Paper | Method::Auto => return None,
            _ if features.frames_are_equal() => vec![0],
            Method::Pca => pca::segment(features, &options.pca(frames)),
            Method::Ppca => ppca::segment(features, &options.ppca(frames)),
            Method::PcaBoth => both_ways::segment(features, &options.pca(frames), tolerance),
            Method::Pelt => pelt::segment(features, options.pelt_penalty),
        })
    }
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> crate::Error {
    crate::Error::InvalidParameter {
        name,
        value: value.to_string(),
        reason,
    }
}

/// The baselines' parameters; each one left `None` takes its default scaled to the sequence
/// ([`pca::PcaParams::scaled`], [`ppca::PpcaParams::scaled`], BIC for PELT). Serialised as
/// given, `null` where unset (`segment-many` records them in its settings).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct BaselineOptions {
    /// PCA: k, frames of the initial fit.
    pub pca_initial: Option<usize>,
    /// PCA: ℓ, lag of the error's derivative.
    pub pca_lag: Option<usize>,
    /// PCA: τ, energy of the kept components.
    pub pca_energy: Option<f64>,
    /// PCA: k_σ, the cut threshold in standard deviations.
    pub pca_deviations: Option<f64>,
    /// PPCA: K0, the first window.
    pub ppca_initial: Option<usize>,
    /// PPCA: T, frames ahead.
    pub ppca_ahead: Option<usize>,
    /// PPCA: Δ, step of K.
    pub ppca_step: Option<usize>,
    /// PPCA: τ.
    pub ppca_energy: Option<f64>,
    /// PPCA: how far past K0 the window may grow from one start.
    pub ppca_horizon: Option<usize>,
    /// PELT: the penalty β per segment.
    pub pelt_penalty: Option<f64>,
}

impl BaselineOptions {
    /// Checks every value given: energies τ in (0, 1], k_σ and β finite and > 0 (a NaN or a
    /// negative one would silently give nonsense segments), and the counts of frames at
    /// least what their method needs (k and K0 two frames, ℓ, T and Δ one).
    ///
    /// ```
    /// use deformseg::segmenter::baseline::BaselineOptions;
    /// let bad = BaselineOptions { pelt_penalty: Some(f64::NAN), ..Default::default() };
    /// assert!(bad.validate().is_err());
    /// assert!(BaselineOptions::default().validate().is_ok());
    /// ```
    pub fn validate(&self) -> crate::Result<()> {
        let positive = [
            (
                "pca-deviations",
                self.pca_deviations,
                "k_σ must be finite and > 0",
            ),
            (
                "pelt-penalty",
                self.pelt_penalty,
                "β must be finite and > 0",
            ),
        ];
        for (name, value, reason) in positive {
            if let Some(v) = value.filter(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(invalid(name, v, reason));
            }
        }
        // Counts of frames each method needs at least (a PCA of two frames, a lag of one):
        // smaller ones were raised to these in silence before session 35.
        let counts = [
            (
                "pca-initial",
                self.pca_initial,
                2,
                "k must be at least 2 frames",
            ),
            ("pca-lag", self.pca_lag, 1, "ℓ must be at least 1 frame"),
            (
                "ppca-initial",
                self.ppca_initial,
                2,
                "K0 must be at least 2 frames",
            ),
            (
                "ppca-ahead",
                self.ppca_ahead,
                1,
                "T must be at least 1 frame",
            ),
            ("ppca-step", self.ppca_step, 1, "Δ must be at least 1 frame"),
        ];
        for (name, value, least, reason) in counts {
            if let Some(v) = value.filter(|&v| v < least) {
                return Err(invalid(name, v as f64, reason));
            }
        }
        let energies = [
            ("pca-energy", self.pca_energy),
            ("ppca-energy", self.ppca_energy),
        ];
        for (name, value) in energies {
            if let Some(v) = value.filter(|v| !(*v > 0.0 && *v <= 1.0)) {
                return Err(invalid(name, v, "τ must be in (0, 1]"));
            }
        }
        Ok(())
    }

    /// The first option given that `method` does not read, with the methods that do:
    /// `("pca-initial", "pca and pca-both")` for PCA's k given to PELT, which would ignore it
    /// in silence. `None` when every option given is `method`'s.
    ///
    /// ```
    /// use deformseg::segmenter::baseline::{BaselineOptions, Method};
    /// let options = BaselineOptions { pca_initial: Some(20), ..Default::default() };
    /// assert_eq!(options.unused_by(Method::Pelt), Some(("pca-initial", "pca and pca-both")));
    /// assert_eq!(options.unused_by(Method::PcaBoth), None);
    /// ```
    pub fn unused_by(&self, method: Method) -> Option<(&'static str, &'static str)> {
        let pca = ("pca and pca-both", &[Method::Pca, Method::PcaBoth][..]);
        let ppca = ("ppca", &[Method::Ppca][..]);
        let pelt = ("pelt", &[Method::Pelt][..]);
        [
            ("pca-initial", self.pca_initial.is_some(), pca),
            ("pca-lag", self.pca_lag.is_some(), pca),
            ("pca-energy", self.pca_energy.is_some(), pca),
            ("pca-deviations", self.pca_deviations.is_some(), pca),
            ("ppca-initial", self.ppca_initial.is_some(), ppca),
            ("ppca-ahead", self.ppca_ahead.is_some(), ppca),
            ("ppca-step", self.ppca_step.is_some(), ppca),
            ("ppca-energy", self.ppca_energy.is_some(), ppca),
            ("ppca-horizon", self.ppca_horizon.is_some(), ppca),
            ("pelt-penalty", self.pelt_penalty.is_some(), pelt),
        ]
        .into_iter()
        .find(|(_, given, (_, readers))| *given && !readers.contains(&method))
        .map(|(option, _, (readers, _))| (option, readers))
    }

    /// PCA parameters for M frames: the defaults for the first window, overridden where set.
    pub fn pca(&self, frames: usize) -> pca::PcaParams {
        let initial = self.pca_initial.unwrap_or(scaled_initial(frames)).max(2);
        let defaults = pca::PcaParams::with_initial(initial);
        pca::PcaParams {
            initial,
            lag: self.pca_lag.unwrap_or(defaults.lag).max(1),
            energy: self.pca_energy.unwrap_or(defaults.energy),
            deviations: self.pca_deviations.unwrap_or(defaults.deviations),
        }
    }

    /// PPCA parameters for M frames: the defaults for the first window, overridden where set.
    pub fn ppca(&self, frames: usize) -> ppca::PpcaParams {
        let initial = self.ppca_initial.unwrap_or(scaled_initial(frames)).max(2);
        let defaults = ppca::PpcaParams::with_initial(initial);
        ppca::PpcaParams {
            initial,
            ahead: self.ppca_ahead.unwrap_or(defaults.ahead).max(1),
            step: self.ppca_step.unwrap_or(defaults.step).max(1),
            energy: self.ppca_energy.unwrap_or(defaults.energy),
            horizon: self.ppca_horizon.unwrap_or(defaults.horizon),
        }
    }
}
