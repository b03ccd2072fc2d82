//! The method's parameters, checked once: [`Params`] is what a user asks for,
//! [`ValidParams`] what the algorithm runs with and never rechecks.

pub mod byte_size;

use crate::descriptor::Descriptor;
use crate::descriptor::strain::StrainMeasure;
use crate::error::{Error, Result};

/// θ1 of the paper's Table 1 for its mesh sequences, and this tool's default.
pub const DEFAULT_THETA1: f64 = 0.8;
/// θ2 of the paper (§3.2).
pub const DEFAULT_THETA2: f64 = 0.02;

/// Parameters as given, not yet checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// θ1: ρ = θ1 · max D_s. Valid in (0, 1].
    pub theta1: f64,
    /// θ2: segments shorter than θ2 · M frames are merged. Valid in [0, 1].
    pub theta2: f64,
    /// What is measured per triangle: the paper's strain (default), the rotation, or both.
    pub descriptor: Descriptor,
    /// The per-triangle strain scalar.
    pub strain: StrainMeasure,
    /// δ of eq. (1) fixed by hand (finite, > 0); `None` to use the standard deviation of the
    /// sequence's strains.
    pub sigma: Option<f64>,
    /// Dense M × M matrices, the band around the diagonal, or whichever fits the budget.
    pub matrices: MatrixPath,
    /// Bytes the dense matrices ([`ValidParams::dense_bytes`]: about 4·M(M + 256) for their
    /// upper triangles, twice that with D_f kept) may take before `Auto` picks the band.
    /// Must be > 0.
    pub memory_budget: u64,
    /// Whether [`crate::pipeline::Analysis`] keeps the raw strains (M × N `f32`); off by
    /// default. Without them, eq. (1) runs in place on the one strain buffer, so a long
    /// sequence needs half the memory.
    pub keep_strains: bool,
    /// Whether [`crate::pipeline::Analysis`] keeps D_f (eq. 2, M × M) on the dense path; off
    /// by default. Without it, D_s (eq. 3) is written over D_f's storage
    /// ([`crate::dissimilarity::within_segment::within_segment_in_place`]), so the dense path
    /// holds one M × M matrix (its upper triangle, about 4·M(M + 256) bytes) instead of two.
    /// The pictures need it.
    pub keep_frame_dissimilarity: bool,
    /// Strains whose absolute values all stay below this are rounding, not deformation
    /// (a mesh that only moves rigidly): eq. (1) would divide that noise by its own tiny
    /// δ and make segments of it, so the sequence is one segment instead, with a notice.
    /// [`STRAIN_FLOOR`] for `f64` positions, [`STRAIN_FLOOR_F32`] for `f32` ones. Finite,
    /// ≥ 0; 0 turns the check off.
    pub strain_floor: f64,
}

/// The strain that rounding explains for `f64` positions: a rigid rotation computed in
/// `f64` gives strains of ≈ 1e-16 (units in the last place of the edge vectors), so 1e-9
/// leaves a margin of 10⁷ and is still far below any visible deformation (0.1 % is 1e-3).
pub const STRAIN_FLOOR: f64 = 1e-9;

/// The same for positions stored as `f32` (PC2, MDD, float32 arrays): each coordinate
/// holds ≈ 6e-8 relative, so a rigid motion reads back with strains of ≈ 1e-7.
pub const STRAIN_FLOOR_F32: f64 = 1e-5;

/// How D_f and D_s are computed and kept. Both paths give identical segments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MatrixPath {
    /// Dense when the dense matrices ([`ValidParams::dense_bytes`]) fit the memory budget,
    /// banded otherwise.
    #[default]
    Auto,
    /// The full M × M matrices (needed to draw them).
    Dense,
    /// Only what Algorithm 1 needs of the band below ρ: memory ∝ M, whatever the reach.
    Banded,
}

impl MatrixPath {
    /// The name on the command line (`--compute`): `auto`, `dense` or `banded`.
    pub fn name(self) -> &'static str {
        match self {
            MatrixPath::Auto => "auto",
            MatrixPath::Dense => "dense",
            MatrixPath::Banded => "banded",
        }
    }

    /// The path named `name` ([`Self::name`]).
    ///
    /// ```
    /// use deformseg::params::MatrixPath;
    /// assert_eq!(MatrixPath::parse("banded"), Some(MatrixPath::Banded));
    /// assert_eq!(MatrixPath::parse("sparse"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Self> {
        [MatrixPath::Auto, MatrixPath::Dense, MatrixPath::Banded]
            .into_iter()
            .find(|p| p.name() == name)
    }
}

