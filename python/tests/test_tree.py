# SPDX-License-Identifier: BSD-3-Clause
"""Tree: queries agree with the C++ API and liboctomap (through tree_oracle); files round-trip."""
import subprocess

import numpy as np
import pytest

import octoray
from conftest import tool


@pytest.fixture(scope="module")
def tree_file(ouster_mapper, tmp_path_factory):
    path = tmp_path_factory.mktemp("tree") / "ouster.ot"
    ouster_mapper.tree.write(path)
    return path


def query_points(tree, count, seed=7):
    low, high = tree.bounds
    rng = np.random.default_rng(seed)
    margin = 2.0  # some points outside the map: unknown
    return rng.uniform(low - margin, high + margin, size=(count, 3))


def test_search_agrees_with_the_cpp_api(ouster_mapper, tree_file, tmp_path):
    points = query_points(ouster_mapper.tree, 20000)
    points_path, out_path = tmp_path / "points.f64", tmp_path / "search.bin"
    points.astype("<f8").tofile(points_path)
    subprocess.run([tool("OCTORAY_TREE_ORACLE"), "search", tree_file, points_path, out_path], check=True)
    expected = np.fromfile(out_path, dtype=[("log_odds", "<f4"), ("known", "u1")])
    log_odds, known = ouster_mapper.tree.search(points)
    assert known.dtype == np.bool_ and log_odds.dtype == np.float32
    np.testing.assert_array_equal(known, expected["known"].astype(bool))
    np.testing.assert_array_equal(log_odds, expected["log_odds"])  # NaN where unknown on both sides
    assert 0 < known.sum() < len(points)


