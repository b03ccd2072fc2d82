//! `deformseg._deformseg`: the Rust library behind the Python package, as thin as it can be.
//!
//! Each function converts its arguments (numpy arrays are borrowed, not copied, when they
//! are C-contiguous `float64`), releases the GIL, calls the library, and converts the result
//! back: the JSON the CLI prints, as a string the Python side parses, and numpy arrays for
//! the matrices. Library errors become Python exceptions with the CLI's messages; a panic is
//! caught and becomes a `RuntimeError`, so none crosses into Python.

mod python_terms;

use python_terms::in_python_terms;

use deformseg::segmenter::kernel::KernelParams;
use deformseg::segmenter::kernel::penalty::Penalty;
use deformseg::segmenter::kernel::steps::Step;
use std::collections::HashMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use deformseg::descriptor::Descriptor;
use deformseg::descriptor::strain::StrainMeasure;
use deformseg::evaluation::evaluate::FeatureKind;
use deformseg::evaluation::fit_theta::{Labelled, fit_sequences};
use deformseg::evaluation::metrics::score;
use deformseg::evaluation::truth::Truth;
use deformseg::io::alembic::AlembicOptions;
use deformseg::io::gltf::GltfOptions;
use deformseg::io::hdf5::Hdf5Options;
use deformseg::io::input::{InputOptions, open};
use deformseg::io::mesh_file;
use deformseg::io::usd::UsdOptions;
use deformseg::mesh::Topology;
use deformseg::params::{MatrixPath, Params, ValidParams, default_memory_budget};
use deformseg::pipeline::{Reference, check_dense_memory};
use deformseg::progress::Silent;
use deformseg::segmenter::baseline::{BaselineOptions, Method};
use deformseg::segmenter::run::{
    Request, Segmentation, matrices_for_auto, segment as segment_source,
};
use deformseg::sequence::{ArrayFrames, FlatCoordinates, FrameSource};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::{
    PyFileNotFoundError, PyMemoryError, PyOSError, PyPermissionError, PyRuntimeError, PyValueError,
};
use pyo3::prelude::*;

create_exception!(
    _deformseg,
    FormatError,
    PyOSError,
    "A file that cannot be read as the format it claims (the message names file, line or frame)."
);

/// The library's error as the Python exception a user expects, with the CLI's message.
fn to_python(error: deformseg::Error) -> PyErr {
    use deformseg::Error as E;
    let message = in_python_terms(&message_of(&error));
    match &error {
        E::Io { source, .. } => match source.kind() {
            std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(message),
            std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err(message),
            _ => PyOSError::new_err(message),
        },
        E::OverMemoryBudget { .. } => PyMemoryError::new_err(message),
        E::InvalidParameter { .. }
        | E::InvalidSequence { .. }
        | E::ReferenceOutOfRange { .. }
        | E::NonFiniteStrain { .. }
        | E::InvalidTruth { .. }
        | E::NoTriangles { .. } => PyValueError::new_err(message),
        E::NonFiniteCoordinate { path, .. } if path.as_os_str() == "<array>" => {
            PyValueError::new_err(message)
        }
        _ => FormatError::new_err(message),
    }
}

/// The error and its causes, joined as the CLI prints them.
fn message_of(error: &dyn std::error::Error) -> String {
    let mut message = error.to_string();
    let mut source = error.source();
    while let Some(cause) = source {
        let text = cause.to_string();
        if !message.contains(&text) {
            message = format!("{message}: {text}");
        }
        source = cause.source();
    }
    message
}

/// Runs `work` with the GIL released, on the process's thread pool (every core) or, with
/// `threads`, on a pool of its own of that many threads (so that calls from several Python
/// threads each get their own cores instead of queueing for the shared pool); a panic
/// becomes a `RuntimeError`.
fn without_gil<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    work: impl FnOnce() -> deformseg::Result<T> + Send,
) -> PyResult<T> {
    let pool = match threads {
        Some(0) => return Err(PyValueError::new_err("threads must be at least 1")),
        Some(count) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(count)
                .build()
                .map_err(|e| {
                    PyRuntimeError::new_err(format!("cannot start {count} threads: {e}"))
                })?,
        ),
        None => None,
    };
    let outcome = py.detach(|| {
        catch_unwind(AssertUnwindSafe(|| match &pool {
            Some(pool) => pool.install(work),
            None => work(),
        }))
    });
    match outcome {
        Ok(result) => result.map_err(to_python),
        Err(panic) => {
            let text = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                .unwrap_or_else(|| "unknown panic".to_owned());
            Err(PyRuntimeError::new_err(format!(
                "deformseg failed internally (please report): {text}"
            )))
        }
    }
}

