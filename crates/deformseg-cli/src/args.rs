//! The command line's flags.

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};
use deformseg::descriptor::Descriptor;
use deformseg::descriptor::strain::StrainMeasure;
use deformseg::evaluation::evaluate::FeatureKind;
use deformseg::io::alembic::AlembicOptions;
use deformseg::io::gltf::GltfOptions;
use deformseg::io::hdf5::Hdf5Options;
use deformseg::io::input::InputOptions;
use deformseg::io::usd::UsdOptions;
use deformseg::params::{
    DEFAULT_THETA1, DEFAULT_THETA2, MatrixPath, Params, ValidParams, default_memory_budget,
};
use deformseg::segmenter::baseline::{BaselineOptions, Method};
use deformseg::segmenter::kernel::KernelParams;
use deformseg::segmenter::kernel::penalty::Penalty;
use deformseg::segmenter::kernel::steps::Step;
use deformseg::segmenter::run::Request;
use deformseg::synth::BodyPlan;

/// Temporal segmentation of deforming meshes (Luo, Seo, Cordier).
#[derive(Debug, Parser)]
#[command(name = "deformseg", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Split a deforming mesh into segments: a folder of OBJ, PLY, OFF or STL frames, a list of
    /// such files, a PC2 or MDD point cache, a .npy or .npz array, an HDF5 file (DFAUST's
    /// registrations), a DeformingThings4D .anime, an Alembic .abc, a USD stage, or a glTF/GLB
    /// animation.
    Segment(SegmentArgs),
    /// Describe an input: format, frames, vertices, triangles, degenerate triangles, frame
    /// rate, duration, bounding box and clips.
    Info(InfoArgs),
    /// Convert an input to an OBJ folder, PC2, MDD, PLY, OFF or STL folder, NPZ,
    /// DeformingThings4D's .anime or a USD stage (.usda), chosen by
    /// OUTPUT's extension (a path without one is a folder of OBJ frames; `DIR.ply` a folder
    /// of PLY).
    Convert(ConvertArgs),
    /// Generate a synthetic creature with known action boundaries, segment it, and compare.
    Demo(DemoArgs),
    /// Run several methods on a sequence with known boundaries and score each one; or, with
    /// --suite, on the synthetic suite and the shared data, writing docs/results.md.
    Evaluate(EvaluateArgs),
    /// Learn θ1 from labelled sequences: the θ1 interval that maximises the mean F1, found
    /// exactly (the segmentation only changes where ρ crosses a value of D_s).
    FitTheta(FitThetaArgs),
    /// Segment many sequences, in parallel, into one JSON line each (JSON Lines), written as
    /// each finishes; --resume skips those already segmented in the output.
    SegmentMany(SegmentManyArgs),
}

#[derive(Debug, clap::Args)]
pub struct SegmentManyArgs {
    /// Sequences: a folder of sequences (its subfolders of frames and its .pc2, .mdd, .npy,
    /// .npz, .h5, .hdf5, .anime, .abc, .usd*, .gltf and .glb files, in natural order, other subfolders searched the
    /// same way; a folder that holds OBJ, PLY, OFF or STL frames itself is one sequence), one
    /// sequence file, or a list file (.txt or .list: one path per line, relative to the list's
    /// folder; blank lines and lines starting with # are skipped). An HDF5 file of several
    /// sequences and no --dataset (DFAUST's registrations) is one sequence per vertex dataset.
    #[arg(required = true, value_name = "LIST_OR_DIR")]
    pub inputs: Vec<PathBuf>,
    /// The JSON Lines file: one line per sequence, `{"input": PATH, "settings": {…},
    /// "result": {…}}` (with `"dataset": NAME` for each sequence of an HDF5 file of several) (the document `segment --json` prints; `settings` the options that
    /// shape it, resolved where the sequence does not change them, null where it does) or
    /// `{"input": PATH, "settings": {…}, "error": MESSAGE}`.
    /// Appended to as sequences finish; an existing file is refused unless --resume.
    #[arg(long, value_name = "FILE.jsonl")]
    pub output: PathBuf,
    /// Continue an earlier run: sequences with a result line in --output are skipped (those
    /// that failed are tried again), and new lines are appended. Refused, naming what
    /// differs, when the file's lines were written with other settings.
    #[arg(long)]
    pub resume: bool,
    #[command(flatten)]
    pub reading: ReadingArgs,
    #[command(flatten)]
    pub method: MethodArgs,
    #[command(flatten)]
    pub segmenter: SegmenterArgs,
}

