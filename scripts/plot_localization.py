#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Plots an estimated trajectory against the true one, both in the TUM format that
`octoray localize -o EST.txt --truth-output TRUTH.txt` writes.

    scripts/plot_localization.py EST.txt TRUTH.txt -o docs/images/NAME.png [--title TEXT] [--skip N]
                                 [--start-offset DX DY]

Top: both paths seen from above (x, y). Bottom: position error (m) and yaw error (deg)
per scan, with the scans left out of the RMS (--skip, as localize's --skip) shaded.
"""
import argparse
import math
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402


def read_tum(path):
    """Rows of (t, x, y, z, qx, qy, qz, qw); '#' lines skipped."""
    rows = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            if not line.strip() or line.startswith("#"):
                continue
            values = line.split()
            if len(values) != 8:
                sys.exit(f"{path}:{number}: expected 't tx ty tz qx qy qz qw', got {len(values)} numbers")
            rows.append([float(v) for v in values])
    if not rows:
        sys.exit(f"{path}: no poses")
    return rows


def yaw(row):
    _, _, _, _, qx, qy, qz, qw = row
    return math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("estimate")
    parser.add_argument("truth")
    parser.add_argument("-o", "--output", required=True)
    parser.add_argument("--title", default="octoray localize: estimate against truth")
    parser.add_argument("--skip", type=int, default=10)
    parser.add_argument("--start-offset", type=float, nargs=2, metavar=("DX", "DY"),
                        help="mark the initial guess: the first true pose moved by localize's --initial-offset DX DY")
    args = parser.parse_args()
    est, truth = read_tum(args.estimate), read_tum(args.truth)
    if len(est) != len(truth):
        sys.exit(f"{args.estimate} has {len(est)} poses, {args.truth} {len(truth)}")

    t = [row[0] for row in est]
    position_error = [math.dist(e[1:4], g[1:4]) for e, g in zip(est, truth)]
    yaw_error = [abs(math.degrees(math.remainder(yaw(e) - yaw(g), 2 * math.pi))) for e, g in zip(est, truth)]

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), height_ratios=[3, 2])
    top.plot([g[1] for g in truth], [g[2] for g in truth], "k-", lw=2, label="truth (the .graph's poses)")
    top.plot([e[1] for e in est], [e[2] for e in est], "r.--", lw=1, ms=4, label="estimate")
    top.plot([est[0][1]], [est[0][2]], "bo", label="first estimate")
    if args.start_offset:
        top.plot([truth[0][1] + args.start_offset[0]], [truth[0][2] + args.start_offset[1]], "gx", ms=8,
                 label="initial guess")
    top.set_xlabel("x (m)")
    top.set_ylabel("y (m)")
    top.set_aspect("equal", adjustable="datalim")
    top.legend(loc="best", fontsize=8)
    top.set_title(args.title, fontsize=10)

    bottom.axvspan(t[0] - 0.5, t[0] + args.skip - 0.5, color="0.9", label="left out of the RMS")
    bottom.plot(t, position_error, "r-", label="position error (m)")
    bottom.set_xlabel("scan")
    bottom.set_ylabel("position error (m)", color="r")
    twin = bottom.twinx()
    twin.plot(t, yaw_error, "b-", lw=1, label="yaw error (deg)")
    twin.set_ylabel("yaw error (deg)", color="b")
    bottom.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.output, dpi=80)


if __name__ == "__main__":
    main()
