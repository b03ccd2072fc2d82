"""Type stubs of the compiled extension; the documented API is in deformseg/__init__.py."""

from typing import Any, Dict, List, Optional, Tuple

import numpy as np
from numpy.typing import NDArray

__version__: str

class FormatError(OSError):
    """A file that cannot be read as the format it claims (the message names file, line or frame)."""

class Options:
    """segment()'s options, checked."""

def options(
    *,
    method: str,
    theta1: float,
    auto_theta1: bool,
    theta2: float,
    strain: str,
    descriptor: Optional[str],
    sigma: Optional[float],
    compute: str,
    memory_budget: Optional[str],
    matrices: bool,
    strains: bool,
    features: str,
    baselines: Dict[str, float],
    auto_penalty: Optional[str] = None,
    auto_smoothing: Optional[int] = None,
    auto_without: Optional[List[str]] = None,
) -> Options:
    """Checks segment()'s options, as the CLI checks its flags."""

def segment(
    vertices: NDArray[Any],
    faces: NDArray[Any],
    *,
    options: Options,
    reference: int,
    reference_mesh: Optional[str],
    threads: Optional[int],
) -> Tuple[str, Optional[NDArray[Any]], Optional[NDArray[Any]], Optional[NDArray[Any]]]:
    """Segments (M, V, 3) vertices with (F, 3) int64 faces; returns the CLI's JSON and arrays."""

def read(
    paths: list[str],
    *,
    topology: Optional[str] = None,
    fps: float = 30.0,
    animation: Optional[str] = None,
    gltf_buffers_anywhere: bool = False,
    dataset: Optional[str] = None,
    objects: list[str] = ...,
) -> Tuple[NDArray[Any], NDArray[Any], str]:
    """Reads any input the CLI reads (one path, or frame files in time order): vertices,
    faces and the input's description as JSON."""

def evaluate(
    found: list[int], truth: list[int], *, tolerance: int = 3, frames: Optional[int] = None
) -> str:
    """Scores found boundaries against true ones; JSON."""

def fit_theta(
    sequences: List[Tuple[NDArray[Any], NDArray[Any]]],
    truths: List[List[int]],
    *,
    theta2: float,
    descriptor: str,
    strain: str,
    tolerance: int,
) -> str:
    """Learns θ1 from (vertices, faces) pairs and their true boundaries; the fit as JSON."""

def defaults() -> Tuple[float, float, int]:
    """The default θ1, θ2 and the automatic method's smoothing passes."""

def in_python_terms(message: str) -> str:
    """A library message with the command line's options it names as Python keywords."""