/// The topology of an (F, k) array of vertex indices for `vertices` vertices: triangles
/// when k = 3, else polygons of k corners, fanned from their first corner as the readers of
/// OBJ, PLY and OFF fan them ([`deformseg::mesh::fan_triangles`]).
fn topology_of(faces: &PyReadonlyArray2<'_, i64>, vertices: usize) -> PyResult<Topology> {
    let shape = faces.shape();
    if shape[1] < 3 {
        return Err(PyValueError::new_err(format!(
            "faces must have shape (F, 3), or (F, k) for polygons of k ≥ 3 corners, not {shape:?}"
        )));
    }
    let faces = faces.as_array();
    let mut triangles = Vec::with_capacity(shape[0] * (shape[1] - 2));
    let mut corners = Vec::with_capacity(shape[1]);
    for (face, row) in faces.outer_iter().enumerate() {
        corners.clear();
        for &index in row.iter() {
            if index < 0 || index as usize >= vertices {
                return Err(PyValueError::new_err(format!(
                    "face {face} has vertex index {index}, outside 0..{vertices}{}",
                    one_based_hint(&faces, index, vertices)
                )));
            }
            corners.push(index as u32);
        }
        triangles.extend(deformseg::mesh::fan_triangles(&corners));
    }
    if triangles.is_empty() {
        return Err(PyValueError::new_err(
            "faces is empty: no triangles to measure",
        ));
    }
    Ok(Topology {
        vertex_count: vertices,
        triangles,
    })
}

/// A hint for an index one past the last vertex in faces whose smallest index is 1: faces
/// numbered from 1, as OBJ writes them (and MATLAB, Julia), given to a 0-based API.
fn one_based_hint(
    faces: &numpy::ndarray::ArrayView2<'_, i64>,
    index: i64,
    vertices: usize,
) -> &'static str {
    let smallest = faces.iter().copied().min().unwrap_or(0);
    if index as usize == vertices && smallest == 1 {
        " (the indices run from 1 to the vertex count: faces numbered from 1, as OBJ writes them? pass faces - 1)"
    } else {
        ""
    }
}

/// The method's parameters from the keyword arguments, as `deformseg segment` reads its flags.
#[allow(clippy::too_many_arguments)]
fn params_of(
    theta1: f64,
    theta2: f64,
    strain: &str,
    descriptor: &str,
    sigma: Option<f64>,
    compute: &str,
    memory_budget: Option<&str>,
    keep_strains: bool,
) -> PyResult<Params> {
    let strain = StrainMeasure::parse(strain).ok_or_else(|| {
        PyValueError::new_err(format!(
            "strain must be 'principal' or 'green', not {strain:?}"
        ))
    })?;
    let descriptor = Descriptor::parse(descriptor).ok_or_else(|| {
        PyValueError::new_err(format!(
            "descriptor must be 'strain', 'rotation' or 'strain+rotation', not {descriptor:?}"
        ))
    })?;
    let matrices = MatrixPath::parse(compute).ok_or_else(|| {
        PyValueError::new_err(format!(
            "compute must be 'auto', 'dense' or 'banded', not {compute:?}"
        ))
    })?;
    let memory_budget = match memory_budget {
        None => default_memory_budget(),
        Some(text) => deformseg::params::byte_size::parse(text).map_err(PyValueError::new_err)?,
    };
    Ok(Params {
        theta1,
        theta2,
        descriptor,
        strain,
        sigma,
        matrices,
        memory_budget,
        keep_strains,
        ..Params::default()
    })
}