/// The input of a command, and how to read it.
#[derive(Debug, clap::Args)]
pub struct InputArgs {
    /// A folder of OBJ, PLY, OFF or STL frames (natural order, subfolders ignored); or the frame
    /// files in time order; or one .pc2, .mdd, .npy, .npz, .gltf or .glb file. The format is
    /// recognised by its first bytes, else by its extension.
    #[arg(required = true, value_name = "INPUT")]
    pub inputs: Vec<PathBuf>,
    #[command(flatten)]
    pub reading: ReadingArgs,
}

/// How to read inputs whose format needs more than the file.
#[derive(Debug, Clone, clap::Args)]
pub struct ReadingArgs {
    /// For a PC2, MDD, .npy, .npz or HDF5 input: a mesh (OBJ, PLY or OFF) whose triangles the
    /// frames share; its vertex count must equal the point count. (An .npz or HDF5 file's own
    /// faces are used when this is not given.)
    #[arg(long, value_name = "MESH")]
    pub topology: Option<PathBuf>,
    /// For a glTF input: frames per second at which animations are sampled. [default: 30]
    #[arg(long)]
    pub fps: Option<f64>,
    /// For a glTF input: sample only this animation. [default: every animation, one after
    /// another, in file order]
    #[arg(long, value_name = "NAME")]
    pub animation: Option<String>,
    /// For a .gltf input: read external buffers even from outside the document's folder
    /// (an absolute path, or `..` out of it); only regular files are ever read.
    #[arg(long)]
    pub gltf_buffers_anywhere: bool,
    /// For an HDF5 input: the vertex dataset to read (a path inside the file, such as
    /// DFAUST's `50002_chicken_wings`). [default: the file's only vertex dataset, or the one
    /// named `vertices`; `deformseg info FILE.h5` lists them]
    #[arg(long, value_name = "NAME")]
    pub dataset: Option<String>,
    /// For an Alembic, USD or glTF input: read only the meshes at or under this object (an
    /// Alembic object or a USD prim, hidden or not, or a glTF node): a path from the top
    /// (`/Sheet`, whole names: not `/Sheets`) or an object's name (`Grid`, anywhere along a
    /// path). Repeat it for several. [default: every mesh, but an Alembic or USD mesh hidden
    /// at every frame and a USD guide or proxy; `deformseg info FILE` lists them]
    #[arg(long, value_name = "PATH|NAME")]
    pub object: Vec<String>,
}

impl ReadingArgs {
    /// The library's reading options.
    pub fn options(&self) -> InputOptions {
        InputOptions {
            topology: self.topology.clone(),
            gltf: GltfOptions {
                fps: self.fps.unwrap_or(30.0),
                animation: self.animation.clone(),
                buffers_outside_folder: self.gltf_buffers_anywhere,
                objects: self.object.clone(),
            },
            hdf5: Hdf5Options {
                dataset: self.dataset.clone(),
            },
            alembic: AlembicOptions {
                objects: self.object.clone(),
            },
            usd: UsdOptions {
                objects: self.object.clone(),
            },
        }
    }
}