/// A quarter of the machine's memory (from /proc/meminfo), or 4 GiB where that is unknown.
pub fn default_memory_budget() -> u64 {
    machine_memory().map_or(4 << 30, |bytes| bytes / 4)
}

/// Refuses work of `bytes` bytes over `budget` bytes: `what` names it, `hint` says what
/// would fit. What [`ValidParams::check_memory`] does with the user's budget, for the
/// readers and writers that have no parameters (with [`default_memory_budget`]).
///
/// ```
/// use deformseg::params::check_within;
/// assert!(check_within(100, "a test", 100, "less").is_ok());
/// assert!(check_within(100, "a test", 101, "less").is_err());
/// ```
pub fn check_within(
    budget: u64,
    what: impl Into<String>,
    bytes: u128,
    hint: &'static str,
) -> Result<()> {
    if bytes <= u128::from(budget) {
        return Ok(());
    }
    Err(Error::OverMemoryBudget {
        what: what.into(),
        needed: u64::try_from(bytes).unwrap_or(u64::MAX),
        budget,
        hint,
    })
}

/// The machine's memory in bytes (MemTotal of /proc/meminfo), where it is known.
pub fn machine_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

impl Default for Params {
    fn default() -> Self {
        Self {
            theta1: DEFAULT_THETA1,
            theta2: DEFAULT_THETA2,
            descriptor: Descriptor::Strain,
            strain: StrainMeasure::Principal,
            sigma: None,
            matrices: MatrixPath::Auto,
            memory_budget: default_memory_budget(),
            keep_strains: false,
            keep_frame_dissimilarity: false,
            strain_floor: STRAIN_FLOOR,
        }
    }
}

/// Parameters that passed [`Params::validate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidParams(Params);

impl Params {
    /// Checks every parameter once.
    ///
    /// ```
    /// use deformseg::params::Params;
    /// assert!(Params { theta1: 0.0, ..Params::default() }.validate().is_err());
    /// assert!(Params { theta1: 1.0, ..Params::default() }.validate().is_ok());
    /// ```
    pub fn validate(self) -> Result<ValidParams> {
        if !(self.theta1 > 0.0 && self.theta1 <= 1.0) {
            return Err(invalid("theta1", self.theta1, "θ1 must be in (0, 1]"));
        }
        if !(0.0..=1.0).contains(&self.theta2) {
            return Err(invalid("theta2", self.theta2, "θ2 must be in [0, 1]"));
        }
        if let Some(sigma) = self.sigma {
            if !(sigma.is_finite() && sigma > 0.0) {
                return Err(invalid("sigma", sigma, "δ must be finite and > 0"));
            }
        }
        if !(self.strain_floor.is_finite() && self.strain_floor >= 0.0) {
            return Err(invalid(
                "strain-floor",
                self.strain_floor,
                "the strain floor must be finite and ≥ 0",
            ));
        }
        if self.memory_budget == 0 {
            return Err(Error::InvalidParameter {
                name: "memory-budget",
                value: "0".to_owned(),
                reason: "the memory budget must be > 0 bytes",
            });
        }
        Ok(ValidParams(self))
    }
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> Error {
    Error::InvalidParameter {
        name,
        value: value.to_string(),
        reason,
    }
}

impl ValidParams {
    /// θ1, in (0, 1].
    pub fn theta1(&self) -> f64 {
        self.0.theta1
    }

    /// θ2, in [0, 1].
    pub fn theta2(&self) -> f64 {
        self.0.theta2
    }

    /// Whether the analysis keeps the raw strains.
    pub fn keep_strains(&self) -> bool {
        self.0.keep_strains
    }

    /// Whether the analysis keeps D_f on the dense path.
    pub fn keep_frame_dissimilarity(&self) -> bool {
        self.0.keep_frame_dissimilarity
    }

    /// What is measured per triangle.
    pub fn descriptor(&self) -> Descriptor {
        self.0.descriptor
    }

    /// The strain scalar.
    pub fn strain(&self) -> StrainMeasure {
        self.0.strain
    }

    /// The strain below which every value is rounding ([`Params::strain_floor`]).
    pub fn strain_floor(&self) -> f64 {
        self.0.strain_floor
    }

