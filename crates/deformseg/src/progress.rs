//! How far the long stages of [`crate::pipeline::analyse_reporting`] have got, for a caller
//! that wants to show it. The library only counts; drawing (a terminal bar, a GUI, a log) is
//! the caller's business, so the library knows nothing of terminals.
//!
//! A stage is announced once with [`Progress::start`] and its total, then advanced in units
//! of that stage as work finishes, from any thread: frames read and measured, tiles of D_f
//! computed, column blocks of the band scanned; and, for the evaluation, methods run and
//! sequences scored. Stages that take a small fraction of the time (eq. 1, eq. 3's
//! recurrence, Algorithm 1, the merge) are not reported.
//!
//! ```
//! use std::sync::atomic::{AtomicU64, Ordering};
//! use deformseg::progress::{Progress, Stage};
//! use deformseg::{params::Params, pipeline::{analyse_reporting, Reference}, synth};
//!
//! /// Counts the frames measured.
//! struct Frames(AtomicU64);
//! impl Progress for Frames {
//!     fn start(&self, _stage: Stage, _total: u64) {}
//!     fn advance(&self, amount: u64) {
//!         self.0.fetch_add(amount, Ordering::Relaxed);
//!     }
//! }
//! let creature = synth::creature(&synth::SynthConfig::default());
//! let params = Params::default().validate()?;
//! let counted = Frames(AtomicU64::new(0));
//! let analysis = analyse_reporting(&creature.sequence, &Reference::default(), &params, &counted)?;
//! // Every frame once, plus one per tile of D_f.
//! let blocks = analysis.frames().div_ceil(deformseg::dissimilarity::frame::TILE) as u64;
//! let frames = analysis.frames() as u64;
//! assert_eq!(counted.0.into_inner(), frames + blocks * (blocks + 1) / 2);
//! # Ok::<(), deformseg::Error>(())
//! ```

/// A stage of the method that reports progress (more may be added).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stage {
    /// Reading every frame and computing its strains (§3.1); unit: frames.
    Strains,
    /// Eq. (2): the dense D_f, or the all-pairs maximum on the banded path; unit: tiles of
    /// [`crate::dissimilarity::frame::TILE`] × `TILE` frame pairs (upper tiles only).
    FrameDissimilarity,
    /// The banded path's scan for D_f ≥ ρ near the diagonal; unit: column blocks of `TILE`
    /// frames.
    Band,
    /// [`crate::descriptor::frame_speed`]: each frame's speed, for the automatic method's
    /// placement of boundaries in blends; unit: frames.
    FrameSpeeds,
    /// [`crate::evaluation::evaluate::evaluate`]: one method after another on one sequence; unit: methods.
    Methods,
    /// [`crate::evaluation::suite::run`]: every sequence of the suite, synthetic then shared; unit:
    /// sequences.
    Sequences,
}

impl Stage {
    /// A short description for a progress display.
    pub fn label(self) -> &'static str {
        match self {
            Stage::Strains => "reading frames",
            Stage::FrameDissimilarity => "frame dissimilarities",
            Stage::Band => "band below rho",
            Stage::FrameSpeeds => "frame speeds",
            Stage::Methods => "evaluating",
            Stage::Sequences => "evaluating the suite",
        }
    }

    /// What one unit of the stage is, for a progress display.
    pub fn unit(self) -> &'static str {
        match self {
            Stage::Strains => "frames",
            Stage::FrameDissimilarity => "tiles",
            Stage::Band => "blocks",
            Stage::FrameSpeeds => "frames",
            Stage::Methods => "methods",
            Stage::Sequences => "sequences",
        }
    }
}

/// A receiver of progress reports; it must accept them from several threads at once.
pub trait Progress: Sync {
    /// `stage` begins, with `total` units of work.
    fn start(&self, stage: Stage, total: u64);
    /// `amount` more units of the current stage are done. The sum over a stage reaches its
    /// total exactly, also where work is skipped (skipped units are reported as done).
    fn advance(&self, amount: u64);
}

/// Reports to nobody: what [`crate::pipeline::analyse`] uses.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {
    fn start(&self, _stage: Stage, _total: u64) {}
    fn advance(&self, _amount: u64) {}
}

#[cfg(test)]
pub(crate) mod record {
    //! A [`Progress`] that records what it was told, for tests.

    use std::sync::Mutex;

    use super::{Progress, Stage};

    /// A stage started, its total, and the sum of what was advanced in it.
    pub type Report = (Stage, u64, u64);

    /// Every stage started, in order.
    #[derive(Default)]
    pub struct Recorded {
        pub stages: Mutex<Vec<Report>>,
    }

    impl Progress for Recorded {
        fn start(&self, stage: Stage, total: u64) {
            self.stages.lock().unwrap().push((stage, total, 0));
        }

        fn advance(&self, amount: u64) {
            let mut stages = self.stages.lock().unwrap();
            stages.last_mut().expect("a stage was started").2 += amount;
        }
    }
}
