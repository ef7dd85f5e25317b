# SPDX-License-Identifier: BSD-3-Clause
"""open_scans: every reader, its numpy pairs, and its errors."""
import numpy as np
import pytest

import octoray
from conftest import DATA, OUSTER_GRAPH


def test_graph_yields_posed_float32_pairs(ouster_scans):
    assert len(ouster_scans) == 3
    for origin, points in ouster_scans:
        assert origin.shape == (3,) and origin.dtype == np.float32
        assert points.ndim == 2 and points.shape[1] == 3 and points.dtype == np.float32
        assert points.flags.c_contiguous and len(points) > 100000
    assert octoray.open_scans(OUSTER_GRAPH).size_hint == 3


def test_kitti_bin_is_one_scan_posed_by_poses_txt():
    scans = list(octoray.open_scans(DATA / "ouster-os1-128" / "000001.bin"))
    assert len(scans) == 1
    origin, points = scans[0]
    pose = np.loadtxt(DATA / "ouster-os1-128" / "poses.txt")[1]
    np.testing.assert_array_equal(origin, pose[[3, 7, 11]].astype(np.float32))
    assert not np.any(np.all(points == 0, axis=1))  # no-returns dropped


def test_xyz_with_origin(tmp_path):
    path = tmp_path / "cloud.xyz"
    path.write_text("# x y z\n1 2 3\n\n4 5 6 7\n")
    (origin, points), = list(octoray.open_scans(path, origin=(0.5, 0, 1)))
    np.testing.assert_array_equal(origin, [0.5, 0, 1])
    np.testing.assert_array_equal(points, [[1, 2, 3], [4, 5, 6]])


def test_ply_with_pose_file():
    folder = DATA / "small-gicp"
    (origin, points), = list(octoray.open_scans(folder / "source.ply", pose=folder / "T_target_source.txt"))
    pose = np.loadtxt(folder / "T_target_source.txt")
    np.testing.assert_allclose(origin, pose[:3, 3], rtol=1e-6)
    assert len(points) > 0


def test_errors_name_the_file(tmp_path):
    with pytest.raises(octoray.IoError, match="nothing.graph"):
        list(octoray.open_scans(tmp_path / "nothing.graph"))
    bad = tmp_path / "bad.xyz"
    bad.write_text("1 2 3\n1 two 3\n")
    with pytest.raises(octoray.IoError, match="bad.xyz"):
        list(octoray.open_scans(bad))
    with pytest.raises(ValueError, match="origin"):
        octoray.open_scans(bad, origin=(np.nan, 0, 0))