    /// δ fixed by hand, if any.
    pub fn sigma(&self) -> Option<f64> {
        self.0.sigma
    }

    /// These parameters with another descriptor (nothing else depends on it, so they stay
    /// valid).
    pub fn with_descriptor(&self, descriptor: Descriptor) -> ValidParams {
        ValidParams(Params {
            descriptor,
            ..self.0
        })
    }

    /// These parameters with another θ1 (checked like any other).
    pub fn with_theta1(&self, theta1: f64) -> Result<ValidParams> {
        Params { theta1, ..self.0 }.validate()
    }

    /// These parameters with the rounding floor of strains set for the input's precision:
    /// [`STRAIN_FLOOR`] for `f64` coordinates, [`STRAIN_FLOOR_F32`] for `f32` ones (a floor
    /// set by hand, other than the default, is kept).
    pub fn for_precision(&self, double_precision: bool) -> ValidParams {
        let mut params = self.0;
        if params.strain_floor == STRAIN_FLOOR && !double_precision {
            params.strain_floor = STRAIN_FLOOR_F32;
        }
        ValidParams(params)
    }

    /// These parameters with the dense path forced.
    pub fn dense(&self) -> ValidParams {
        ValidParams(Params {
            matrices: MatrixPath::Dense,
            ..self.0
        })
    }

    /// These parameters with the dense path forced and D_f kept, for the pictures.
    pub fn dense_with_frame_dissimilarity(&self) -> ValidParams {
        ValidParams(Params {
            matrices: MatrixPath::Dense,
            keep_frame_dissimilarity: true,
            ..self.0
        })
    }

    /// The memory budget in bytes.
    pub fn memory_budget(&self) -> u64 {
        self.0.memory_budget
    }

    /// Refuses, before anything is allocated, work of `bytes` bytes over the memory budget
    /// (or over the machine's memory, if that is smaller): `what` names it, `hint` says what
    /// would fit.
    pub fn check_memory(
        &self,
        what: impl Into<String>,
        bytes: u128,
        hint: &'static str,
    ) -> Result<()> {
        let budget = self
            .0
            .memory_budget
            .min(machine_memory().unwrap_or(u64::MAX));
        check_within(budget, what, bytes, hint)
    }

    /// Bytes of the dense matrices of M frames on the paper's path, each stored as its upper
    /// triangle in row blocks ([`crate::dissimilarity::symmetric::stored_entries`]: at most
    /// M(M + 256)/2 `f64` and at most M²): one for D_s, written over D_f, and two when D_f
    /// is kept beside it ([`Params::keep_frame_dissimilarity`]).
    ///
    /// ```
    /// use deformseg::params::Params;
    /// let params = Params::default().validate()?;
    /// assert_eq!(params.dense_bytes(100), 8 * 100 * 100); // one block: the whole square
    /// assert_eq!(params.dense_bytes(1024), 8 * 1024 * (1024 + 256) / 2);
    /// # Ok::<(), deformseg::Error>(())
    /// ```
    pub fn dense_bytes(&self, frames: usize) -> u128 {
        let matrices = if self.0.keep_frame_dissimilarity {
            2
        } else {
            1
        };
        8 * matrices * crate::dissimilarity::symmetric::stored_entries(frames) as u128
    }

    /// The path actually taken for M frames: `Auto` resolved against the memory budget.
    pub fn matrix_path(&self, frames: usize) -> MatrixPath {
        match self.0.matrices {
            MatrixPath::Auto => {
                if self.dense_bytes(frames) <= u128::from(self.0.memory_budget) {
                    MatrixPath::Dense
                } else {
                    MatrixPath::Banded
                }
            }
            chosen => chosen,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_parameters_are_rejected() {
        for theta1 in [0.0, -0.1, 1.01, f64::NAN] {
            let error = Params {
                theta1,
                ..Params::default()
            }
            .validate()
            .unwrap_err();
            assert!(
                matches!(error, Error::InvalidParameter { name: "theta1", .. }),
                "{error}"
            );
        }
        for theta2 in [-0.5, 1.5, f64::NAN] {
            let bad = Params {
                theta2,
                ..Params::default()
            };
            assert!(bad.validate().is_err());
        }
        for sigma in [0.0, -1.0, f64::INFINITY] {
            let bad = Params {
                sigma: Some(sigma),
                ..Params::default()
            };
            assert!(bad.validate().is_err());
        }
    }
}
