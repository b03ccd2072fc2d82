"""The Python package against the CLI and its own promises (issue 10).

Run by `scripts/test`, which builds the package into a virtual environment of its own and
points DEFORMSEG_CLI at the release binary; run alone with `pytest python/tests`.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

import deformseg
from command_line import cli

# The library's notices on these tests' own inputs (a strip that bends without turning has
# "no turning parts") are expected; the tests of notices catch them with pytest.warns, which
# records them whatever this filter says, so the summary does not list them as warnings.
pytestmark = pytest.mark.filterwarnings("ignore::deformseg.Notice")

ROOT = Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared" / "data"


def bending_strip(frames: int = 120, seed: int = 0) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """A strip of 40 triangles whose far half bends to a new amount every 30 frames, with a
    small wobble and per-seed amounts; returns vertices, faces and the true boundaries."""
    rng = np.random.default_rng(seed)
    columns = np.arange(21, dtype=np.float64)
    rest = np.stack(
        [np.concatenate([columns, columns]), np.repeat([0.0, 1.0], 21), np.zeros(42)], axis=1
    )
    faces = np.array(
        [[i, i + 1, i + 22] for i in range(20)] + [[i, i + 22, i + 21] for i in range(20)]
    )
    amounts = rng.uniform(0.2, 1.2, size=frames // 30 + 1)
    amounts[1::2] += 1.5  # neighbouring motions differ clearly
    out = []
    for t in range(frames):
        bent = rest.copy()
        far = bent[:, 0] > 10
        bent[far, 2] = (amounts[t // 30] + 0.02 * np.sin(t)) * (bent[far, 0] - 10) ** 2 / 10
        out.append(bent)
    return np.stack(out), faces, list(range(0, frames, 30))


def write_obj_folder(folder: Path, vertices: np.ndarray, faces: np.ndarray) -> None:
    folder.mkdir()
    for index, frame in enumerate(vertices):
        lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in frame.tolist()]
        lines += ["f " + " ".join(str(i + 1) for i in face) for face in faces.tolist()]
        (folder / f"frame-{index:04d}.obj").write_text("\n".join(lines) + "\n")


def test_version_and_read_shapes(tmp_path: Path) -> None:
    assert deformseg.__version__ == "0.1.0"
    vertices, faces, _ = bending_strip(60)
    write_obj_folder(tmp_path / "frames", vertices, faces)
    read_vertices, read_faces, info = deformseg.read(tmp_path / "frames")
    assert read_vertices.shape == (60, 42, 3) and read_vertices.dtype == np.float64
    assert read_faces.shape == (40, 3) and read_faces.dtype == np.int64
    assert info["format"] == "obj" and info["frames"] == 60
    np.testing.assert_array_equal(read_vertices, vertices)
    np.testing.assert_array_equal(read_faces, faces)


def test_segment_on_arrays_equals_the_cli_on_the_same_frames_as_obj(tmp_path: Path) -> None:
    vertices, faces, truth = bending_strip()
    write_obj_folder(tmp_path / "frames", vertices, faces)
    for options, flags in [
        ({}, []),
        ({"theta1": 0.5, "theta2": 0.0}, ["--theta1", "0.5", "--theta2", "0"]),
        ({"descriptor": "strain+rotation"}, ["--descriptor", "strain+rotation"]),
        ({"method": "pelt"}, ["--method", "pelt"]),
        ({"method": "auto"}, ["--method", "auto"]),
        (
            {"method": "auto", "auto_penalty": 5, "descriptor": "rotation"},
            ["--method", "auto", "--auto-penalty", "5", "--descriptor", "rotation"],
        ),
        (
            {"method": "auto", "auto_smoothing": 0},
            ["--method", "auto", "--auto-smoothing", "0"],
        ),
        (
            {"method": "auto", "auto_without": ["blends", "second-pass-rotation"]},
            ["--method", "auto", "--auto-without", "blends,second-pass-rotation"],
        ),
        (
            {"method": "auto", "auto_without": "rigid-parts,cuts"},
            ["--method", "auto", "--auto-without", "rigid-parts,cuts"],
        ),
    ]:
        found = deformseg.segment(vertices, faces, **options)
        printed = subprocess.run(
            [cli(), "segment", str(tmp_path / "frames"), "--json", *flags],
            check=True,
            capture_output=True,
            text=True,
        ).stdout
        document = json.loads(printed)
        assert found.boundaries == document["boundaries"], options
        mine = found.to_dict()
        # The CLI names each segment's first file; arrays have none.
        for segment in document["segments"]:
            segment["first_file"] = None
        assert mine == document, options
    assert deformseg.segment(vertices, faces, theta1=0.4).boundaries == truth


def test_hdf5_files_written_by_h5py_read_and_segment_as_their_arrays(tmp_path: Path) -> None:
    # h5py writes with libhdf5 itself, the library DFAUST's registrations were written with.
    import h5py

    vertices, faces, _ = bending_strip()
    single = vertices.astype(np.float32)
    path = tmp_path / "registrations_m.hdf5"
    with h5py.File(path, "w") as f:
        f["faces"] = faces.astype(np.int32)
        # DFAUST's layout: vertices × 3 × frames, one dataset a sequence.
        f["50002_bending"] = single.transpose(1, 2, 0)
        f["50002_short"] = single[:10].transpose(1, 2, 0)
    read_vertices, read_faces, info = deformseg.read(path, dataset="50002_bending")
    np.testing.assert_array_equal(read_vertices, single.astype(np.float64))
    np.testing.assert_array_equal(read_faces, faces)
    assert info["format"] == "hdf5" and info["frames"] == 120
    listing = subprocess.run(
        [cli(), "info", str(path), "--json"], check=True, capture_output=True, text=True
    ).stdout
    datasets = json.loads(listing)["datasets"]
    text = subprocess.run(
        [cli(), "info", str(path)], check=True, capture_output=True, text=True
    ).stdout
    assert "vertex datasets: 2 (read one with --dataset NAME)" in text
    assert "  50002_short: 42 × 3 × 10 float32" in text
    assert [(d["name"], d["shape"]) for d in datasets] == [
        ("50002_bending", [42, 3, 120]),
        ("50002_short", [42, 3, 10]),
    ]
    printed = subprocess.run(
        [cli(), "segment", str(path), "--dataset", "50002_bending", "--json"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    expected = deformseg.segment(read_vertices, read_faces).boundaries
    assert json.loads(printed)["boundaries"] == expected
    with pytest.raises(deformseg.FormatError) as in_python:
        deformseg.read(path)
    assert 'choose one with dataset="NAME"' in str(in_python.value)
    assert "--" not in str(in_python.value)
    unchosen = subprocess.run([cli(), "segment", str(path)], capture_output=True, text=True)
    assert unchosen.returncode == 1
    assert "holds 2 vertex datasets: 50002_bending (42 × 3 × 120 float32)" in unchosen.stderr
    assert "choose one with --dataset NAME" in unchosen.stderr
    # segment-many takes each sequence of such a file, one line a dataset.
    lines = tmp_path / "many.jsonl"
    subprocess.run([cli(), "segment-many", str(path), "--output", str(lines)], check=True)
    found = {
        line["dataset"]: line["result"]["boundaries"]
        for line in map(json.loads, lines.read_text().splitlines())
    }
    short_vertices, short_faces, _ = deformseg.read(path, dataset="50002_short")
    assert found == {
        "50002_bending": expected,
        "50002_short": deformseg.segment(short_vertices, short_faces).boundaries,
    }
    # NumPy's layout, chunked, shuffled and deflated, in a group: read frame by frame.
    compressed = tmp_path / "capture.h5"
    with h5py.File(compressed, "w") as f:
        take = f.create_group("take1")
        take.create_dataset(
            "vertices", data=vertices, chunks=(16, 42, 3), compression="gzip", shuffle=True
        )
        take["faces"] = faces.astype(np.uint16)
        take["timestamps"] = np.arange(120) / 30.0
    again, again_faces, _ = deformseg.read(compressed)
    np.testing.assert_array_equal(again, vertices)
    np.testing.assert_array_equal(again_faces, faces)


def test_a_deformingthings4d_anime_written_by_numpy_reads_as_its_loader_reads_it(tmp_path: Path) -> None:
    vertices, faces, _ = bending_strip()
    single = vertices.astype(np.float32)
    offsets = single[1:] - single[0]
    path = tmp_path / "bear3EP_Agression.anime"
    with open(path, "wb") as f:  # DeformingThings4D's layout, as its loader reads it
        np.array([len(single), single.shape[1], len(faces)], dtype=np.int32).tofile(f)
        single[0].tofile(f)
        faces.astype(np.int32).tofile(f)
        offsets.tofile(f)
    read_vertices, read_faces, info = deformseg.read(path)
    # The loader's frames: frame 0, then frame 0 plus each offset, in float32.
    expected = np.concatenate([single[:1], single[0] + offsets]).astype(np.float64)
    np.testing.assert_array_equal(read_vertices, expected)
    np.testing.assert_array_equal(read_faces, faces)
    assert info["format"] == "anime"
    printed = subprocess.run(
        [cli(), "segment", str(path), "--json"], check=True, capture_output=True, text=True
    ).stdout
    assert json.loads(printed)["boundaries"] == deformseg.segment(read_vertices, read_faces).boundaries


def test_npz_archives_saved_by_research_code_read_as_their_arrays(tmp_path: Path) -> None:
    # Other names than vertices/faces, unnamed arrays, and vertices alone with --topology.
    vertices, faces, _ = bending_strip()
    np.savez(tmp_path / "named.npz", betas=np.zeros(10), verts=vertices, f=faces)
    np.savez_compressed(tmp_path / "unnamed.npz", vertices.astype(np.float32), faces)
    np.savez(tmp_path / "alone.npz", verts=vertices)
    write_obj_folder(tmp_path / "rest", vertices[:1], faces)
    rest = tmp_path / "rest" / "frame-0000.obj"
    expected = deformseg.segment(vertices, faces, method="auto").boundaries
    for name, options, members in [
        ("named.npz", {}, "verts.npy, the faces from f.npy"),
        ("unnamed.npz", {}, "arr_0.npy, the faces from arr_1.npy"),
        ("alone.npz", {"topology": rest}, "verts.npy, no face array"),
    ]:
        with pytest.warns(deformseg.Notice, match=f"the vertices were read from {members}"):
            read_vertices, read_faces, info = deformseg.read(tmp_path / name, **options)
        np.testing.assert_allclose(read_vertices, vertices, rtol=1e-6)
        np.testing.assert_array_equal(read_faces, faces)
        assert info["format"] == "npz"
        flags = ["--topology", str(rest)] if options else []
        printed = subprocess.run(
            [cli(), "segment", str(tmp_path / name), "--json", "--method", "auto", *flags],
            check=True,
            capture_output=True,
            text=True,
        ).stdout
        assert json.loads(printed)["boundaries"] == expected
    refused = subprocess.run(
        [cli(), "segment", str(tmp_path / "alone.npz")], capture_output=True, text=True
    )
    assert refused.returncode == 1
    assert "alone.npz: this npz file holds positions only: give --topology MESH" in refused.stderr


def test_quad_faces_are_fanned_into_the_triangles_an_obj_of_quads_gives(tmp_path: Path) -> None:
    # Regression: (F, 4) faces were refused ("must have shape (F, 3)"), though the CLI reads
    # the same quads from an OBJ, PLY or OFF.
    vertices, _, _ = bending_strip()
    quads = np.array([[i, i + 1, i + 22, i + 21] for i in range(20)])
    fanned = np.array([[q[0], q[k], q[k + 1]] for q in quads.tolist() for k in (1, 2)])
    from_quads = deformseg.segment(vertices, quads, method="auto")
    assert from_quads.to_dict() == deformseg.segment(vertices, fanned, method="auto").to_dict()
    write_obj_folder(tmp_path / "quads", vertices, quads)
    printed = subprocess.run(
        [cli(), "segment", str(tmp_path / "quads"), "--json", "--method", "auto"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    document = json.loads(printed)
    for segment in document["segments"]:
        segment["first_file"] = None
    assert from_quads.to_dict() == document
    assert len(from_quads.boundaries) > 1


def test_the_defaults_are_the_cli_s_and_what_segment_takes_unasked(tmp_path: Path) -> None:
    vertices, faces, _ = bending_strip()
    write_obj_folder(tmp_path / "frames", vertices, faces)
    printed = subprocess.run(
        [cli(), "segment", str(tmp_path / "frames"), "--json"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    parameters = json.loads(printed)["parameters"]
    defaults = deformseg.defaults()
    assert (defaults["theta1"], defaults["theta2"]) == (parameters["theta1"], parameters["theta2"])
    paper = {name: defaults[name] for name in ("theta1", "theta2")}
    unasked = deformseg.segment(vertices, faces).to_dict()
    assert deformseg.segment(vertices, faces, **paper).to_dict() == unasked
    passes = defaults["auto_smoothing"]
    unasked = deformseg.segment(vertices, faces, method="auto").to_dict()
    asked = deformseg.segment(vertices, faces, method="auto", auto_smoothing=passes)
    assert asked.to_dict() == unasked
    # A copy: changing it changes nothing of the package's.
    defaults["theta1"] = 0.1
    assert deformseg.defaults()["theta1"] == parameters["theta1"]


def test_the_threads_benchmark_runs_and_reports_each_way(tmp_path: Path) -> None:
    # It measures; this only checks that it runs and says what it measured (no time is
    # asserted: the machine is shared).
    vertices, faces, _ = bending_strip(60)
    write_obj_folder(tmp_path / "frames", vertices, faces)
    script = ROOT / "python" / "benchmarks" / "threads.py"
    printed = subprocess.run(
        [sys.executable, str(script), str(tmp_path / "frames"), "--rounds", "1"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.splitlines()
    assert "60 frames × 40 triangles" in printed[0], printed
    assert [line.split(":")[0].strip() for line in printed[1:]] == [
        "two calls in turn, every core each",
        "two calls in turn, threads=1 each",
        "two calls side by side, threads=1 each",
    ], printed


def test_the_package_s_doc_examples_run() -> None:
    import doctest

    failed, tried = doctest.testmod(deformseg)
    assert tried >= 2 and failed == 0, (failed, tried)


def test_float32_and_float64_agree() -> None:
    vertices, faces, truth = bending_strip()
    double = deformseg.segment(vertices, faces, theta1=0.4)
    single = deformseg.segment(vertices.astype(np.float32), faces, theta1=0.4)
    assert double.boundaries == single.boundaries == truth
    assert single.sigma == pytest.approx(double.sigma, rel=1e-5)


def test_a_non_contiguous_array_works() -> None:
    vertices, faces, _ = bending_strip(240)
    every_other = vertices[::2]
    assert deformseg._vertices(vertices) is vertices  # read in place, not copied
    assert not every_other.flags["C_CONTIGUOUS"]
    fortran = np.asfortranarray(vertices)
    assert not fortran.flags["C_CONTIGUOUS"]
    expected = deformseg.segment(np.ascontiguousarray(every_other), faces)
    assert deformseg.segment(every_other, faces).to_dict() == expected.to_dict()
    assert deformseg.segment(fortran, faces).to_dict() == deformseg.segment(vertices, faces).to_dict()


def test_matrices_and_strains_on_request() -> None:
    vertices, faces, _ = bending_strip(60)
    result = deformseg.segment(vertices, faces, matrices=True, strains=True)
    assert result.frame_dissimilarity is not None and result.within_segment is not None
    assert result.frame_dissimilarity.shape == (60, 60)
    # The library keeps upper triangles; the arrays handed out are the full symmetric ones.
    for matrix in (result.frame_dissimilarity, result.within_segment):
        assert np.array_equal(matrix, matrix.T)
        assert matrix[-1, 0] == matrix[0, -1] > 0
    assert result.within_segment.max() == pytest.approx(result.max_dissimilarity)
    assert result.strains is not None and result.strains.shape == (60, 40)
    plain = deformseg.segment(vertices, faces)
    assert plain.frame_dissimilarity is None and plain.strains is None


def test_the_automatic_method_returns_the_paper_matrices_of_its_descriptors() -> None:
    vertices, faces, _ = bending_strip(60)
    result = deformseg.segment(vertices, faces, method="auto", descriptor="strain", matrices=True)
    paper = deformseg.segment(vertices, faces, matrices=True)
    assert result.frame_dissimilarity is not None and result.within_segment is not None
    # The same descriptors (strain, frame 0), so the same D_f as the paper's method's.
    assert np.array_equal(result.frame_dissimilarity, paper.frame_dissimilarity)
    assert np.array_equal(result.within_segment, paper.within_segment)
    with pytest.raises(ValueError, match="has none"):
        deformseg.segment(vertices, faces, method="pelt", matrices=True)


def test_an_array_of_one_frame_is_one_segment_with_a_notice_as_the_cli_gives() -> None:
    # Python refused one frame while `deformseg segment` on a folder of one file gives one
    # segment and says why; both now give the library's answer.
    vertices, faces, _ = bending_strip(30)
    for method in ("paper", "auto", "pelt"):
        with pytest.warns(deformseg.Notice, match="the input has one frame"):
            result = deformseg.segment(vertices[:1], faces, method=method)
        assert result.boundaries == [0], method
        assert any("one frame" in notice for notice in result.notices)


@pytest.mark.parametrize(
    "change, exception, message",
    [
        (lambda v, f: (v[0], f), ValueError, "shape (M, V, 3)"),
        (lambda v, f: (v[..., :2], f), ValueError, "shape (M, V, 3)"),
        (lambda v, f: (v[:0], f), ValueError, "no frame"),
        (lambda v, f: (np.where(np.arange(v.size).reshape(v.shape) == 3 * 42 * 5 + 7, np.nan, v), f),
         ValueError, "frame 5"),
        (lambda v, f: (v, np.where(f == 5, 99, f)), ValueError, "outside 0..42"),
        (lambda v, f: (v, f + 1), ValueError, "outside 0..42 (the indices run from 1 to the vertex count"),
        (lambda v, f: (v, f[:, :2]), ValueError, "shape (F, 3)"),
        (lambda v, f: (v, [[0, 1, 22], [0, 22, 21, 1]]), ValueError, "polygons of different sizes"),
        (lambda v, f: (v, f.astype(np.float64)), ValueError, "integer"),
        (lambda v, f: (v.astype(np.complex128), f), ValueError, "real numbers"),
        (lambda v, f: (v.astype(np.float16), f), ValueError, "vertices are float16"),
    ],
)
def test_each_bad_array_raises_its_exception(change, exception, message) -> None:  # type: ignore[no-untyped-def]
    vertices, faces, _ = bending_strip(30)
    bad_vertices, bad_faces = change(vertices, faces)
    with pytest.raises(exception, match=message.replace("(", r"\(").replace(")", r"\)")):
        deformseg.segment(bad_vertices, bad_faces)


def test_bad_options_and_files_raise_with_the_cli_s_messages(tmp_path: Path) -> None:
    vertices, faces, _ = bending_strip(30)
    with pytest.raises(ValueError, match="θ1"):
        deformseg.segment(vertices, faces, theta1=1.5)
    with pytest.raises(ValueError, match="descriptor"):
        deformseg.segment(vertices, faces, descriptor="colour")
    with pytest.raises(ValueError, match="does not use it"):
        deformseg.segment(vertices, faces, auto_penalty=2.0)
    with pytest.raises(ValueError, match="positive number of frames"):
        deformseg.segment(vertices, faces, method="auto", auto_penalty="lots")
    with pytest.raises(ValueError, match="auto_smoothing is method 'auto''s"):
        deformseg.segment(vertices, faces, auto_smoothing=2)
    with pytest.raises(ValueError, match="auto_without is method 'auto''s"):
        deformseg.segment(vertices, faces, auto_without=["rest"])
    with pytest.raises(ValueError, match="auto_without: expected one of rigid-parts, unpaid, rest, second"):
        deformseg.segment(vertices, faces, method="auto", auto_without=["fold"])
    with pytest.raises(ValueError, match="reference frame 99"):
        deformseg.segment(vertices, faces, reference=99)
    with pytest.raises(FileNotFoundError):
        deformseg.read(tmp_path / "missing.obj")
    broken = tmp_path / "broken.obj"
    broken.write_text("v 0 0 0\nv 1 0 0\nv 0 1\nf 1 2 3\n")
    with pytest.raises(deformseg.FormatError, match=r"broken.obj:3: vertex needs 3 coordinates") as caught:
        deformseg.read(broken)
    assert isinstance(caught.value, OSError)


def test_the_gil_is_released_while_rust_computes() -> None:
    """A Python thread keeps counting while another thread is inside `segment`; and two
    calls with one thread each, from two Python threads, are inside the library at the same
    time: each starts before the other ends, which a held GIL would forbid (the second
    could not even start its call until the first returned). No wall time is asserted: how
    much faster two calls run than one is a measurement for a quiet machine, not a test."""
    vertices, faces, _ = bending_strip(1500)
    counted = 0
    stop = threading.Event()

    def count() -> None:
        nonlocal counted
        while not stop.is_set():
            counted += 1

    counter = threading.Thread(target=count)
    counter.start()
    time.sleep(0.05)
    before = counted
    deformseg.segment(vertices, faces)
    during = counted - before
    stop.set()
    counter.join()
    assert during > 1000, during

    # Compute-bound work (strains of 300 frames × 8,000 triangles) on one thread per call.
    strip, strip_faces, _ = bending_strip(300)
    copies = 200
    wide = np.concatenate([strip + [0.0, 2.0 * k, 0.0] for k in range(copies)], axis=1)
    wide_faces = np.concatenate([strip_faces + 42 * k for k in range(copies)])
    together = threading.Barrier(2)
    spans: list[tuple[float, float]] = []

    def segment() -> None:
        together.wait()
        start = time.perf_counter()
        deformseg.segment(wide, wide_faces, threads=1)
        spans.append((start, time.perf_counter()))

    workers = [threading.Thread(target=segment) for _ in range(2)]
    for worker in workers:
        worker.start()
    for worker in workers:
        worker.join()
    assert len(spans) == 2
    (first_start, first_end), (second_start, second_end) = sorted(spans)
    assert second_start < first_end, f"the second call started after the first ended: {spans}"


def test_segment_many_keeps_order_and_failures_in_place(tmp_path: Path) -> None:
    sequences = [bending_strip(90, seed)[:2] for seed in range(5)]
    folder = tmp_path / "frames"
    write_obj_folder(folder, *sequences[0])
    inputs: list[deformseg.Input] = [*sequences[:3], str(tmp_path / "missing"), folder, sequences[4]]
    results = deformseg.segment_many(inputs, workers=2, theta1=0.7)
    assert len(results) == len(inputs)
    failure = results[3]
    assert isinstance(failure, deformseg.SegmentationFailure)
    assert isinstance(failure.error, OSError)
    for item, result in zip(inputs, results):
        if isinstance(item, tuple):
            assert isinstance(result, deformseg.Segmentation)
            assert result.to_dict() == deformseg.segment(*item, theta1=0.7).to_dict()
    from_folder = results[4]
    assert isinstance(from_folder, deformseg.Segmentation)
    assert from_folder.boundaries == deformseg.segment(*sequences[0], theta1=0.7).boundaries


def test_a_batch_with_a_bad_option_raises_once_before_reading_any_input(monkeypatch: pytest.MonkeyPatch) -> None:
    """Regression: segment_many(paths, method="bogus") read every input and returned one
    SegmentationFailure per input, each with the same ValueError; `deformseg segment-many`
    refuses such options before it reads anything."""
    import deformseg.dask

    read: list[object] = []
    monkeypatch.setattr(deformseg, "read", lambda *args, **kwargs: read.append(args))
    for options, exception, message in [
        (dict(method="bogus"), ValueError, "method must be one of"),
        (dict(thetal=0.7), TypeError, "unexpected keyword arguments: thetal"),
        (dict(theta1=2.0), ValueError, "θ1 must be in"),
        (dict(method="pelt", pca_initial=3), ValueError, "pca_initial is read by method pca"),
        (dict(auto_smoothing=3), ValueError, "does not use it"),
        (dict(matrices=True, compute="banded"), ValueError, "needs the dense matrices"),
        (dict(threads=0), ValueError, "threads must be at least 1"),
        (dict(reference=1.5), TypeError, "reference must be a frame index"),
    ]:
        with pytest.raises(exception, match=message):
            deformseg.segment_many(["a", "b"], **options)
        with pytest.raises(exception, match=message):
            deformseg.dask.segment_many(None, ["a", "b"], **options)
    assert read == []
    # What depends on each sequence is left to each: a reference past a short one fails it.
    vertices, faces, _ = bending_strip(30)
    results = deformseg.segment_many([(vertices, faces), (vertices[:5], faces)], reference=10, fps=24)
    assert isinstance(results[0], deformseg.Segmentation)
    assert isinstance(results[1], deformseg.SegmentationFailure)


def test_dask_segment_many_equals_segment_many_on_a_local_cluster() -> None:
    distributed = pytest.importorskip("distributed", reason="dask.distributed is not installed")
    import deformseg.dask

    sequences = [bending_strip(90, seed)[:2] for seed in range(20)]
    local = deformseg.segment_many(sequences, theta1=0.7)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        remote = deformseg.dask.segment_many(client, sequences, theta1=0.7)
    assert [r.to_dict() for r in remote] == [r.to_dict() for r in local]  # type: ignore[union-attr]


def test_shared_robot_reads_and_segments_with_the_rotation_descriptor() -> None:
    robot = SHARED / "gltf" / "RobotExpressive.glb"
    if not robot.exists():
        pytest.skip(f"{robot} is absent (../shared is not beside the project)")
    vertices, faces, info = deformseg.read(robot)
    assert vertices.shape[0] == 591 and len(info["clips"]) == 14
    result = deformseg.segment(vertices, faces, descriptor="rotation")
    assert result.to_dict()["parameters"]["descriptor"] == "rotation"
    assert len(result.boundaries) >= 2


def test_objects_reads_the_robot_s_head_as_its_rows_of_the_whole_robot() -> None:
    robot = SHARED / "gltf" / "RobotExpressive.glb"
    if not robot.exists():
        pytest.skip(f"{robot} is absent (../shared is not beside the project)")
    whole, _, info = deformseg.read(robot, animation="Dance")
    heads = [mesh for mesh in info["meshes"] if "/Head/" in mesh["name"]]
    assert len(heads) == 3 and len(info["meshes"]) == 19
    head, faces, alone = deformseg.read(robot, animation="Dance", objects="Head")
    assert [mesh["name"] for mesh in alone["meshes"]] == [mesh["name"] for mesh in heads]
    rows = np.concatenate([np.arange(m["first_vertex"], m["first_vertex"] + m["vertices"]) for m in heads])
    np.testing.assert_array_equal(head, whole[:, rows])
    assert faces.shape == (sum(m["triangles"] for m in heads), 3)


def test_the_robot_of_rigid_parts_is_segmented_on_the_rotation_unless_strain_is_named() -> None:
    robot = SHARED / "gltf" / "RobotExpressive.glb"
    if not robot.exists():
        pytest.skip(f"{robot} is absent (../shared is not beside the project)")
    vertices, faces, _ = deformseg.read(robot)
    with pytest.warns(deformseg.Notice, match='descriptor="strain" keeps strain'):
        result = deformseg.segment(vertices, faces, method="auto")
    chosen = result.to_dict()
    assert chosen["auto"]["descriptor"] == "rotation"
    assert any("rigid parts" in notice for notice in chosen["notices"])
    # to_dict() is the CLI's document, word for word; the notices are in Python's terms.
    assert any("--descriptor strain" in notice for notice in chosen["notices"])
    assert not any("--" in notice for notice in result.notices)
    named = deformseg.segment(vertices, faces, method="auto", descriptor="strain").to_dict()
    assert named["auto"]["descriptor"] == "strain"


def test_messages_name_the_package_s_keywords_not_the_cli_s_flags(tmp_path: Path) -> None:
    """Regression: errors and notices told Python users to pass `--compute banded`,
    `--memory-budget`, `--gltf-buffers-anywhere` (which read() did not take) or to run
    `deformseg segment-many`."""
    vertices, faces, _ = bending_strip(300)
    with pytest.raises(MemoryError) as dense:
        deformseg.segment(vertices, faces, compute="dense", memory_budget="100KB")
    with pytest.raises(MemoryError) as strains:
        deformseg.segment(vertices, faces, memory_budget="10KB")
    write_obj_folder(tmp_path / "frames", vertices[:3], faces)
    (tmp_path / "frames" / "scene.glb").write_bytes(b"glTF")
    with pytest.raises(deformseg.FormatError) as listed:
        deformseg.read(sorted((tmp_path / "frames").iterdir()))
    said = [str(e.value) for e in (dense, strains, listed)]
    assert 'use compute="banded"' in said[0] and 'theta1="auto" and matrices=True' in said[0]
    assert "a larger memory_budget" in said[1]
    assert "deformseg.segment_many" in said[2]
    assert not any("--" in message for message in said), said
    # Only whole phrases are rewritten: a path that holds an option's name stays as it is.
    assert deformseg._deformseg.in_python_terms("/data/--fps/a.obj") == "/data/--fps/a.obj"


def test_a_gltf_buffer_outside_its_folder_is_read_when_the_caller_trusts_it(tmp_path: Path) -> None:
    """read() had no way to say what the refusal's message asked for."""
    (tmp_path / "buffers").mkdir()
    (tmp_path / "model").mkdir()
    triangle = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype="<f4")
    (tmp_path / "buffers" / "triangle.bin").write_bytes(triangle.tobytes())
    document = {
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": [{"uri": "../buffers/triangle.bin", "byteLength": 36}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]}],
    }
    model = tmp_path / "model" / "triangle.gltf"
    model.write_text(json.dumps(document))
    with pytest.raises(Exception, match="gltf_buffers_anywhere=True") as refused:
        deformseg.read(model)
    assert "--" not in str(refused.value)
    with pytest.warns(deformseg.Notice, match="no animation"):
        vertices, faces, info = deformseg.read(model, gltf_buffers_anywhere=True)
    assert vertices.shape == (1, 3, 3) and faces.tolist() == [[0, 1, 2]]
    assert np.allclose(vertices[0], triangle)


