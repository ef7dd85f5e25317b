# SPDX-License-Identifier: BSD-3-Clause
"""The dense voxel grid `octoray map --grid` writes, as numpy opens it: each voxel is the log-odds
of the octree the same run wrote at that voxel's centre, NaN where the tree knows nothing."""
import re
import subprocess

import numpy as np

import octoray
from conftest import OUSTER_GRAPH, tool


def test_numpy_opens_the_grid_and_it_equals_the_octree(tmp_path):
    resolution_m = 0.4
    summary = subprocess.run(
        [tool("OCTORAY_CLI"), "map", OUSTER_GRAPH, "-o", tmp_path / "m.ot", "--resolution", str(resolution_m),
         "--max-range", "20", "--grid", tmp_path / "g.npy", "--grid-bounds", "-6", "-6", "-2", "6", "6", "2"],
        check=True, capture_output=True, text=True).stdout
    corner = re.search(r"grid: .*? voxels of [0-9.]+ m from \(([-0-9.e]+), ([-0-9.e]+), ([-0-9.e]+)\) m", summary)
    assert corner, summary

    grid = np.load(tmp_path / "g.npy")
    assert grid.dtype == np.float32 and grid.ndim == 3
    i, j, k = np.meshgrid(*(np.arange(n) for n in grid.shape), indexing="ij")
    centres = np.stack([i, j, k], axis=-1).reshape(-1, 3) * resolution_m + resolution_m / 2
    centres += np.array([float(c) for c in corner.groups()])
    log_odds, known = octoray.read_tree(tmp_path / "m.ot").search(centres.astype(np.float32))

    voxels = grid.reshape(-1)
    assert known.any() and not known.all()  # the box holds free, occupied and unknown space
    np.testing.assert_array_equal(np.isnan(voxels), ~known)
    np.testing.assert_array_equal(voxels[known], log_odds[known])