def cast_rays_input(tree, scans, count, seed=3):
    """Rays from near the scan origins and from anywhere in the map, plus rays castRay sets no end for."""
    rng = np.random.default_rng(seed)
    scan_origins = np.array([origin for origin, _ in scans])
    origins = np.concatenate([scan_origins[rng.integers(len(scan_origins), size=count // 2)]
                              + rng.uniform(-1, 1, size=(count // 2, 3)),
                              query_points(tree, count - count // 2, seed)])
    directions = rng.uniform(-1, 1, size=(count, 3))
    origins[:5] = (1e5, 0, 0)  # outside the key range
    directions[5:10] = 0.0
    return origins.astype(np.float32), directions.astype(np.float32)


@pytest.mark.parametrize("ignore_unknown, max_range", [(False, -1.0), (False, 12.0), (True, 8.0)])
def test_cast_rays_agrees_with_the_cpp_api(ouster_mapper, ouster_scans, tree_file, tmp_path, ignore_unknown, max_range):
    origins, directions = cast_rays_input(ouster_mapper.tree, ouster_scans, 4000)
    rays_path, out_path = tmp_path / "rays.f64", tmp_path / "cast.bin"
    np.concatenate([origins, directions], axis=1).astype("<f8").tofile(rays_path)
    subprocess.run([tool("OCTORAY_TREE_ORACLE"), "cast", tree_file, rays_path, str(int(ignore_unknown)),
                    str(max_range), out_path], check=True)
    expected = np.fromfile(out_path, dtype=[("hit", "u1"), ("has_end", "u1"), ("end", "<f4", 3)])
    hit, end_points, has_end = ouster_mapper.tree.cast_rays(origins, directions, max_range=max_range,
                                                            ignore_unknown=ignore_unknown)
    assert hit.dtype == np.bool_ and has_end.dtype == np.bool_ and end_points.dtype == np.float32
    np.testing.assert_array_equal(hit, expected["hit"].astype(bool))
    np.testing.assert_array_equal(has_end, expected["has_end"].astype(bool))
    np.testing.assert_array_equal(end_points, expected["end"])  # NaN where no end on both sides
    assert 0 < hit.sum() < len(hit) and not has_end[:5].any() and has_end[5:].any()
    # float64 rays are the same rays once rounded to float.
    again = ouster_mapper.tree.cast_rays(origins.astype(np.float64), directions.astype(np.float64),
                                         max_range=max_range, ignore_unknown=ignore_unknown, threads=1)
    for got, want in zip(again, (hit, end_points, has_end)):
        np.testing.assert_array_equal(got, want)


def test_cast_rays_refuses_bad_rays(ouster_mapper):
    tree = ouster_mapper.tree
    rays = np.zeros((4, 3), np.float32)
    with pytest.raises(ValueError, match="directions: expected shape"):
        tree.cast_rays(rays, np.zeros((4, 2), np.float32))
    with pytest.raises(TypeError, match="origins: dtype"):
        tree.cast_rays(rays.astype(np.int32), rays)
    with pytest.raises(ValueError, match="same number of rows"):
        tree.cast_rays(rays, rays[:3])
    bad = rays.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="origins: row 2"):
        tree.cast_rays(bad, rays)
    with pytest.raises(ValueError, match="directions: row 2"):
        tree.cast_rays(rays, bad)
    with pytest.raises(ValueError, match="max_range"):
        tree.cast_rays(rays, rays, max_range=float("nan"))
    hit, end_points, has_end = tree.cast_rays(np.zeros((0, 3), np.float32), np.zeros((0, 3), np.float32))
    assert hit.shape == (0,) and end_points.shape == (0, 3) and has_end.shape == (0,)


def test_probability_is_octomaps_of_the_log_odds(ouster_mapper):
    points = query_points(ouster_mapper.tree, 5000)
    log_odds, known = ouster_mapper.tree.search(points)
    probability = ouster_mapper.tree.probability(points)
    np.testing.assert_array_equal(np.isnan(probability), ~known)
    np.testing.assert_allclose(probability[known], 1 - 1 / (1 + np.exp(log_odds[known].astype(np.float64))))


@pytest.mark.parametrize("bbx_min, bbx_max, depth", [
    ((-6000.0, -6000.0, -6000.0), (6000.0, 6000.0, 6000.0), 16),
    ((-3.0, -2.0, -1.0), (4.0, 5.5, 2.0), 16),
    ((-3.0, -2.0, -1.0), (4.0, 5.5, 2.0), 13),
    ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 16),
])
def test_leaves_are_octomaps_bbx_leaves(ouster_mapper, tree_file, tmp_path, bbx_min, bbx_max, depth):
    out_path = tmp_path / "leaves.bin"
    subprocess.run([tool("OCTORAY_TREE_ORACLE"), "leaves", tree_file, *map(str, bbx_min), *map(str, bbx_max),
                    str(depth), out_path], check=True)
    expected = np.fromfile(out_path, dtype=[("centre", "<f8", 3), ("size", "<f8"), ("log_odds", "<f4"),
                                            ("depth", "u1")])
    leaves = ouster_mapper.tree.leaves(bbx_min, bbx_max, depth=depth)
    assert len(leaves["sizes"]) == len(expected) > 0
    # OctoMap reports float coordinates (the oracle wrote them widened to double).
    np.testing.assert_array_equal(leaves["centres"].astype(np.float32), expected["centre"].astype(np.float32))
    np.testing.assert_array_equal(leaves["sizes"], expected["size"])
    np.testing.assert_array_equal(leaves["log_odds"], expected["log_odds"])
    np.testing.assert_array_equal(leaves["depths"], expected["depth"])


def test_all_leaves_without_a_box(ouster_mapper):
    tree = ouster_mapper.tree
    leaves = tree.leaves()
    assert len(leaves["log_odds"]) == tree.leaf_count
    assert leaves["centres"].shape == (tree.leaf_count, 3)
    # A corner outside the key range selects nothing, as in OctoMap (whose iterator then crashes).
    assert len(tree.leaves(bbx_min=(-1e4, 0, 0))["sizes"]) == 0


def test_files_round_trip(ouster_mapper, tmp_path):
    ot_path, bt_path = tmp_path / "map.ot", tmp_path / "map.bt"
    ouster_mapper.tree.write(ot_path)
    ouster_mapper.tree.write(bt_path)
    from_ot = octoray.read_tree(ot_path)
    assert from_ot == ouster_mapper.tree
    assert from_ot.node_count == ouster_mapper.tree.node_count
    again = tmp_path / "again.bt"
    octoray.read_tree(bt_path).write(again)
    assert again.read_bytes() == bt_path.read_bytes()


def test_bad_queries_raise(ouster_mapper, tmp_path):
    tree = ouster_mapper.tree
    with pytest.raises(ValueError, match="shape"):
        tree.search(np.zeros((3, 4)))
    with pytest.raises(TypeError, match="dtype"):
        tree.search(np.zeros((3, 3), np.int64))
    with pytest.raises(ValueError, match="depth"):
        tree.leaves(depth=17)
    with pytest.raises(octoray.IoError, match="missing.ot"):
        octoray.read_tree(tmp_path / "missing.ot")
    assert issubclass(octoray.IoError, OSError)