fn method_of(name: &str) -> PyResult<Method> {
    Method::parse(name).ok_or_else(|| {
        let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        PyValueError::new_err(format!(
            "method must be one of {}, not {name:?}",
            names.join(", ")
        ))
    })
}

/// The automatic method's settings for `descriptor`: `auto_penalty` (β or `"slope"`, for
/// both its passes), `auto_smoothing` (passes of its first pass's smoothing) and
/// `auto_without` (steps left out, by name) only with it.
fn kernel_of(
    method: Method,
    auto_penalty: Option<&str>,
    auto_smoothing: Option<usize>,
    auto_without: Option<&[String]>,
    descriptor: Descriptor,
    descriptor_named: bool,
) -> PyResult<KernelParams> {
    // A descriptor named by the caller is kept whatever the mesh.
    let shipped = KernelParams {
        rotation_for_rigid_parts: !descriptor_named,
        rotation_off_rest: !descriptor_named,
        ..KernelParams::for_descriptor(descriptor)
    };
    let given = [
        ("auto_penalty", auto_penalty.is_some()),
        ("auto_smoothing", auto_smoothing.is_some()),
        ("auto_without", auto_without.is_some()),
    ];
    if let Some((name, _)) = given.into_iter().find(|&(_, is_given)| is_given)
        && method != Method::Auto
    {
        return Err(PyValueError::new_err(format!(
            "{name} is method 'auto''s; method {:?} does not use it",
            method.name()
        )));
    }
    let penalised = match auto_penalty {
        None => shipped,
        Some(text) => {
            let penalty = Penalty::parse(text).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "auto_penalty must be a positive number of frames or 'slope', not {text:?}"
                ))
            })?;
            shipped.with_penalty(penalty)
        }
    };
    let smoothed = KernelParams {
        smoothing_passes: auto_smoothing.unwrap_or(penalised.smoothing_passes),
        ..penalised
    };
    let steps = auto_without
        .unwrap_or_default()
        .iter()
        .map(|name| Step::named(name))
        .collect::<Result<Vec<Step>, String>>()
        .map_err(|message| PyValueError::new_err(format!("auto_without: {message}")))?;
    Ok(smoothed.without_all(steps))
}

/// The baselines' options from their CLI names with `_` (`pca_initial`, …, `pelt_penalty`).
fn baseline_options(given: &HashMap<String, f64>) -> PyResult<BaselineOptions> {
    let mut options = BaselineOptions::default();
    for (name, &value) in given {
        let count = || {
            if value.fract() == 0.0 && (0.0..1e15).contains(&value) {
                Ok(Some(value as usize))
            } else {
                Err(PyValueError::new_err(format!(
                    "{name} must be a whole number of frames, not {value}"
                )))
            }
        };
        match name.as_str() {
            "pca_initial" => options.pca_initial = count()?,
            "pca_lag" => options.pca_lag = count()?,
            "pca_energy" => options.pca_energy = Some(value),
            "pca_deviations" => options.pca_deviations = Some(value),
            "ppca_initial" => options.ppca_initial = count()?,
            "ppca_ahead" => options.ppca_ahead = count()?,
            "ppca_step" => options.ppca_step = count()?,
            "ppca_energy" => options.ppca_energy = Some(value),
            "ppca_horizon" => options.ppca_horizon = count()?,
            "pelt_penalty" => options.pelt_penalty = Some(value),
            other => {
                return Err(PyValueError::new_err(format!(
                    "unknown baseline option {other:?}"
                )));
            }
        }
    }
    options.validate().map_err(to_python)?;
    Ok(options)
}