def test_notices_are_returned_and_issued_as_warnings(tmp_path: Path) -> None:
    """Regression: the package dropped the library's notices (the CLI's `deformseg: note:`
    lines), so a mesh that only turned rigidly came back as one segment with no word why."""
    vertices, faces, _ = bending_strip(60)
    angles = np.linspace(0.0, 1.0, 60)
    turns = np.stack(
        [[[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]] for a in angles]
    )
    turned = np.einsum("mij,vj->mvi", turns, vertices[0]) + angles[:, None, None]
    with pytest.warns(deformseg.Notice, match="no deformation"):
        rigid = deformseg.segment(turned, faces)
    assert rigid.boundaries == [0]
    assert len(rigid.notices) == 1 == len(rigid.to_dict()["notices"])
    assert rigid.notices[0].endswith('seen by descriptor="rotation" or "strain+rotation"')
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a sequence that deforms has nothing to say
        assert deformseg.segment(vertices, faces).notices == []
    # read() issues the input's notices too: a Fortran-ordered .npy is read whole.
    np.save(tmp_path / "frames.npy", np.asfortranarray(vertices))
    write_obj_folder(tmp_path / "topology", vertices[:1], faces)
    topology = next((tmp_path / "topology").iterdir())
    with pytest.warns(deformseg.Notice, match="Fortran-ordered"):
        _, _, info = deformseg.read(tmp_path / "frames.npy", topology=topology)
    assert len(info["notices"]) == 1


