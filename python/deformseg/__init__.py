"""Temporal segmentation of deforming meshes (Luo, Seo, Cordier): numpy arrays in, segments out.

A thin layer over the Rust library (``deformseg._deformseg``): every computation, check and
message is the library's, the same as the ``deformseg`` command line's. See docs/python.md.

>>> import numpy as np, deformseg
>>> faces = np.array([[0, 1, 2]])
>>> rest = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
>>> frames = np.stack([rest * (1.0 + 0.1 * (t >= 5)) for t in range(10)])
>>> deformseg.segment(frames, faces, theta2=0.0).boundaries
[0, 5]
"""

from __future__ import annotations

import inspect
import json
import numbers
import os
import warnings
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
from numpy.typing import NDArray

from . import _deformseg
from ._deformseg import FormatError

__version__: str = _deformseg.__version__

__all__ = [
    "FormatError",
    "Notice",
    "Segment",
    "Segmentation",
    "SegmentationFailure",
    "__version__",
    "defaults",
    "evaluate",
    "fit_theta",
    "read",
    "segment",
    "segment_many",
]

_DEFAULT_THETA1, _DEFAULT_THETA2, _DEFAULT_AUTO_SMOOTHING = _deformseg.defaults()


class Notice(UserWarning):
    """What the library says of an input or a result that its user should know (the CLI's
    ``deformseg: note:`` lines): no deformation, a mesh of rigid parts measured with the
    rotation, skin weights normalised, an array read whole. :func:`segment` and :func:`read` issue each
    as a warning of this class, and also return them (``Segmentation.notices``,
    ``info["notices"]``); ``warnings.simplefilter("ignore", deformseg.Notice)`` silences them.
    """


def _issue(notices: Sequence[str]) -> None:
    # stacklevel 3: the warning names the line that called segment() or read().
    for notice in notices:
        warnings.warn(notice, Notice, stacklevel=3)


def defaults() -> Dict[str, Union[float, int]]:
    """The library's defaults (the CLI's) as :func:`segment` takes them when they are not
    given: the paper's ``theta1`` and ``theta2`` and the automatic method's
    ``auto_smoothing``. For front ends that show them, such as the Blender add-on, so that
    the values live once, in the library. A copy: changing it changes nothing.

    >>> import deformseg
    >>> sorted(deformseg.defaults())
    ['auto_smoothing', 'theta1', 'theta2']
    """
    return {
        "theta1": _DEFAULT_THETA1,
        "theta2": _DEFAULT_THETA2,
        "auto_smoothing": _DEFAULT_AUTO_SMOOTHING,
    }


@dataclass(frozen=True)
class Segment:
    """One segment: first and last frame (0-based, inclusive) and its length in frames."""

    start: int
    end: int
    frames: int


@dataclass(frozen=True)
class Segmentation:
    """The result of :func:`segment`: the CLI's JSON (``to_dict()``) and, on request, arrays.
    ``notices`` are what the CLI prints as ``deformseg: note:`` (also issued as
    :class:`Notice` warnings), ``[]`` when there is nothing to say."""

    boundaries: List[int]
    segments: List[Segment]
    rho: Optional[float]
    max_dissimilarity: Optional[float]
    sigma: Optional[float]
    degenerate_triangles: int
    strengths: Optional[List[Optional[float]]] = None
    notices: List[str] = field(default_factory=list)
    frame_dissimilarity: Optional[NDArray[Any]] = None
    within_segment: Optional[NDArray[Any]] = None
    strains: Optional[NDArray[Any]] = None
    _document: Dict[str, Any] = field(default_factory=dict, repr=False)

    def to_dict(self) -> Dict[str, Any]:
        """The document ``deformseg segment --json`` prints, identical."""
        document: Dict[str, Any] = json.loads(json.dumps(self._document))
        return document

    @classmethod
    def _from(cls, text: str, arrays: Tuple[Any, Any, Any]) -> "Segmentation":
        document = json.loads(text)
        parameters = document.get("parameters") or {}
        return cls(
            boundaries=list(document["boundaries"]),
            segments=[Segment(s["start"], s["end"], s["frames"]) for s in document["segments"]],
            rho=parameters.get("rho"),
            max_dissimilarity=parameters.get("max_dissimilarity"),
            sigma=parameters.get("sigma"),
            degenerate_triangles=document["degenerate_triangles"],
            strengths=document.get("strengths"),
            # In Python's terms (compute="banded", not --compute banded); to_dict() keeps
            # the CLI's document as it prints it.
            notices=[_deformseg.in_python_terms(n) for n in document.get("notices", [])],
            frame_dissimilarity=arrays[0],
            within_segment=arrays[1],
            strains=arrays[2],
            _document=document,
        )