/// Learns θ1 from labelled sequences (pairs of (M, V, 3) float64 C-contiguous vertices and
/// (F, k) int64 faces, with their true boundaries); the fit as JSON, as `deformseg
/// fit-theta --json` prints it.
#[pyfunction]
#[pyo3(signature = (sequences, truths, *, theta2, descriptor, strain, tolerance))]
fn fit_theta<'py>(
    py: Python<'py>,
    sequences: Vec<(PyReadonlyArray3<'py, f64>, PyReadonlyArray2<'py, i64>)>,
    truths: Vec<Vec<usize>>,
    theta2: f64,
    descriptor: &str,
    strain: &str,
    tolerance: usize,
) -> PyResult<String> {
    if sequences.is_empty() {
        return Err(PyValueError::new_err(
            "no sequences: give at least one (vertices, faces) pair and its truth",
        ));
    }
    if sequences.len() != truths.len() {
        return Err(PyValueError::new_err(format!(
            "{} sequences but {} truths: give one truth per sequence",
            sequences.len(),
            truths.len()
        )));
    }
    let params = params_of(
        deformseg::params::DEFAULT_THETA1,
        theta2,
        strain,
        descriptor,
        None,
        "dense",
        None,
        false,
    )?
    .validate()
    .map_err(to_python)?;
    let mut borrowed = Vec::with_capacity(sequences.len());
    for (vertices, faces) in &sequences {
        let shape = vertices.shape().to_vec();
        if shape[2] != 3 || shape[0] < 2 {
            return Err(PyValueError::new_err(format!(
                "each sequence's vertices must have shape (M ≥ 2, V, 3), not {shape:?}"
            )));
        }
        let values = vertices.as_slice().map_err(|_| {
            PyValueError::new_err("vertices must be C-contiguous (deformseg.fit_theta copies it)")
        })?;
        borrowed.push((values, topology_of(faces, shape[1])?, shape[0]));
    }
    let fitted = without_gil(py, None, || {
        let frames: Vec<ArrayFrames<'_>> = borrowed
            .into_iter()
            .map(|(values, topology, count)| {
                ArrayFrames::new(topology, FlatCoordinates::Double(values), count)
            })
            .collect::<deformseg::Result<_>>()?;
        let truths: Vec<Vec<usize>> = truths
            .into_iter()
            .zip(&frames)
            .enumerate()
            .map(|(index, (truth, source))| {
                let name = format!("truths[{index}]");
                boundaries_within(truth, Some(source.frame_count()), &name)
            })
            .collect::<deformseg::Result<_>>()?;
        let labelled: Vec<Labelled<'_>> = frames
            .iter()
            .zip(&truths)
            .map(|(source, truth)| (source as &dyn FrameSource, truth.as_slice(), params))
            .collect();
        fit_sequences(&labelled, tolerance, &Silent)
    })?;
    serde_json::to_string(&fitted).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// What `segment` returns to the Python side: the CLI's JSON, then D_f, D_s and the raw
/// descriptor values when asked for (and computed).
type Segmented<'py> = (
    String,
    Option<Bound<'py, PyAny>>,
    Option<Bound<'py, PyAny>>,
    Option<Bound<'py, PyAny>>,
);

/// [`segment`]'s options, checked once, before any array is read (as linfa's Params become
/// ValidParams): `deformseg.segment` hands them to [`segment`], and `deformseg.segment_many`
/// checks a batch's with them before it reads any input.
#[pyclass(frozen)]
struct Options {
    method: Method,
    features: FeatureKind,
    baselines: BaselineOptions,
    params: ValidParams,
    kernel: KernelParams,
    auto_theta1: bool,
    matrices: bool,
    strains: bool,
}

