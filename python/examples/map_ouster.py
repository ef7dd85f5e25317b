#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Maps the bundled Ouster scans, queries the map and plots its elevation layer.

    python3 python/examples/map_ouster.py [OUT_FOLDER]

Writes ouster.bt (the bytes `octoray map` writes for the same scans) and
elevation.png to OUT_FOLDER (default: the current folder).
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt
import numpy as np

import octoray

SCANS = Path(__file__).resolve().parents[2] / "tests" / "data" / "ouster-os1-128" / "scans.graph"
out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)

# One pass over the scans feeds an occupancy octree and a multi-level surface map.
mapper = octoray.Mapper(resolution=0.2, max_range=30.0)
mls = octoray.MlsMap(resolution=0.2, max_range=30.0)
for origin, points in octoray.open_scans(SCANS):  # origin (3,), points (N, 3) float32
    mapper.insert(points, origin)
    mls.insert(points, origin)
print(f"{mapper.stats['scans']} scans, {mapper.stats['points']} points, backend {mapper.backend}")

tree = mapper.tree
tree.write(out / "ouster.bt")
print(f"tree: {tree.node_count} nodes, {tree.memory_bytes / 1e6:.1f} MB, bounds {tree.bounds}")

# Occupancy along a line on the ground, 2 m below the sensor, 0.1 m apart: one call, arrays back.
xs = np.arange(-30.0, 30.0, 0.1)
line = np.column_stack([xs, np.zeros_like(xs), np.full_like(xs, -2.0)])
log_odds, known = tree.search(line)
occupied = known & (log_odds >= tree.occupancy_threshold)
print(f"line: {known.sum()} of {len(xs)} points known, {occupied.sum()} occupied")

# A horizontal fan of 360 rays from the last scan's origin, cast as OcTree::castRay.
angles = np.linspace(0, 2 * np.pi, 360, endpoint=False)
directions = np.column_stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)]).astype(np.float32)
hit, end_points, has_end = tree.cast_rays(np.tile(origin, (len(angles), 1)), directions, max_range=30.0)
ranges = np.linalg.norm(end_points[hit] - origin, axis=1)
print(f"rays: {hit.sum()} of {len(hit)} hit, median range {np.median(ranges):.1f} m")

# Occupied leaves within 5 m of the sensor.
leaves = tree.leaves(bbx_min=(-5, -5, -2), bbx_max=(5, 5, 3))
print(f"{(leaves['log_odds'] >= tree.occupancy_threshold).sum()} occupied leaves within the 10 m box")

# The MLS map's elevation layer (NaN: unknown cells) and its patch classes.
layers = mls.layers()
print(f"mls: {mls.cell_count} cells, {mls.patch_count} patches; layer {layers['elevation'].shape}")
figure, axes = plt.subplots(1, 2, figsize=(12, 5.2), constrained_layout=True)
image = axes[0].imshow(layers["elevation"], origin="lower", extent=layers["extent"], cmap="viridis",
                       vmin=np.nanpercentile(layers["elevation"], 1), vmax=np.nanpercentile(layers["elevation"], 99))
figure.colorbar(image, ax=axes[0], label="top surface height (m)")
axes[0].set_title("elevation (highest patch)")
classes = np.ma.masked_less(layers["patch_class"], 0)
axes[1].imshow(classes, origin="lower", extent=layers["extent"],
               cmap=matplotlib.colors.ListedColormap(["tab:green", "tab:red", "tab:blue"]), vmin=0, vmax=2)
axes[1].set_title("patch class: traversable / non-traversable / vertical")
for axis in axes:
    axis.set_xlabel("x (m)")
    axis.set_ylabel("y (m)")
figure.savefig(out / "elevation.png", dpi=80)
print(f"wrote {out / 'ouster.bt'} and {out / 'elevation.png'}")
