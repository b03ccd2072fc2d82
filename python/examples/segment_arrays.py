"""Segments a synthetic bending strip given as numpy arrays; checked by `mypy --strict`."""

from typing import Any

import numpy as np
from numpy.typing import NDArray

import deformseg


def bending_strip(frames: int = 90) -> tuple[NDArray[Any], NDArray[Any]]:
    """A strip of 20 quads whose far half bends in three motions of 30 frames each."""
    columns = np.arange(21, dtype=np.float64)
    rest = np.stack(
        [np.concatenate([columns, columns]), np.repeat([0.0, 1.0], 21), np.zeros(42)], axis=1
    )
    faces = np.array(
        [[i, i + 1, i + 22] for i in range(20)] + [[i, i + 22, i + 21] for i in range(20)]
    )
    out = []
    for t in range(frames):
        amount = [0.3, 0.9, 0.5][t // 30] + 0.02 * np.sin(t)
        bent = rest.copy()
        far = bent[:, 0] > 10
        bent[far, 2] = amount * (bent[far, 0] - 10) ** 2 / 10
        out.append(bent)
    return np.stack(out), faces


def main() -> None:
    vertices, faces = bending_strip()
    result: deformseg.Segmentation = deformseg.segment(vertices, faces, theta1=0.6)
    scores = deformseg.evaluate(result.boundaries, [0, 30, 60])
    print(f"deformseg {deformseg.__version__}: boundaries {result.boundaries}, F1 {scores['f1']:.2f}")


if __name__ == "__main__":
    main()