/// [`segment`]'s options (all but the arrays, the reference and the threads), checked as
/// `deformseg segment` checks its flags: the method's parameters, the automatic method's
/// settings and the baselines' options.
#[pyfunction]
#[pyo3(signature = (*, method, theta1, auto_theta1, theta2, strain, descriptor, sigma, compute, memory_budget, matrices, strains, features, baselines, auto_penalty=None, auto_smoothing=None, auto_without=None))]
#[allow(clippy::too_many_arguments)]
fn options(
    method: &str,
    theta1: f64,
    auto_theta1: bool,
    theta2: f64,
    strain: &str,
    descriptor: Option<String>,
    sigma: Option<f64>,
    compute: &str,
    memory_budget: Option<&str>,
    matrices: bool,
    strains: bool,
    features: &str,
    baselines: HashMap<String, f64>,
    auto_penalty: Option<String>,
    auto_smoothing: Option<usize>,
    auto_without: Option<Vec<String>>,
) -> PyResult<Options> {
    let method = method_of(method)?;
    let features = FeatureKind::parse(features).ok_or_else(|| {
        PyValueError::new_err(format!(
            "features must be 'strains' or 'positions', not {features:?}"
        ))
    })?;
    let baselines = baseline_options(&baselines)?;
    if let Some((option, readers)) = baselines.unused_by(method) {
        return Err(PyValueError::new_err(format!(
            "{} is read by method {readers}; method {:?} does not use it",
            option.replace('-', "_"),
            method.name()
        )));
    }
    let named_descriptor = descriptor;
    let mut params = params_of(
        theta1,
        theta2,
        strain,
        named_descriptor.as_deref().unwrap_or("strain"),
        sigma,
        compute,
        memory_budget,
        strains,
    )?;
    let kernel = kernel_of(
        method,
        auto_penalty.as_deref(),
        auto_smoothing,
        auto_without.as_deref(),
        params.descriptor,
        named_descriptor.is_some(),
    )?;
    if matrices {
        if !matches!(method, Method::Paper | Method::Auto) {
            return Err(PyValueError::new_err(format!(
                "matrices=True returns the paper's D_f and D_s (of its descriptors, for method \
                 'auto'); method {:?} has none",
                method.name()
            )));
        }
        if params.matrices == MatrixPath::Banded {
            return Err(PyValueError::new_err(
                "matrices=True needs the dense matrices: leave out compute='banded'",
            ));
        }
        params.matrices = MatrixPath::Dense;
        params.keep_frame_dissimilarity = true;
    }
    let params = params.validate().map_err(to_python)?;
    Ok(Options {
        method,
        features,
        baselines,
        params,
        kernel,
        auto_theta1,
        matrices,
        strains,
    })
}

/// Segments M frames of V vertices: `vertices` (M, V, 3) float32 or float64, C-contiguous,
/// and `faces` (F, k) int64 (triangles, or polygons of k corners). The Python wrapper
/// `deformseg.segment` documents every option.
#[pyfunction]
#[pyo3(signature = (vertices, faces, *, options, reference, reference_mesh, threads))]
fn segment<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: PyReadonlyArray2<'py, i64>,
    options: &Bound<'py, Options>,
    reference: usize,
    reference_mesh: Option<PathBuf>,
    threads: Option<usize>,
) -> PyResult<Segmented<'py>> {
    let Options {
        method,
        features,
        baselines,
        params,
        kernel,
        auto_theta1,
        matrices,
        strains,
    } = *options.get();
    let doubles = vertices.extract::<PyReadonlyArray3<'py, f64>>().ok();
    let singles = vertices.extract::<PyReadonlyArray3<'py, f32>>().ok();
    let (shape, coordinates, double) = match (&doubles, &singles) {
        (Some(array), _) => (
            array.shape().to_vec(),
            array.as_slice().ok().map(FlatCoordinates::Double),
            true,
        ),
        (None, Some(array)) => (
            array.shape().to_vec(),
            array.as_slice().ok().map(FlatCoordinates::Single),
            false,
        ),
        (None, None) => {
            return Err(PyValueError::new_err(
                "vertices must be a float32 or float64 array of shape (M, V, 3)",
            ));
        }
    };
    if shape[2] != 3 {
        return Err(PyValueError::new_err(format!(
            "vertices must have shape (M, V, 3), not {shape:?}"
        )));
    }
    if shape[0] == 0 {
        return Err(PyValueError::new_err(
            "vertices holds no frame: a deforming mesh needs at least 1",
        ));
    }
    let coordinates = coordinates.ok_or_else(|| {
        PyValueError::new_err(
            "vertices must be C-contiguous and aligned (deformseg.segment copies it first)",
        )
    })?;
    let topology = topology_of(&faces, shape[1])?;
    let params = params.for_precision(double);
    let segmentation: Segmentation = without_gil(py, threads, || {
        let frames = ArrayFrames::new(topology, coordinates, shape[0])?;
        let reference = match reference_mesh {
            Some(path) => Reference::Mesh {
                name: path.display().to_string(),
                positions: mesh_file::open(&path)?.positions,
            },
            None if reference >= frames.frame_count() => {
                return Err(deformseg::Error::ReferenceOutOfRange {
                    index: reference,
                    frames: frames.frame_count(),
                });
            }
            None => Reference::Frame(reference),
        };
        let request = Request {
            method,
            params: &params,
            auto_theta1,
            baselines,
            features,
            kernel,
        };
        // The automatic method's matrices are the paper's of the descriptors it segmented
        // on, computed after it; refused before it runs when they would not fit.
        let auto_matrices = matrices && method == Method::Auto;
        if auto_matrices {
            let hint = "matrices=True with method='auto' computes them: leave it out, or give \
                        a larger memory_budget";
            check_dense_memory(frames.frame_count(), &params, hint)?;
        }
        let mut segmentation = segment_source(&frames, &reference, &request, &Silent)?;
        if auto_matrices {
            let summary = &segmentation.summary;
            let analysis = matrices_for_auto(&frames, &reference, &params, summary, &Silent)?;
            segmentation.analysis = Some(analysis);
        }
        Ok(segmentation)
    })?;
    let json = segmentation.summary.to_json();
    // The analysis keeps upper triangles; the arrays are the full symmetric matrices,
    // unpacked into full squares and handed to numpy without a copy.
    let mut analysis = segmentation.analysis;
    let square = |matrix: Option<deformseg::dissimilarity::symmetric::SymmetricMatrix>| {
        matrix
            .filter(|_| matrices)
            .map(|m| {
                let size = m.size();
                PyArray1::from_vec(py, m.into_square().into_row_major())
                    .reshape([size, size])
                    .map(Bound::into_any)
            })
            .transpose()
    };
    let frame = square(analysis.as_mut().and_then(|a| a.frame_dissimilarity.take()))?;
    let within = square(analysis.as_mut().and_then(|a| a.within_segment.take()))?;
    let raw = analysis
        .as_ref()
        .and_then(|a| a.strains.as_ref())
        .filter(|_| strains)
        .map(|s| {
            PyArray1::from_slice(py, s.as_slice())
                .reshape([s.frames(), s.triangles()])
                .map(Bound::into_any)
        })
        .transpose()?;
    Ok((json, frame, within, raw))
}

