# SPDX-License-Identifier: BSD-3-Clause
"""Mapper: the files written from Python are the CLI's bytes; bad arrays are refused whole."""
import numpy as np
import pytest

import octoray
from conftest import MAX_RANGE_M, OUSTER_GRAPH, RESOLUTION_M, run, tool


@pytest.mark.parametrize("suffix", [".bt", ".ot"])
def test_written_tree_is_the_cli_bytes(ouster_mapper, tmp_path, suffix):
    cli_path, python_path = tmp_path / f"cli{suffix}", tmp_path / f"python{suffix}"
    run(tool("OCTORAY_CLI"), "map", OUSTER_GRAPH, "-o", cli_path,
        "--resolution", RESOLUTION_M, "--max-range", MAX_RANGE_M)
    ouster_mapper.tree.write(python_path)
    assert python_path.read_bytes() == cli_path.read_bytes()


def test_stats_count_every_point(ouster_scans, ouster_mapper):
    stats = ouster_mapper.stats
    assert stats["scans"] == len(ouster_scans)
    assert stats["points"] == sum(len(points) for _, points in ouster_scans)
    assert stats["rays"] == stats["points"]
    assert stats["voxel_updates"] > 0 and stats["traverse_s"] > 0


def small_mapper(backend="tbb"):
    return octoray.Mapper(resolution=RESOLUTION_M, max_range=MAX_RANGE_M, backend=backend)


def snapshot(mapper, tmp_path, name):
    path = tmp_path / f"{name}.ot"
    mapper.tree.write(path)
    return path.read_bytes(), mapper.stats["points"]


def test_float64_and_strided_points_map_as_float32(ouster_scans):
    origin, points = ouster_scans[0]
    reference = small_mapper()
    reference.insert(points, origin)
    as_double = small_mapper()
    as_double.insert(points.astype(np.float64), origin.astype(np.float64))
    fortran = small_mapper()
    fortran.insert(np.asfortranarray(points), tuple(origin))
    strided = small_mapper()
    strided.insert(np.repeat(points, 2, axis=0)[::2], origin)
    assert reference.tree == as_double.tree
    assert reference.tree == fortran.tree
    assert reference.tree == strided.tree


def test_serial_backend_builds_the_same_tree(ouster_scans, ouster_mapper):
    serial = small_mapper("serial")
    for origin, points in ouster_scans:
        serial.insert(points, origin)
    assert serial.tree == ouster_mapper.tree
    assert serial.backend == "serial"


def test_non_finite_points_are_skipped_and_counted():
    mapper = small_mapper()
    points = np.array([[1, 0, 0], [np.nan, 0, 0], [0, np.inf, 0]], dtype=np.float32)
    mapper.insert(points, [0, 0, 0])
    assert mapper.stats["non_finite_points"] == 2
    assert mapper.stats["rays"] == 1


BAD_POINTS = [
    (np.zeros((4, 2), np.float32), ValueError, r"shape \(N, 3\), got \(4, 2\)"),
    (np.zeros(3, np.float32), ValueError, r"got \(3,\)"),
    (np.zeros((2, 3, 1), np.float32), ValueError, "shape"),
    (np.zeros((4, 3), np.int32), TypeError, "dtype int32"),
    (np.zeros((4, 3), np.float16), TypeError, "float16"),
    (np.zeros((4, 3), ">f4"), TypeError, "dtype"),
    ("points", TypeError, "dtype"),
    (42, TypeError, "expected an \\(N, 3\\) float32 array"),
]


@pytest.mark.parametrize("points, error, message", BAD_POINTS)
def test_bad_points_are_refused_and_leave_the_map_unchanged(ouster_scans, tmp_path, points, error, message):
    mapper = small_mapper()
    origin, good = ouster_scans[0]
    mapper.insert(good[:1000], origin)
    before = snapshot(mapper, tmp_path, "before")
    with pytest.raises(error, match=message):
        mapper.insert(points, origin)
    assert snapshot(mapper, tmp_path, "after") == before


@pytest.mark.parametrize("origin, error, message", [
    ([np.nan, 0, 0], ValueError, "origin: must be finite"),
    ([0, np.inf, 0], ValueError, "origin: must be finite"),
    ([0, 0], ValueError, "origin: expected 3 numbers"),
    (["a", "b", "c"], TypeError, "origin"),
])
def test_bad_origin_is_refused_and_leaves_the_map_unchanged(ouster_scans, tmp_path, origin, error, message):
    mapper = small_mapper()
    good_origin, good = ouster_scans[0]
    mapper.insert(good[:1000], good_origin)
    before = snapshot(mapper, tmp_path, "before")
    with pytest.raises(error, match=message):
        mapper.insert(good, origin)
    assert snapshot(mapper, tmp_path, "after") == before


@pytest.mark.parametrize("arguments, message", [
    ({"resolution": 0.0}, "resolution"),
    ({"prob_hit": 0.3}, "prob"),
    ({"backend": "cuda"}, "backend: unknown 'cuda'"),
    ({"threads": -1}, "threads"),
])
def test_bad_parameters_raise_value_error(arguments, message):
    with pytest.raises(ValueError, match=message):
        octoray.Mapper(**arguments)


def test_docstrings_explain_the_api():
    assert "insertPointCloud" in octoray.Mapper.__doc__
    for function in (octoray.Mapper.insert, octoray.Tree.search, octoray.Tree.leaves, octoray.open_scans,
                     octoray.read_tree, octoray.MlsMap.layers):
        assert len(function.__doc__) > 100