def test_reading_more_than_the_machine_holds_raises_memory_error_before_allocating(tmp_path: Path) -> None:
    """Regression: read() allocated the whole float64 array unchecked, so a capture larger
    than the machine's memory aborted the Python process. Here a sparse PC2 whose header and
    size claim twice the machine's memory (nothing is written to disk)."""
    total = next(
        int(line.split()[1]) * 1024
        for line in Path("/proc/meminfo").read_text().splitlines()
        if line.startswith("MemTotal:")
    )
    points = 1000
    frames = 2 * total // (points * 24) + 1
    cache = tmp_path / "huge.pc2"
    with cache.open("wb") as out:
        out.write(b"POINTCACHE2\0" + np.array([1, points], "<i4").tobytes())
        out.write(np.array([0.0, 1.0], "<f4").tobytes() + np.array([frames], "<i4").tobytes())
        out.truncate(32 + frames * points * 12)
    topology = tmp_path / "topology.obj"
    topology.write_text("".join(f"v {i} 0 0\n" for i in range(points - 2)) + "v 0 1 0\nv 0 0 1\nf 1 999 1000\n")
    with pytest.raises(MemoryError, match=f"reading {frames} frames of {points} vertices"):
        deformseg.read(cache, topology=topology)


def test_a_negative_reference_counts_from_the_end_and_bad_counts_are_refused() -> None:
    """Regression: reference=-1 raised "OverflowError: can't convert negative int to
    unsigned", and reference=2.5 was taken silently as frame 2."""
    vertices, faces, _ = bending_strip(60)
    last = deformseg.segment(vertices, faces, reference=59).to_dict()
    assert deformseg.segment(vertices, faces, reference=-1).to_dict() == last
    assert deformseg.segment(vertices, faces, reference=np.int64(-60)).to_dict() == (
        deformseg.segment(vertices, faces).to_dict()
    )
    with pytest.raises(ValueError, match="reference frame -61 does not exist"):
        deformseg.segment(vertices, faces, reference=-61)
    for wrong in (2.5, True):
        with pytest.raises(TypeError, match="reference must be a frame index"):
            deformseg.segment(vertices, faces, reference=wrong)
    # The same for the other counts: threads=-1 and auto_smoothing=-1 raised OverflowError.
    with pytest.raises(ValueError, match="threads must be at least 1, not -1"):
        deformseg.segment(vertices, faces, threads=-1)
    with pytest.raises(ValueError, match="auto_smoothing must be at least 0, not -1"):
        deformseg.segment(vertices, faces, method="auto", auto_smoothing=-1)
    # A baseline's option given to a method that does not read it was ignored in silence.
    with pytest.raises(ValueError, match="pca_initial is read by method pca and pca-both; method \"pelt\""):
        deformseg.segment(vertices, faces, method="pelt", pca_initial=10)