def _vertices(vertices: Any) -> NDArray[Any]:
    array = np.asarray(vertices)
    if array.ndim != 3 or array.shape[-1] != 3:
        raise ValueError(f"vertices must have shape (M, V, 3), not {array.shape}")
    if array.dtype == np.float16:
        # As the command line refuses a float16 .npz: widening cannot undo the rounding.
        raise ValueError(
            "vertices are float16, whose positions keep about 3 significant digits: their "
            "rounding alone strains a triangle by up to about 1e-2, which cannot be told from "
            "deformation; give positions of float32 or float64 precision"
        )
    if array.dtype not in (np.float32, np.float64):
        if not np.issubdtype(array.dtype, np.number) or np.iscomplexobj(array):
            raise ValueError(f"vertices must hold real numbers, not {array.dtype}")
        array = array.astype(np.float64)
    # C-contiguous, aligned arrays go through untouched (float64 ones are read in place);
    # others (slices, Fortran order, unaligned buffers from pickle) are copied once.
    return np.require(array, requirements=["C", "A"])


def _faces(faces: Any) -> NDArray[Any]:
    try:
        array = np.asarray(faces)
    except ValueError:
        # NumPy refuses a list of polygons of different sizes as "inhomogeneous".
        raise ValueError(
            "faces must be an (F, 3) array of triangles, or (F, k) of polygons of k corners "
            "each: polygons of different sizes must be split into triangles first"
        ) from None
    if array.ndim != 2 or array.shape[-1] < 3:
        raise ValueError(
            f"faces must have shape (F, 3), or (F, k) for polygons of k >= 3 corners, "
            f"not {array.shape}"
        )
    if not np.issubdtype(array.dtype, np.integer):
        raise ValueError(f"faces must hold integer vertex indices, not {array.dtype}")
    return np.require(array, dtype=np.int64, requirements=["C", "A"])


