"""Checks shared by the tests of the formats that join several meshes (Alembic, USD): a
mesh read alone is its rows of the joined read."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, Tuple

import numpy as np

import deformseg


def read_alone(
    path: Path, name: str, joined: np.ndarray, info: Dict[str, Any], expected: np.ndarray, faces: np.ndarray
) -> Tuple[np.ndarray, np.ndarray, Dict[str, Any]]:
    """Checks that the one mesh of `info` whose name holds `name` has, in the joined read
    `joined`, the vertices `expected`, and that `deformseg.read(path, objects=name)` gives
    exactly those rows and `faces`; returns that read."""
    (place,) = [mesh for mesh in info["meshes"] if name in mesh["name"]]
    rows = slice(place["first_vertex"], place["first_vertex"] + place["vertices"])
    np.testing.assert_allclose(joined[:, rows], expected, atol=1e-5)
    vertices, alone_faces, alone = deformseg.read(path, objects=name)
    assert [mesh["name"] for mesh in alone["meshes"]] == [place["name"]]
    np.testing.assert_array_equal(vertices, joined[:, rows])
    np.testing.assert_array_equal(alone_faces, faces)
    return vertices, alone_faces, alone