def test_read_takes_a_list_of_frame_files_as_the_cli_does(tmp_path: Path) -> None:
    """Regression: read() took one path only, so the frames of a glob (sorted(glob(...))),
    which `deformseg segment f1.obj f2.obj` takes, raised a TypeError from os.fspath."""
    vertices, faces, _ = bending_strip(30)
    write_obj_folder(tmp_path / "frames", vertices, faces)
    whole, _, _ = deformseg.read(tmp_path / "frames")
    files = sorted((tmp_path / "frames").glob("*.obj"))
    listed, listed_faces, info = deformseg.read(files)
    assert np.array_equal(listed, whole) and info["frames"] == 30
    assert np.array_equal(listed_faces, faces)
    first_ten, _, _ = deformseg.read([str(f) for f in files[:10]])
    assert np.array_equal(first_ten, whole[:10])


def test_the_readme_s_python_and_dask_examples_run_as_written(tmp_path: Path) -> None:
    import re

    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("## Python\n") : readme.index("## Blender\n")]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(blocks) == 2
    outputs = []
    for index, block in enumerate(blocks):
        if "distributed" in block:
            pytest.importorskip("distributed", reason="dask.distributed is not installed")
        script = tmp_path / f"readme_{index}.py"
        script.write_text(block)
        outputs.append(
            subprocess.run(
                [sys.executable, str(script)], cwd=tmp_path, check=True, capture_output=True, text=True
            ).stdout
        )
    assert outputs[0].splitlines() == ["[0, 30, 60, 90]", "1.0"]
    assert outputs[1].startswith("[[0")