def segment(
    vertices: Any,
    faces: Any,
    *,
    method: str = "paper",
    theta1: Union[float, str] = _DEFAULT_THETA1,
    theta2: float = _DEFAULT_THETA2,
    reference: Union[int, str, "os.PathLike[str]"] = 0,
    strain: str = "principal",
    descriptor: Optional[str] = None,
    sigma: Optional[float] = None,
    compute: str = "auto",
    memory_budget: Optional[Union[str, int]] = None,
    matrices: bool = False,
    strains: bool = False,
    threads: Optional[int] = None,
    features: str = "strains",
    pca_initial: Optional[int] = None,
    pca_lag: Optional[int] = None,
    pca_energy: Optional[float] = None,
    pca_deviations: Optional[float] = None,
    ppca_initial: Optional[int] = None,
    ppca_ahead: Optional[int] = None,
    ppca_step: Optional[int] = None,
    ppca_energy: Optional[float] = None,
    ppca_horizon: Optional[int] = None,
    pelt_penalty: Optional[float] = None,
    auto_penalty: Optional[Union[float, str]] = None,
    auto_smoothing: Optional[int] = None,
    auto_without: Optional[Union[str, Sequence[str]]] = None,
) -> Segmentation:
    """Segments a deforming mesh in time, as ``deformseg segment`` does.

    vertices: (M, V, 3) float32 or float64 (other real dtypes are converted); faces: (F, 3)
    integer vertex indices, or (F, k) for polygons of k corners each (quads of a cloth grid),
    fanned from their first corner into k − 2 triangles as OBJ faces are. Options have the CLI's names and meanings: ``method`` one of
    paper, auto (no per-sequence parameter), pca, ppca, pca-both, pelt; ``auto_penalty``
    (auto only) a penalty per segment in frames or ``"slope"``; ``auto_smoothing`` (auto
    only) the passes by which its first pass smooths each frame over the mesh (0: none);
    ``auto_without`` (auto only) steps to leave out, by the CLI's names (``rigid-parts``,
    ``unpaid``, ``rest``, ``second-pass-rotation``, ``strain-when-stronger``, ``cuts``,
    ``blends``, ``hold-oscillation``, ``hold-edges``; docs/method.md);
    ``theta1`` a number in (0, 1] or ``"auto"``;
    ``descriptor`` strain, rotation or strain+rotation (unset: strain, and with method auto
    rotation for a mesh of rigid parts, whose strain sees only seams, and strain+rotation for
    the second pass of a sequence that is no face's expressions); ``compute`` auto, dense
    or banded;
    ``memory_budget`` a size such as ``"1GB"`` or a number of bytes; ``reference`` a frame
    index (negative counts from the end: -1 is the last frame) or a rest mesh file (OBJ,
    PLY, OFF) with the sequence's vertices; ``features``
    (``strains`` or ``positions``) and the ``pca_*``, ``ppca_*`` and ``pelt_penalty``
    options are the baselines' (unset: scaled to the sequence), which ignore ``theta1``. ``matrices=True``
    returns D_f and D_s as (M, M) arrays (with method auto, the paper's matrices of the
    descriptors it segmented on, computed after it), ``strains=True`` the raw descriptor values: (M, N)
    with strain, (M, 3N) with the rotation vectors, (M, 4N) with both (strains first).
    The GIL is released while the library computes, on every core (the process's shared
    thread pool) or, with ``threads=k``, on k threads of the call's own, so that calls from
    several Python threads run side by side.
    """
    options = _options(
        method=method,
        theta1=theta1,
        theta2=theta2,
        strain=strain,
        descriptor=descriptor,
        sigma=sigma,
        compute=compute,
        memory_budget=memory_budget,
        matrices=matrices,
        strains=strains,
        features=features,
        baselines=dict(
            pca_initial=pca_initial,
            pca_lag=pca_lag,
            pca_energy=pca_energy,
            pca_deviations=pca_deviations,
            ppca_initial=ppca_initial,
            ppca_ahead=ppca_ahead,
            ppca_step=ppca_step,
            ppca_energy=ppca_energy,
            ppca_horizon=ppca_horizon,
            pelt_penalty=pelt_penalty,
        ),
        auto_penalty=auto_penalty,
        auto_smoothing=auto_smoothing,
        auto_without=auto_without,
    )
    array = _vertices(vertices)
    if isinstance(reference, (str, os.PathLike)):
        frame, mesh = 0, os.fspath(reference)
    else:
        frame, mesh = _frame_index(reference, array.shape[0]), None
    text, *arrays = _deformseg.segment(
        array,
        _faces(faces),
        options=_deformseg.options(**options),
        reference=frame,
        reference_mesh=mesh,
        threads=None if threads is None else _count("threads", threads, 1),
    )
    result = Segmentation._from(text, (arrays[0], arrays[1], arrays[2]))
    _issue(result.notices)
    return result