#[derive(Debug, clap::Args)]
pub struct InfoArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, clap::Args)]
pub struct ConvertArgs {
    /// Any input `segment` takes, then the output: `DIR` or `DIR.obj` (a folder of OBJ
    /// frames), `DIR.ply` (a folder of binary PLY frames), `FILE.pc2`, `FILE.mdd`,
    /// `FILE.npz`, `FILE.anime` or `FILE.usda` (a USD stage, which Blender and Houdini
    /// import). The output is written atomically and never over an input.
    #[arg(required = true, value_name = "INPUT... OUTPUT")]
    pub paths: Vec<PathBuf>,
    #[command(flatten)]
    pub reading: ReadingArgs,
    /// Frames per second recorded in an MDD output, when the input does not know its own.
    #[arg(long, default_value_t = 30.0)]
    pub output_fps: f64,
}

/// θ1 as given: a number in (0, 1], or `auto`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Theta1Arg {
    /// A value.
    Value(f64),
    /// The middle of the widest θ1 interval with a constant number of segments.
    Auto,
}

impl std::str::FromStr for Theta1Arg {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        if text.eq_ignore_ascii_case("auto") {
            return Ok(Theta1Arg::Auto);
        }
        text.parse()
            .map(Theta1Arg::Value)
            .map_err(|_| format!("'{text}' is neither a number nor 'auto'"))
    }
}

impl std::fmt::Display for Theta1Arg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Theta1Arg::Value(v) => write!(f, "{v}"),
            Theta1Arg::Auto => write!(f, "auto"),
        }
    }
}

/// The method's parameters, shared by every command that segments.
#[derive(Debug, clap::Args)]
pub struct MethodArgs {
    /// θ1 in (0, 1]: a window is a segment when its D_s is below ρ = θ1 · max D_s; or
    /// `auto`: the middle of the widest θ1 interval over which the number of segments stays
    /// the same (needs the dense matrices). [default: 0.8]
    #[arg(long)]
    pub theta1: Option<Theta1Arg>,
    /// θ2 in [0, 1]: segments shorter than θ2 · M frames are merged into a neighbour.
    #[arg(long, default_value_t = DEFAULT_THETA2)]
    pub theta2: f64,
    /// What is measured per triangle: strain (the paper's); rotation, each triangle's
    /// rotation relative to the whole mesh's best-fit linear motion, as its rotation vector
    /// (axis × angle; sees parts that turn rigidly); or strain+rotation, each normalised by
    /// eq. (1) with its own δ.
    /// [default: strain; with --method auto, rotation for a mesh of rigid parts, whose
    /// strain sees only seams]
    #[arg(long, value_enum)]
    pub descriptor: Option<DescriptorArg>,
    /// Per-triangle strain: largest absolute principal strain, or Frobenius norm of Green's.
    #[arg(long, value_enum, default_value_t = StrainArg::Principal)]
    pub strain: StrainArg,
    /// Fix δ of eq. (1) instead of using the strains' standard deviation (lets several
    /// sequences share one scale); with --descriptor rotation it is the rotation vectors' δ,
    /// in radians, and with strain+rotation the strain's (the rotation's δ is then its
    /// standard deviation). [default: the standard deviation of all M × N values, M × 3N of
    /// the rotation vectors' components]
    #[arg(long, value_name = "VALUE")]
    pub sigma: Option<f64>,
    #[command(flatten)]
    pub compute: ComputeArgs,
}

impl MethodArgs {
    /// The automatic method's shipped settings for `params`'s descriptor; a descriptor
    /// named on the command line is kept whatever the mesh.
    pub fn kernel(&self, params: &ValidParams) -> KernelParams {
        let by_default = self.descriptor.is_none();
        KernelParams {
            rotation_for_rigid_parts: by_default,
            rotation_off_rest: by_default,
            ..KernelParams::for_descriptor(params.descriptor())
        }
    }