def test_evaluate_and_fit_theta_read_boundaries_as_the_cli_reads_truth() -> None:
    """Regression: evaluate() scored a truth past `frames` (a Rand index of nonsense), a
    negative frame raised "can't convert negative int to unsigned", fit_theta() took no
    sequences at all and gave F1 0, and refused a truth without 0 that the CLI reads."""
    scores = deformseg.evaluate([36, 0], [0, 75, 35], frames=120)
    assert scores == deformseg.evaluate([0, 36], [0, 35, 75], frames=120)
    for call, exception, message in [
        (lambda: deformseg.evaluate([0, 36], [0, 35, 75], frames=50), ValueError, "boundary 75 is past the last frame"),
        (lambda: deformseg.evaluate([0, -3], [0, 35]), ValueError, r"found\[1\] must be at least 0"),
        (lambda: deformseg.evaluate([0, 36.0], [0, 35]), TypeError, r"found\[1\] must be an int"),
        (lambda: deformseg.evaluate([0], [0], tolerance=-1), ValueError, "tolerance must be at least 0"),
        (lambda: deformseg.fit_theta([], []), ValueError, "no sequences"),
    ]:
        with pytest.raises(exception, match=message):
            call()
    vertices, faces, truth = bending_strip(120)
    without_zero = [b for b in truth if b != 0][::-1]
    assert deformseg.fit_theta([(vertices, faces)], [without_zero]) == deformseg.fit_theta([(vertices, faces)], [truth])
    with pytest.raises(ValueError, match=r"truths\[0\]: boundary 500 is past the last frame"):
        deformseg.fit_theta([(vertices, faces)], [[0, 500]])