# segment()'s keyword options, their defaults, and those that are the baselines': what
# _check_options completes a batch's options with, read from the signature so that each
# default is written once.
_SEGMENT_DEFAULTS: Dict[str, Any] = {
    name: parameter.default
    for name, parameter in inspect.signature(segment).parameters.items()
    if parameter.kind is inspect.Parameter.KEYWORD_ONLY
}
_SEGMENT_KEYWORDS = tuple(_SEGMENT_DEFAULTS)
_BASELINE_KEYWORDS = tuple(n for n in _SEGMENT_KEYWORDS if n.startswith(("pca_", "ppca_", "pelt_")))
for _name in _BASELINE_KEYWORDS + ("reference", "threads"):
    del _SEGMENT_DEFAULTS[_name]


def _options(
    *,
    method: str,
    theta1: Union[float, str],
    theta2: float,
    strain: str,
    descriptor: Optional[str],
    sigma: Optional[float],
    compute: str,
    memory_budget: Optional[Union[str, int]],
    matrices: bool,
    strains: bool,
    features: str,
    baselines: Dict[str, Any],
    auto_penalty: Optional[Union[float, str]],
    auto_smoothing: Optional[int],
    auto_without: Optional[Union[str, Sequence[str]]],
) -> Dict[str, Any]:
    """:func:`segment`'s options (all but the arrays, ``reference`` and ``threads``) as the
    extension's ``options`` takes them, which checks them."""
    if isinstance(theta1, str):
        if theta1 != "auto":
            raise ValueError(f"theta1 must be a number in (0, 1] or 'auto', not {theta1!r}")
        auto, value = True, _DEFAULT_THETA1
    else:
        auto, value = False, float(theta1)
    return dict(
        method=method,
        theta1=value,
        auto_theta1=auto,
        theta2=float(theta2),
        strain=strain,
        descriptor=descriptor,
        sigma=None if sigma is None else float(sigma),
        compute=compute,
        memory_budget=None if memory_budget is None else str(memory_budget),
        matrices=matrices,
        strains=strains,
        features=features,
        baselines={name: float(value) for name, value in baselines.items() if value is not None},
        auto_penalty=None if auto_penalty is None else str(auto_penalty),
        auto_smoothing=None if auto_smoothing is None else _count("auto_smoothing", auto_smoothing, 0),
        auto_without=None if auto_without is None else _step_names(auto_without),
    )


# read()'s options, which segment_many passes to it for each path.
_READING = ("topology", "fps", "animation", "gltf_buffers_anywhere", "dataset", "objects")
_PER_SEQUENCE = ("reference", "threads")


def _check_options(options: Dict[str, Any]) -> None:
    """Raises what :func:`segment` would raise of these options (an unknown keyword, a value
    out of range, options that do not go together) before any input is read, so that a
    batch with a typo fails once, not once per input, as ``deformseg segment-many`` does.
    Of ``reference`` only the type is checked (whether it is past the last frame depends on
    each sequence); ``threads`` as :func:`segment` checks it; the reading options are left
    to each :func:`read`."""
    unknown = set(options) - set(_SEGMENT_KEYWORDS) - set(_READING)
    if unknown:
        raise TypeError(f"segment() got unexpected keyword arguments: {', '.join(sorted(unknown))}")
    if options.get("threads") is not None:
        _count("threads", options["threads"], 1)
    reference = options.get("reference", 0)
    if not isinstance(reference, (str, os.PathLike)):
        _frame_index(reference, 2**62)  # its type here; whether it is past the last frame, per sequence
    given = {k: v for k, v in options.items() if k not in _READING and k not in _PER_SEQUENCE}
    chosen = {**_SEGMENT_DEFAULTS, **given}
    baselines = {name: chosen.pop(name, None) for name in _BASELINE_KEYWORDS}
    _deformseg.options(**_options(baselines=baselines, **chosen))