    pub fn params(&self) -> Params {
        Params {
            theta1: match self.theta1 {
                Some(Theta1Arg::Value(v)) => v,
                Some(Theta1Arg::Auto) | None => DEFAULT_THETA1,
            },
            theta2: self.theta2,
            descriptor: self.descriptor.unwrap_or(DescriptorArg::Strain).into(),
            strain: self.strain.into(),
            sigma: self.sigma,
            ..self.compute.params()
        }
    }
}

/// How the matrices are computed; the segments are the same either way.
#[derive(Debug, clap::Args)]
pub struct ComputeArgs {
    /// dense: full M × M D_f and D_s; banded: only what Algorithm 1 needs of the band below ρ
    /// (memory ∝ M, whatever the segment lengths); auto: dense when the matrices fit
    /// --memory-budget (upper triangles, about 4·M(M + 256) bytes, D_s written over D_f; twice
    /// that for the pictures).
    #[arg(long, value_enum, default_value_t = ComputeArg::Auto)]
    pub compute: ComputeArg,
    /// Memory the dense matrices may take before auto picks the band, and the limit every
    /// large allocation is checked against: bytes, K/M/G/T or KiB/MiB/GiB/TiB (powers of
    /// 1024), KB/MB/GB/TB (powers of 1000), e.g. 512M, 1GB, 6GiB. [default: a quarter of this
    /// machine's memory]
    #[arg(long, value_name = "SIZE", value_parser = deformseg::params::byte_size::parse)]
    pub memory_budget: Option<u64>,
}