def test_fit_theta_equals_the_cli_on_the_same_frames(tmp_path: Path) -> None:
    labelled = [bending_strip(120, seed) for seed in range(3)]
    fitted = deformseg.fit_theta([(v, f) for v, f, _ in labelled], [t for _, _, t in labelled])
    arguments = []
    for index, (vertices, faces, truth) in enumerate(labelled):
        folder = tmp_path / f"s{index}"
        write_obj_folder(folder, vertices, faces)
        (tmp_path / f"t{index}.json").write_text(json.dumps({"boundaries": truth}))
        arguments.append(str(folder))
    truths = [item for i in range(3) for item in ("--truth", str(tmp_path / f"t{i}.json"))]
    printed = subprocess.run(
        [cli(), "fit-theta", *arguments, *truths, "--json"], check=True, capture_output=True, text=True
    ).stdout
    assert fitted == json.loads(printed)
    again = [deformseg.segment(v, f, theta1=fitted["theta1"]).boundaries for v, f, _ in labelled]
    mean = sum(deformseg.evaluate(b, t)["f1"] for b, (_, _, t) in zip(again, labelled)) / 3
    assert mean == pytest.approx(fitted["f1"])
    with pytest.raises(ValueError, match="truths"):
        deformseg.fit_theta([(labelled[0][0], labelled[0][1])], [])


