# SPDX-License-Identifier: BSD-3-Clause
"""MlsMap: the CLI's map from the same scans, layers consistent with the patches."""
import numpy as np
import pytest

import octoray
from conftest import MAX_RANGE_M, OUSTER_GRAPH, RESOLUTION_M, run, tool


@pytest.fixture(scope="module")
def ouster_mls(ouster_scans):
    mls = octoray.MlsMap(resolution=RESOLUTION_M, max_range=MAX_RANGE_M)
    for origin, points in ouster_scans:
        mls.insert(points, origin)
    return mls


def test_same_map_as_the_cli(ouster_mls, tmp_path):
    mls_path = tmp_path / "cli.mls"
    run(tool("OCTORAY_CLI"), "map", OUSTER_GRAPH, "-o", tmp_path / "cli.bt", "--resolution", RESOLUTION_M,
        "--max-range", MAX_RANGE_M, "--mls", mls_path, "--mls-resolution", RESOLUTION_M)
    assert octoray.read_mls(mls_path) == ouster_mls
    ouster_mls.write(tmp_path / "python.mls")
    assert (tmp_path / "python.mls").read_bytes() == mls_path.read_bytes()


def test_serial_update_gives_the_same_map(ouster_scans, ouster_mls):
    serial = octoray.MlsMap(resolution=RESOLUTION_M, max_range=MAX_RANGE_M)
    for origin, points in ouster_scans:
        serial.insert(points, origin, backend="serial")
    assert serial == ouster_mls


def test_layers_agree_with_the_patches(ouster_mls):
    layers = ouster_mls.layers()
    elevation = layers["elevation"]
    x_min, x_max, y_min, y_max = layers["extent"]
    assert elevation.shape == (round((y_max - y_min) / RESOLUTION_M), round((x_max - x_min) / RESOLUTION_M))
    known = layers["patch_count"] > 0
    assert known.sum() == ouster_mls.cell_count
    np.testing.assert_array_equal(np.isnan(elevation), ~known)
    assert np.all((layers["extended_class"] == 0) == ~known)
    assert np.all((layers["patch_class"] == -1) == ~known)
    rows, columns = np.nonzero(known)
    for row, column in list(zip(rows, columns))[::997]:
        x = x_min + (column + 0.5) * RESOLUTION_M
        y = y_min + (row + 0.5) * RESOLUTION_M
        patches = ouster_mls.patches(x, y)
        assert len(patches) == layers["patch_count"][row, column]
        assert elevation[row, column] == patches[-1, 0]
        assert layers["bottom"][row, column] == patches[0, 0]


def test_window_and_errors(ouster_mls):
    window = ouster_mls.layers(min_xy=(-2.0, -1.0), max_xy=(2.9, 3.9))
    assert window["elevation"].shape == (25, 25)
    assert window["extent"][0] == pytest.approx(-2.0)
    with pytest.raises(ValueError, match="below"):
        ouster_mls.layers(min_xy=(1, 1), max_xy=(0, 0))
    with pytest.raises(ValueError, match="resolution"):
        octoray.MlsMap(resolution=-1)
    before = ouster_mls.patch_count
    with pytest.raises(ValueError, match="origin"):
        ouster_mls.insert(np.zeros((5, 3), np.float32), (0, np.nan, 0))
    with pytest.raises(TypeError):
        ouster_mls.insert(np.zeros((5, 3), np.int8), (0, 0, 0))
    assert ouster_mls.patch_count == before
    assert ouster_mls.patches(1e6, 1e6).shape == (0, 3)


def test_elevation_map_layers(ouster_scans):
    elevation = octoray.ElevationMap(resolution=RESOLUTION_M, max_range=MAX_RANGE_M)
    assert elevation.layers()["elevation"].shape == (0, 0)
    for origin, points in ouster_scans:
        elevation.insert(points, origin)
    layers = elevation.layers()
    known = ~np.isnan(layers["elevation"])
    assert known.sum() == elevation.cell_count > 0
    np.testing.assert_array_equal(known, ~np.isnan(layers["variance"]))
    assert np.all(layers["variance"][known] > 0)
    x_min, x_max, y_min, y_max = layers["extent"]
    assert layers["elevation"].shape == (round((y_max - y_min) / RESOLUTION_M), round((x_max - x_min) / RESOLUTION_M))
    # The same measurements reach the same cells of an MLS map over the same window.
    mls = octoray.MlsMap(resolution=RESOLUTION_M, max_range=MAX_RANGE_M)
    for origin, points in ouster_scans:
        mls.insert(points, origin)
    mls_layers = mls.layers(min_xy=(x_min + 0.01, y_min + 0.01), max_xy=(x_max - 0.01, y_max - 0.01))
    assert mls_layers["elevation"].shape == layers["elevation"].shape
    np.testing.assert_array_equal(np.isnan(mls_layers["elevation"]), ~known)
    with pytest.raises(ValueError, match="origin"):
        elevation.insert(np.zeros((2, 3), np.float32), (np.inf, 0, 0))
