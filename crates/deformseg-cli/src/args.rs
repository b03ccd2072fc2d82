//! The command line's flags.

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};
use deformseg::params::{DEFAULT_THETA1, DEFAULT_THETA2, Params};
use deformseg::strain::StrainMeasure;

/// Temporal segmentation of deforming meshes (Luo, Seo, Cordier).
#[derive(Debug, Parser)]
#[command(name = "deformseg", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Split a deforming mesh (a folder of OBJ frames, or a list of OBJ files) into segments.
    Segment(SegmentArgs),
    /// Generate a synthetic creature with known action boundaries, segment it, and compare.
    Demo(DemoArgs),
}

/// The method's parameters, shared by every command that segments.
#[derive(Debug, clap::Args)]
pub struct MethodArgs {
    /// θ1 in (0, 1]: a window is a segment when its D_s is below ρ = θ1 · max D_s.
    #[arg(long, default_value_t = DEFAULT_THETA1)]
    pub theta1: f64,
    /// θ2 in [0, 1]: segments shorter than θ2 · M frames are merged into a neighbour.
    #[arg(long, default_value_t = DEFAULT_THETA2)]
    pub theta2: f64,
    /// Per-triangle strain: largest absolute principal strain, or Frobenius norm of Green's.
    #[arg(long, value_enum, default_value_t = StrainArg::Principal)]
    pub strain: StrainArg,
    /// Fix δ of eq. (1) instead of using the strains' standard deviation (lets several
    /// sequences share one scale). [default: the standard deviation of all M × N strains]
    #[arg(long, value_name = "VALUE")]
    pub sigma: Option<f64>,
}

impl MethodArgs {
    pub fn params(&self) -> Params {
        Params {
            theta1: self.theta1,
            theta2: self.theta2,
            strain: self.strain.into(),
            sigma: self.sigma,
        }
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum StrainArg {
    /// max(|σ1 − 1|, |σ2 − 1|) of the principal stretches σ.
    Principal,
    /// ‖½(C − I)‖_F, C = FᵀF.
    Green,
}

impl From<StrainArg> for StrainMeasure {
    fn from(value: StrainArg) -> Self {
        match value {
            StrainArg::Principal => StrainMeasure::Principal,
            StrainArg::Green => StrainMeasure::Green,
        }
    }
}

#[derive(Debug, clap::Args)]
pub struct SegmentArgs {
    /// A folder of OBJ frames (its *.obj files in natural order, subfolders ignored), or the
    /// OBJ files of the frames in time order.
    #[arg(required = true, value_name = "INPUT")]
    pub inputs: Vec<PathBuf>,
    #[command(flatten)]
    pub method: MethodArgs,
    /// The reference frame: a 0-based frame index, or an OBJ rest mesh with the sequence's
    /// connectivity. [default: 0]
    #[arg(long, value_name = "N|FILE")]
    pub reference: Option<String>,
    /// Print the result as one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Also write the JSON document to FILE (atomically; never over an input).
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

#[derive(Debug, clap::Args)]
pub struct DemoArgs {
    /// Seed of the synthetic creature (proportions, action order, lengths, amplitudes).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Also write the frames as OBJ files and the truth as truth.json into DIR (created; must
    /// be empty if it exists).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// θ1 in (0, 1] for the demo. Lower than `segment`'s 0.8 because mid-transition frames,
    /// where two body parts bend at once, set max D_s.
    #[arg(long, default_value_t = DEMO_THETA1)]
    pub theta1: f64,
}

/// θ1 at which the demo creature segments correctly (see docs/method.md).
pub const DEMO_THETA1: f64 = 0.6;