def test_baseline_options_and_a_rest_mesh_reference_reach_the_library(tmp_path: Path) -> None:
    vertices, faces, _ = bending_strip(120)
    default = deformseg.segment(vertices, faces, method="pelt")
    harsh = deformseg.segment(vertices, faces, method="pelt", pelt_penalty=1e9)
    assert harsh.boundaries == [0] and len(default.boundaries) > 1
    with pytest.raises(ValueError, match="β"):
        deformseg.segment(vertices, faces, method="pelt", pelt_penalty=-1.0)
    write_obj_folder(tmp_path / "rest", vertices[:1], faces)
    rest = tmp_path / "rest" / "frame-0000.obj"
    by_file = deformseg.segment(vertices, faces, reference=rest)
    assert by_file.to_dict()["parameters"]["reference"] == str(rest)
    assert by_file.boundaries == deformseg.segment(vertices, faces).boundaries


def test_the_automatic_method_finds_the_bends_with_strengths() -> None:
    vertices, faces, truth = bending_strip()
    found = deformseg.segment(vertices, faces, method="auto")
    assert found.strengths is not None
    assert len(found.strengths) == len(found.boundaries)
    assert found.strengths[0] is None
    assert all(s is not None and s >= 0.0 for s in found.strengths[1:])
    for boundary in truth:
        assert any(abs(boundary - b) <= 3 for b in found.boundaries), (found.boundaries, truth)
    assert found.to_dict()["auto"]["chosen_segments"] >= len(truth)
