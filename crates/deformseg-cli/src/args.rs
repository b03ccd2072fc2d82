//! The command line's flags.

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};
use deformseg::params::{
    DEFAULT_THETA1, DEFAULT_THETA2, MatrixPath, Params, default_memory_budget,
};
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
    #[command(flatten)]
    pub compute: ComputeArgs,
}

impl MethodArgs {
    pub fn params(&self) -> Params {
        Params {
            theta1: self.theta1,
            theta2: self.theta2,
            strain: self.strain.into(),
            sigma: self.sigma,
            ..self.compute.params()
        }
    }
}

/// How the matrices are computed; the segments are the same either way.
#[derive(Debug, clap::Args)]
pub struct ComputeArgs {
    /// dense: full M × M D_f and D_s; banded: only the band below ρ around the diagonal
    /// (memory ∝ M × longest segment); auto: dense when 16·M² bytes fit --memory-budget.
    #[arg(long, value_enum, default_value_t = MatricesArg::Auto)]
    pub matrices: MatricesArg,
    /// Memory the dense matrices may take before auto picks the band, in bytes or with a
    /// K, M, G suffix (powers of 1024). [default: a quarter of this machine's memory]
    #[arg(long, value_name = "SIZE", value_parser = parse_size)]
    pub memory_budget: Option<u64>,
}

impl ComputeArgs {
    pub fn params(&self) -> Params {
        Params {
            matrices: self.matrices.into(),
            memory_budget: self.memory_budget.unwrap_or_else(default_memory_budget),
            ..Params::default()
        }
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MatricesArg {
    /// Dense when it fits the memory budget, banded otherwise.
    Auto,
    /// Full M × M matrices.
    Dense,
    /// The band around the diagonal.
    Banded,
}

impl From<MatricesArg> for MatrixPath {
    fn from(value: MatricesArg) -> Self {
        match value {
            MatricesArg::Auto => MatrixPath::Auto,
            MatricesArg::Dense => MatrixPath::Dense,
            MatricesArg::Banded => MatrixPath::Banded,
        }
    }
}

/// "4096", "512K", "300M", "6G" (powers of 1024).
fn parse_size(text: &str) -> Result<u64, String> {
    let text = text.trim();
    let (digits, unit) = match text.char_indices().last() {
        Some((i, c)) if c.is_ascii_alphabetic() => (&text[..i], c.to_ascii_uppercase()),
        _ => (text, 'B'),
    };
    let shift = match unit {
        'B' => 0,
        'K' => 10,
        'M' => 20,
        'G' => 30,
        'T' => 40,
        other => return Err(format!("unknown unit '{other}' (use K, M, G or T)")),
    };
    let value: f64 = digits
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a size such as 512M or 6G"))?;
    if !(value.is_finite() && value > 0.0) {
        return Err(format!("'{text}' must be a positive size"));
    }
    Ok((value * (1u64 << shift) as f64) as u64)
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
    /// θ2 in [0, 1] for the demo. For long sequences (--frames), θ2 · M should stay below the
    /// shortest action (24 frames), e.g. 0.0001 for 100,000 frames.
    #[arg(long, default_value_t = DEFAULT_THETA2)]
    pub theta2: f64,
    /// Exactly this many frames (actions are added to fill them) instead of a 7-action script;
    /// frames are then posed on demand, never all held in memory.
    #[arg(long, value_name = "N")]
    pub frames: Option<usize>,
    /// Exactly this many triangles instead of the default creature's 2808.
    #[arg(long, value_name = "N")]
    pub triangles: Option<usize>,
    #[command(flatten)]
    pub compute: ComputeArgs,
}

/// θ1 at which the demo creature segments correctly (see docs/method.md).
pub const DEMO_THETA1: f64 = 0.6;