/// Reads any input the CLI reads, one path or a list of frame files in time order:
/// (vertices (M, V, 3) float64, faces (F, 3) int64, info JSON).
#[pyfunction]
#[pyo3(signature = (paths, *, topology=None, fps=30.0, animation=None, gltf_buffers_anywhere=false, dataset=None, objects=Vec::new()))]
// One parameter per keyword of `deformseg.read`, as `options` takes `segment`'s.
#[allow(clippy::too_many_arguments)]
fn read<'py>(
    py: Python<'py>,
    paths: Vec<PathBuf>,
    topology: Option<PathBuf>,
    fps: f64,
    animation: Option<String>,
    gltf_buffers_anywhere: bool,
    dataset: Option<String>,
    objects: Vec<String>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, String)> {
    if !(fps.is_finite() && fps > 0.0) {
        return Err(PyValueError::new_err(format!(
            "fps must be a positive number, not {fps}"
        )));
    }
    let options = InputOptions {
        topology,
        gltf: GltfOptions {
            fps,
            animation,
            buffers_outside_folder: gltf_buffers_anywhere,
            objects: objects.clone(),
        },
        hdf5: Hdf5Options { dataset },
        alembic: AlembicOptions {
            objects: objects.clone(),
        },
        usd: UsdOptions { objects },
    };
    let (values, faces, frames, vertices, info) = without_gil(py, None, || {
        let input = open(&paths, &options)?;
        let source = input.source();
        let (frames, vertices) = (source.frame_count(), source.topology().vertex_count);
        check_array_memory(frames, vertices)?;
        let mut values: Vec<f64> = Vec::with_capacity(frames * vertices * 3);
        for index in 0..frames {
            let frame = source.frame(index).map_err(|e| e.in_frame(index))?;
            values.extend(frame.iter().flatten());
        }
        let faces: Vec<i64> = source
            .topology()
            .triangles
            .iter()
            .flatten()
            .map(|&i| i64::from(i))
            .collect();
        let info = serde_json_info(&input, frames, vertices);
        Ok((values, faces, frames, vertices, info))
    })?;
    let triangles = faces.len() / 3;
    let vertices_array = PyArray1::from_vec(py, values).reshape([frames, vertices, 3])?;
    let faces_array = PyArray1::from_vec(py, faces).reshape([triangles, 3])?;
    Ok((vertices_array.into_any(), faces_array.into_any(), info))
}