impl ComputeArgs {
    pub fn params(&self) -> Params {
        Params {
            matrices: self.compute.into(),
            memory_budget: self.memory_budget.unwrap_or_else(default_memory_budget),
            ..Params::default()
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ComputeArg {
    /// Dense when it fits the memory budget, banded otherwise.
    Auto,
    /// Full M × M matrices.
    Dense,
    /// The band around the diagonal.
    Banded,
}

impl From<ComputeArg> for MatrixPath {
    fn from(value: ComputeArg) -> Self {
        match value {
            ComputeArg::Auto => MatrixPath::Auto,
            ComputeArg::Dense => MatrixPath::Dense,
            ComputeArg::Banded => MatrixPath::Banded,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DescriptorArg {
    /// The paper's per-triangle strain.
    Strain,
    /// Each triangle's rotation relative to the mesh's best fit, as its rotation vector
    /// (axis × angle).
    Rotation,
    /// Both, each normalised with its own δ.
    #[value(name = "strain+rotation")]
    StrainRotation,
}

impl From<DescriptorArg> for Descriptor {
    fn from(value: DescriptorArg) -> Self {
        match value {
            DescriptorArg::Strain => Descriptor::Strain,
            DescriptorArg::Rotation => Descriptor::Rotation,
            DescriptorArg::StrainRotation => Descriptor::StrainAndRotation,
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
    #[command(flatten)]
    pub input: InputArgs,
    #[command(flatten)]
    pub method: MethodArgs,
    /// The reference frame: a 0-based frame index, or a rest mesh (OBJ, PLY, OFF or STL) with the sequence's
    /// connectivity. [default: 0]
    #[arg(long, value_name = "N|FILE")]
    pub reference: Option<String>,
    /// Print the result as one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Also write the JSON document to FILE (atomically; never over an input). `-`: to
    /// standard output, in place of the table.
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Draw D_f and D_s side by side (the paper's Figure 2) with the segments, as PNG. With
    /// --method auto: the same matrices of the descriptors it segmented on, with its
    /// segments and no ρ (the frames are read a second time for them). `-`: to standard
    /// output, for a pipe.
    #[arg(long, value_name = "OUT.png")]
    pub heatmap: Option<PathBuf>,
    /// Write D_f and D_s (and, with --strains, the raw strains) as a NumPy .npz archive
    /// (with --method auto, those of the descriptors it segmented on). `-`: to standard
    /// output, for a pipe.
    #[arg(long, value_name = "OUT.npz")]
    pub matrices: Option<PathBuf>,
    /// With --matrices: also store the raw descriptors as `strains`: M × N with strain,
    /// M × 3N with rotation (each triangle's rotation vector), M × 4N with both (strains
    /// first).
    #[arg(long)]
    pub strains: bool,
    /// Write a self-contained HTML report: input, parameters, timings, heatmaps, a timeline
    /// (with a glTF's clips), the segments (with --method auto, their strengths), and a 3D
    /// viewer that plays the animation coloured by segment. `-`: to standard output, for a
    /// pipe.
    #[arg(long, value_name = "OUT.html")]
    pub report: Option<PathBuf>,
    /// Largest report, in megabytes: frames are subsampled and positions quantised to fit.
    #[arg(long, value_name = "MB", default_value_t = 25.0)]
    pub report_max_mb: f64,
    #[command(flatten)]
    pub segmenter: SegmenterArgs,
}

/// Which segmenter runs, and the baselines' options: shared by `segment` and `segment-many`.
#[derive(Debug, clap::Args)]
pub struct SegmenterArgs {
    /// The segmentation method: the paper's, `auto` (no per-sequence parameter), or a
    /// baseline (Barbič et al.'s PCA or PPCA, PCA both ways as Lin et al., PELT), each with
    /// defaults scaled to the sequence.
    #[arg(long = "method", value_enum, default_value_t = MethodArg::Paper)]
    pub method_choice: MethodArg,
    /// --method auto: the penalty per segment β (frames), or `slope` for the slope
    /// heuristic (nothing learned), for both passes. [default: the β learned on the
    /// development corpus: 3, and 4 for the second pass with the rotation descriptor]
    #[arg(long, value_name = "BETA|slope", value_parser = parse_auto_penalty)]
    pub auto_penalty: Option<Penalty>,
    /// --method auto: passes of the umbrella operator by which each frame's vertex positions
    /// are smoothed over the mesh before its first pass (the one a face's expressions keep)
    /// measures them; 0 measures the frames as they are. [default: 8, chosen on the
    /// development corpus]
    #[arg(long, value_name = "PASSES")]
    pub auto_smoothing: Option<usize>,
    /// --method auto: leave out these steps (comma-separated; docs/method.md numbers them):
    /// rigid-parts (a mesh of rigid parts segmented on the rotation, step 0), unpaid
    /// (boundaries that do not pay the penalty per segment once transitions are folded
    /// dropped, step 5), rest
    /// (boundaries moved to a face's rest, step 6), second-pass-rotation (strain and rotation
    /// for the second pass; strain alone without it, step 7), strain-when-stronger (that
    /// second pass's boundaries on strain alone kept when they are the stronger, step 7),
    /// cuts (clips back to back given their cuts, step 10), blends (boundaries moved to a
    /// blend's middle, step 11), hold-oscillation (a segment that holds and oscillates split
    /// where the oscillation begins or ends, step 12), hold-edges (a boundary with a hold on
    /// one side only placed from the hold's edge, step 13). The JSON's `auto.without` lists
    /// them.
    #[arg(long, value_name = "STEP,...", value_delimiter = ',', value_parser = Step::named)]
    pub auto_without: Vec<Step>,
    /// What the baselines see of each frame.
    #[arg(long, value_enum, default_value_t = FeaturesArg::Strains)]
    pub features: FeaturesArg,
    #[command(flatten)]
    pub baselines: BaselineArgs,
}

impl SegmenterArgs {
    /// The chosen method.
    pub fn method(&self) -> Method {
        self.method_choice.into()
    }

    /// Refuses --theta1 with a baseline, which does not use it (a usage error).
    pub fn refuse_unused_theta1(&self, method: &MethodArgs) -> anyhow::Result<()> {
        let chosen = self.method();
        if chosen != Method::Paper && method.theta1.is_some() {
            return Err(crate::usage::usage(format!(
                "--theta1 is the paper's threshold; --method {} does not use it",
                chosen.name()
            )));
        }
        Ok(())
    }

    /// Refuses a baseline's option given to a method that does not read it (PCA's k given
    /// to PELT), which would be ignored in silence.
    pub fn refuse_unused_baseline_options(&self) -> anyhow::Result<()> {
        let chosen = self.method();
        match self.baselines.options().unused_by(chosen) {
            Some((option, readers)) => Err(crate::usage::usage(format!(
                "--{option} is read by --method {readers}; --method {} does not use it",
                chosen.name()
            ))),
            None => Ok(()),
        }
    }

    /// Refuses --auto-penalty, --auto-smoothing or --auto-without with a method other than
    /// auto (a usage error).
    pub fn refuse_unused_auto_penalty(&self) -> anyhow::Result<()> {
        let chosen = self.method();
        let given = [
            ("--auto-penalty", self.auto_penalty.is_some()),
            ("--auto-smoothing", self.auto_smoothing.is_some()),
            ("--auto-without", !self.auto_without.is_empty()),
        ];
        match given.into_iter().find(|&(_, is_given)| is_given) {
            Some((flag, _)) if chosen != Method::Auto => Err(crate::usage::usage(format!(
                "{flag} is --method auto's; --method {} does not use it",
                chosen.name()
            ))),
            _ => Ok(()),
        }
    }

    /// The automatic method's settings ([`MethodArgs::kernel`]), with `--auto-penalty`'s β
    /// for both its passes, `--auto-smoothing`'s passes when given, and without
    /// `--auto-without`'s steps.
    fn kernel(&self, method: &MethodArgs, params: &ValidParams) -> KernelParams {
        let shipped = method.kernel(params);
        let penalised = match self.auto_penalty {
            Some(penalty) => shipped.with_penalty(penalty),
            None => shipped,
        };
        let smoothed = KernelParams {
            smoothing_passes: self.auto_smoothing.unwrap_or(penalised.smoothing_passes),
            ..penalised
        };
        smoothed.without_all(self.auto_without.iter().copied())
    }

    /// The library's request: this method with `params`, θ1 `auto` if `method` asks for it,
    /// and the baselines' options and features.
    pub fn request<'a>(&self, method: &MethodArgs, params: &'a ValidParams) -> Request<'a> {
        Request {
            method: self.method(),
            params,
            auto_theta1: matches!(method.theta1, Some(Theta1Arg::Auto)),
            baselines: self.baselines.options(),
            features: self.features.into(),
            kernel: self.kernel(method, params),
        }
    }
}

/// `--auto-penalty`: a positive finite β, or `slope`.
fn parse_auto_penalty(text: &str) -> Result<Penalty, String> {
    Penalty::parse(text)
        .ok_or_else(|| format!("expected a positive number of frames or `slope`, got {text:?}"))
}

/// The baselines' parameters (unset: scaled to the sequence, see docs/evaluation.md).
#[derive(Debug, clap::Args)]
pub struct BaselineArgs {
    /// PCA: k, frames of the initial fit. [default: M/7 in [4, 240]]
    #[arg(long, value_name = "K")]
    pub pca_initial: Option<usize>,
    /// PCA: ℓ, lag of the error's derivative. [default: k/4, at least 2]
    #[arg(long, value_name = "L")]
    pub pca_lag: Option<usize>,
    /// PCA: τ, energy the kept components hold. [default: 0.9]
    #[arg(long, value_name = "TAU")]
    pub pca_energy: Option<f64>,
    /// PCA: k_σ, the cut threshold in standard deviations. [default: 3]
    #[arg(long, value_name = "K_SIGMA")]
    pub pca_deviations: Option<f64>,
    /// PPCA: K0, the first window. [default: M/7 in [4, 240]]
    #[arg(long, value_name = "K0")]
    pub ppca_initial: Option<usize>,
    /// PPCA: T, frames after the window whose Mahalanobis distance is averaged. [default: K0/2]
    #[arg(long, value_name = "T")]
    pub ppca_ahead: Option<usize>,
    /// PPCA: Δ, the step of K. [default: 1]
    #[arg(long, value_name = "DELTA")]
    pub ppca_step: Option<usize>,
    /// PPCA: τ. [default: 0.95]
    #[arg(long, value_name = "TAU")]
    pub ppca_energy: Option<f64>,
    /// PPCA: how far past K0 the window may grow from one start. [default: 10 K0]
    #[arg(long, value_name = "FRAMES")]
    pub ppca_horizon: Option<usize>,
    /// PELT: penalty per segment. [default: BIC, σ² · D · ln M]
    #[arg(long, value_name = "BETA")]
    pub pelt_penalty: Option<f64>,
}

impl BaselineArgs {
    pub fn options(&self) -> BaselineOptions {
        BaselineOptions {
            pca_initial: self.pca_initial,
            pca_lag: self.pca_lag,
            pca_energy: self.pca_energy,
            pca_deviations: self.pca_deviations,
            ppca_initial: self.ppca_initial,
            ppca_ahead: self.ppca_ahead,
            ppca_step: self.ppca_step,
            ppca_energy: self.ppca_energy,
            ppca_horizon: self.ppca_horizon,
            pelt_penalty: self.pelt_penalty,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Luo, Seo, Cordier: Algorithm 1 on D_s.
    Paper,
    /// No per-sequence parameter: kernel change-point detection on the normalised
    /// descriptors, the number of segments by a penalty learned once on a labelled corpus.
    Auto,
    /// Barbič et al. 2004, PCA.
    Pca,
    /// Barbič et al. 2004, probabilistic PCA.
    Ppca,
    /// PCA forwards and backwards, cuts united (Lin et al. 2011).
    PcaBoth,
    /// PELT, piecewise-constant mean, BIC penalty.
    Pelt,
}

impl From<MethodArg> for Method {
    fn from(value: MethodArg) -> Self {
        match value {
            MethodArg::Paper => Method::Paper,
            MethodArg::Auto => Method::Auto,
            MethodArg::Pca => Method::Pca,
            MethodArg::Ppca => Method::Ppca,
            MethodArg::PcaBoth => Method::PcaBoth,
            MethodArg::Pelt => Method::Pelt,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FeaturesArg {
    /// The normalised strains of eq. (1), as the paper's method sees the frames.
    Strains,
    /// Vertex positions rigidly aligned to the reference frame.
    Positions,
}

impl From<FeaturesArg> for FeatureKind {
    fn from(value: FeaturesArg) -> Self {
        match value {
            FeaturesArg::Strains => FeatureKind::Strains,
            FeaturesArg::Positions => FeatureKind::Positions,
        }
    }
}

#[derive(Debug, clap::Args)]
pub struct EvaluateArgs {
    /// Any input `segment` takes (not with --suite).
    #[arg(value_name = "INPUT", required_unless_present = "suite")]
    pub inputs: Vec<PathBuf>,
    #[command(flatten)]
    pub reading: ReadingArgs,
    /// The true boundaries: JSON {"boundaries": [...]} or {"segments": [{"start", "end",
    /// "label"}]}, as `deformseg demo --out` writes, a JSON array [0, 30, ...], or plain text
    /// of frame numbers (white space or commas between them, # comments). Left out, a
    /// truth.json in the input folder or beside the input file is read (as `demo --out`
    /// leaves it), or for a glTF input with several animations their first frames are the
    /// truth.
    #[arg(long, value_name = "FILE")]
    pub truth: Option<PathBuf>,
    /// The methods to run, comma-separated.
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [MethodArg::Paper, MethodArg::Auto, MethodArg::Pca, MethodArg::Ppca, MethodArg::PcaBoth, MethodArg::Pelt])]
    pub methods: Vec<MethodArg>,
    /// A found boundary matches a true one within ±this many frames.
    #[arg(long, default_value_t = 3)]
    pub tolerance: usize,
    /// What the baselines see of each frame.
    #[arg(long, value_enum, default_value_t = FeaturesArg::Strains)]
    pub features: FeaturesArg,
    /// Print JSON instead of a Markdown table.
    #[arg(long)]
    pub json: bool,
    /// Run every method on the synthetic suite and the shared data, then the automatic
    /// methods and every descriptor on both splits of the labelled corpus, instead, and write
    /// the results to --results.
    #[arg(long)]
    pub suite: bool,
    /// Where --suite writes its Markdown.
    #[arg(long, value_name = "FILE", default_value = "docs/results.md")]
    pub results: PathBuf,
    #[command(flatten)]
    pub method: MethodArgs,
    #[command(flatten)]
    pub baselines: BaselineArgs,
}

#[derive(Debug, clap::Args)]
pub struct FitThetaArgs {
    /// One input per labelled sequence (any input `segment` takes, each a single path).
    #[arg(required = true, value_name = "INPUT")]
    pub inputs: Vec<PathBuf>,
    #[command(flatten)]
    pub reading: ReadingArgs,
    /// One truth file per input, in the same order (any form `evaluate --truth` reads).
    /// Left out, each input's truth.json beside it is read (as `demo --out` leaves it).
    #[arg(long, num_args = 1.., value_name = "FILE")]
    pub truth: Vec<PathBuf>,
    /// A found boundary matches a true one within ±this many frames.
    #[arg(long, default_value_t = 3)]
    pub tolerance: usize,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Also draw the mean F1 against θ1 as a PNG, the best interval shaded.
    #[arg(long, value_name = "OUT.png")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub method: MethodArgs,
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
    /// With --out: the frames' format: a folder of OBJ, PLY, OFF or STL files, or one PC2 or MDD
    /// cache (with `topology.obj`) or NPZ archive.
    #[arg(long, value_enum, default_value_t = OutFormat::Obj)]
    pub out_format: OutFormat,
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
    /// The creature's body plan.
    #[arg(long, value_enum, default_value_t = BodyArg::Quadruped)]
    pub body: BodyArg,
    /// Gaussian noise added to every vertex coordinate, in metres.
    #[arg(long, default_value_t = 0.0)]
    pub noise: f64,
    /// Hold the first action's last pose for this many frames (part of --frames): a long
    /// segment, as in a capture with a long rest pose.
    #[arg(long, value_name = "FRAMES", default_value_t = 0)]
    pub hold: usize,
    #[command(flatten)]
    pub compute: ComputeArgs,
}

/// θ1 at which the demo creature segments correctly (see docs/method.md).
pub const DEMO_THETA1: f64 = 0.6;

/// The formats `demo --out` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OutFormat {
    Obj,
    Ply,
    Off,
    Stl,
    Pc2,
    Mdd,
    Npz,
}

impl OutFormat {
    /// The extension of the files written.
    pub fn extension(self) -> &'static str {
        match self {
            OutFormat::Obj => "obj",
            OutFormat::Ply => "ply",
            OutFormat::Off => "off",
            OutFormat::Stl => "stl",
            OutFormat::Pc2 => "pc2",
            OutFormat::Mdd => "mdd",
            OutFormat::Npz => "npz",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BodyArg {
    /// Torso, neck, tail, four legs.
    Quadruped,
    /// Upright torso, head, two arms, two legs.
    Biped,
    /// A long body of eight bones and a head.
    Serpent,
}

impl From<BodyArg> for BodyPlan {
    fn from(value: BodyArg) -> Self {
        match value {
            BodyArg::Quadruped => BodyPlan::Quadruped,
            BodyArg::Biped => BodyPlan::Biped,
            BodyArg::Serpent => BodyPlan::Serpent,
        }
    }
}