def _count(name: str, value: Any, least: int) -> int:
    """``value`` as a count of at least ``least``: an int, not a bool or a fraction (the
    extension would say only "can't convert negative int to unsigned" of a negative one)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an int, not {value!r}")
    if value < least:
        raise ValueError(f"{name} must be at least {least}, not {value}")
    return int(value)


def _frame_index(reference: Any, frames: int) -> int:
    """``reference`` as a frame index, counted from the end when negative as Python indexes
    (-1 the last frame); the library says when it is past the last."""
    if isinstance(reference, bool) or not isinstance(reference, numbers.Integral):
        raise TypeError(
            f"reference must be a frame index (an int) or a rest mesh file, not {reference!r}"
        )
    index = int(reference)
    if index < 0:
        if index + frames < 0:
            raise ValueError(
                f"reference frame {index} does not exist: the sequence has {frames} frames"
            )
        index += frames
    return index


def _step_names(steps: Union[str, Sequence[str]]) -> List[str]:
    """``auto_without``'s steps as a list of names: a sequence of them, or one string of
    comma-separated names as the CLI takes them."""
    if isinstance(steps, str):
        return [name for name in steps.split(",") if name]
    return [str(name) for name in steps]


def _object_names(objects: Optional[Union[str, Sequence[str]]]) -> List[str]:
    """``objects`` as a list of names: one name or path alone, or a sequence of them."""
    if objects is None:
        return []
    if isinstance(objects, str):
        return [objects]
    return [str(name) for name in objects]


def read(
    path: Union[str, "os.PathLike[str]", Sequence[Union[str, "os.PathLike[str]"]]],
    *,
    topology: Optional[Union[str, os.PathLike[str]]] = None,
    fps: float = 30.0,
    animation: Optional[str] = None,
    gltf_buffers_anywhere: bool = False,
    dataset: Optional[str] = None,
    objects: Optional[Union[str, Sequence[str]]] = None,
) -> Tuple[NDArray[Any], NDArray[Any], Dict[str, Any]]:
    """Reads any input the CLI reads: (vertices (M, V, 3) float64, faces (F, 3) int64, info).

    ``path`` is one file or folder, or a list of frame files in time order (as
    ``sorted(glob(...))`` gives them, or the CLI's ``deformseg segment f1.obj f2.obj``).
    ``topology`` gives the triangles of a point cache (PC2, MDD), .npy or HDF5 file without
    ``faces``; ``dataset`` names an HDF5 file's vertex dataset (DFAUST's registrations hold
    one a sequence, such as ``"50002_chicken_wings"``); ``fps`` and
    ``animation`` choose how a glTF is sampled; ``gltf_buffers_anywhere`` lets a .gltf's
    buffer name a file outside its folder (refused by default, as by the CLI's
    ``--gltf-buffers-anywhere``: a downloaded model should not make it read other files).
    ``objects`` reads only an Alembic archive's or a USD stage's meshes (hidden or not) or a
    glTF scene's mesh nodes at or under these objects: each a path from the top
    (``"/Sheet"``) or an object's name (``"Grid"``), as the CLI's ``--object``; by default
    every mesh but an Alembic or USD mesh hidden at every frame and a USD guide or proxy.
    ``info`` says the format, frame rate, clips (a glTF's animations, with their first and
    last frames), meshes (an Alembic archive's, a USD stage's or a glTF's, each with its ``name``, ``first_vertex``,
    ``vertices``, ``first_triangle`` and ``triangles`` among the joined ones) and notices
    (each also issued as a :class:`Notice` warning).
    """
    paths = [path] if isinstance(path, (str, os.PathLike)) else list(path)
    vertices, faces, info = _deformseg.read(
        [os.fspath(p) for p in paths],
        topology=None if topology is None else os.fspath(topology),
        fps=float(fps),
        animation=animation,
        gltf_buffers_anywhere=bool(gltf_buffers_anywhere),
        dataset=dataset,
        objects=_object_names(objects),
    )
    described: Dict[str, Any] = json.loads(info)
    _issue(described.get("notices", []))
    return vertices, faces, described


def evaluate(
    found: Sequence[int], truth: Sequence[int], tolerance: int = 3, frames: Optional[int] = None
) -> Dict[str, float]:
    """Precision, recall, F1, missed, extra and Hausdorff distance of boundaries ``found``
    against ``truth`` (first frames of segments, both starting with 0), matched one to one
    within ``tolerance`` frames, as ``deformseg evaluate`` scores them. Each list is read
    as a truth file's (sorted, 0 added); with ``frames``, a boundary at or past the last
    frame is a ``ValueError``."""
    scores: Dict[str, float] = json.loads(
        _deformseg.evaluate(
            _boundaries("found", found),
            _boundaries("truth", truth),
            tolerance=_count("tolerance", tolerance, 0),
            frames=None if frames is None else _count("frames", frames, 1),
        )
    )
    return scores


def _boundaries(name: str, values: Sequence[int]) -> List[int]:
    """``values`` as frame numbers: ints of at least 0 (the extension would say only "can't
    convert negative int to unsigned", or take 36.0 for a frame)."""
    return [_count(f"{name}[{index}]", value, 0) for index, value in enumerate(values)]


def fit_theta(
    sequences: Sequence[Tuple[Any, Any]],
    truths: Sequence[Sequence[int]],
    *,
    theta2: float = _DEFAULT_THETA2,
    descriptor: str = "strain",
    strain: str = "principal",
    tolerance: int = 3,
) -> Dict[str, Any]:
    """Learns θ1 from labelled sequences, as ``deformseg fit-theta --json``: ``sequences``
    are ``(vertices, faces)`` pairs, ``truths`` their true boundaries (first frames of
    segments, from 0; each read as a truth file's list, sorted, 0 added). Returns ``theta1``
    (one value to use), ``best`` (the interval of best mean F1), ``f1`` and ``curve`` (mean
    F1 per θ1 interval)."""
    arrays = [
        (np.require(_vertices(vertices), np.float64, ["C", "A"]), _faces(faces))
        for vertices, faces in sequences
    ]
    fitted: Dict[str, Any] = json.loads(
        _deformseg.fit_theta(
            arrays,
            [_boundaries(f"truths[{index}]", truth) for index, truth in enumerate(truths)],
            theta2=float(theta2),
            descriptor=descriptor,
            strain=strain,
            tolerance=_count("tolerance", tolerance, 0),
        )
    )
    return fitted


@dataclass(frozen=True)
class SegmentationFailure:
    """An input of :func:`segment_many` that failed: its exception, in its place."""

    input: Any
    error: BaseException


Input = Union[str, os.PathLike[str], Tuple[Any, Any]]


def _segment_one(item: Input, options: Dict[str, Any]) -> Union[Segmentation, SegmentationFailure]:
    reading = {k: options.pop(k) for k in _READING if k in options}
    try:
        if isinstance(item, tuple):
            vertices, faces = item
        else:
            vertices, faces, _ = read(item, **reading)
        return segment(vertices, faces, **options)
    except Exception as error:  # one input's failure must not stop the others
        return SegmentationFailure(item, error)


def segment_many(
    inputs: Sequence[Input], *, workers: Optional[int] = None, **options: Any
) -> List[Union[Segmentation, SegmentationFailure]]:
    """Segments many sequences in parallel on this machine, results in input order.

    Each input is a path (read with :func:`read`; pass ``topology``, ``fps``, ``animation``,
    ``gltf_buffers_anywhere``, ``dataset`` or ``objects`` among the options for that) or a ``(vertices, faces)``
    pair. A failing input gives a :class:`SegmentationFailure` in its place. ``workers`` sequences (default:
    the machine's cores) run at once, each on a thread of its own: the library releases the
    GIL, so they run in parallel. A bad option (an unknown keyword, a value out of range) is
    raised once, before any input is read.
    """
    _check_options(options)
    workers = workers or os.cpu_count() or 1
    options.setdefault("threads", 1)
    with ThreadPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(lambda item: _segment_one(item, dict(options)), inputs))