/// Refuses, before allocating it, an array of `frames` × `vertices` × 3 `f64` larger than
/// the machine's memory: the allocation would abort the Python process. The command line
/// reads such an input frame by frame, in bounded memory.
fn check_array_memory(frames: usize, vertices: usize) -> deformseg::Result<()> {
    let needed = (frames as u128) * (vertices as u128) * 24;
    let Some(machine) = deformseg::params::machine_memory() else {
        return Ok(());
    };
    if needed <= u128::from(machine) {
        return Ok(());
    }
    Err(deformseg::Error::OverMemoryBudget {
        what: format!("reading {frames} frames of {vertices} vertices as one float64 array"),
        needed: u64::try_from(needed).unwrap_or(u64::MAX),
        budget: machine,
        hint: "that is more than this machine's memory: read fewer frames (a glTF at a lower \
               fps, or one animation) or segment the file with the deformseg command, which \
               reads it frame by frame",
    })
}

/// What an input says about itself, as JSON: format, frame rate, clips, notices.
fn serde_json_info(input: &deformseg::io::input::Input, frames: usize, vertices: usize) -> String {
    serde_json::json!({
        "format": input.format.name(),
        "frames": frames,
        "vertices": vertices,
        "frame_rate": input.frame_rate,
        "double_precision": input.double_precision,
        "clips": input.clips,
        "meshes": input.meshes,
        "notices": input.notices.iter().map(|n| in_python_terms(n)).collect::<Vec<_>>(),
    })
    .to_string()
}

/// Precision, recall, F1 and the rest of `found` against `truth` (first frames of segments),
/// as JSON.
#[pyfunction]
#[pyo3(signature = (found, truth, *, tolerance=3, frames=None))]
fn evaluate(
    found: Vec<usize>,
    truth: Vec<usize>,
    tolerance: usize,
    frames: Option<usize>,
) -> PyResult<String> {
    let found = boundaries_within(found, frames, "found").map_err(to_python)?;
    let truth = boundaries_within(truth, frames, "truth").map_err(to_python)?;
    let frames = frames.unwrap_or_else(|| found.iter().chain(&truth).max().map_or(1, |m| m + 1));
    let scores = score(&found, &truth, frames, tolerance);
    serde_json::to_string(&scores).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// Boundaries as a truth file's list is read (sorted, once each, 0 added: `deformseg
/// evaluate --truth` and `fit-theta` read them so), refused when one lies at or past the
/// last of `frames` (when known); `name` says which list in the error.
fn boundaries_within(
    boundaries: Vec<usize>,
    frames: Option<usize>,
    name: &str,
) -> deformseg::Result<Vec<usize>> {
    let truth = Truth::from_boundaries(boundaries);
    if let Some(frames) = frames {
        truth.check_frames(frames, std::path::Path::new(name))?;
    }
    Ok(truth.boundaries)
}

/// The validated form of the defaults, for the wrapper's docstrings and checks: θ1, θ2 and
/// the automatic method's smoothing passes.
#[pyfunction]
fn defaults() -> (f64, f64, usize) {
    let params: ValidParams = Params::default()
        .validate()
        .expect("the defaults are valid");
    let passes = KernelParams::default().smoothing_passes;
    (params.theta1(), params.theta2(), passes)
}

/// The extension module.
#[pymodule]
fn _deformseg(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("FormatError", m.py().get_type::<FormatError>())?;
    m.add_function(wrap_pyfunction!(segment, m)?)?;
    m.add_function(wrap_pyfunction!(read, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(fit_theta, m)?)?;
    m.add_function(wrap_pyfunction!(defaults, m)?)?;
    m.add_function(wrap_pyfunction!(in_python_terms, m)?)?;
    m.add_function(wrap_pyfunction!(options, m)?)?;
    m.add_class::<Options>()?;
    Ok(())
}
