#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Plots `octoray bench --json` results as PNG.

    scripts/plot_bench.py RESULTS.json [MORE.json ...] -o docs/img/NAME [--title TEXT]

writes NAME_throughput.png (points/s against resolution, one line per engine, backend and
thread count) and NAME_stages.png (seconds per stage, stacked, per configuration and
resolution). Rows of several files are plotted together, so runs made separately (for
example one per thread count) share one figure; a configuration measured twice keeps the
last file's row.
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402


def label(row):
    if row["engine"] == "octomap":
        return "OctoMap serial"
    return f"octoray {row['backend']} x{row['threads']}"


def load_rows(paths):
    rows, inputs = {}, []
    for path in paths:
        with open(path, encoding="utf-8") as f:
            result = json.load(f)
        inputs.extend(i for i in result["inputs"] if i not in inputs)
        for row in result["rows"]:
            if row["engine"] != "octomap" and not row["identical"]:
                sys.exit(f"plot_bench.py: {path}: {label(row)} at {row['resolution_m']} m differs from "
                         "OctoMap's map; refusing to plot its speed")
            rows[(label(row), row["resolution_m"])] = row
    return list(rows.values()), inputs


def plot_throughput(rows, title, out_path):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    names = sorted({label(r) for r in rows}, key=lambda n: (not n.startswith("OctoMap"), n))
    for line, name in enumerate(names):
        mine = sorted((r for r in rows if label(r) == name), key=lambda r: r["resolution_m"])
        style = "--o" if name.startswith("OctoMap") else "-o"
        ax.plot([r["resolution_m"] for r in mine], [r["points_per_s"] / 1e6 for r in mine], style,
                label=name, color="k" if name.startswith("OctoMap") else f"C{line - 1}")
    # Ratios to OctoMap beside each resolution, one text line per configuration (highest
    # first, in its line's colour), so close lines do not overprint each other.
    for resolution in {r["resolution_m"] for r in rows}:
        ours = sorted((r for r in rows if r["resolution_m"] == resolution and r["engine"] != "octomap"),
                      key=lambda r: -r["points_per_s"])
        top = ours[0]["points_per_s"] / 1e6 if ours else 0.0
        for k, r in enumerate(ours):
            ax.annotate(f"{r['speedup_vs_octomap']:.1f}x", (resolution, top), textcoords="offset points",
                        xytext=(8, 4 - 10 * k), fontsize=7, color=f"C{names.index(label(r)) - 1}")
    ax.margins(x=0.12, y=0.1)
    ax.set_xscale("log")
    resolutions = sorted({r["resolution_m"] for r in rows})
    ax.set_xticks(resolutions)
    ax.set_xticklabels([f"{x:g}" for x in resolutions])
    ax.minorticks_off()
    ax.set_xlabel("resolution (m)")
    ax.set_ylabel("million points / s (median wall time)")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(out_path, dpi=110)
    plt.close(fig)


def plot_stages(rows, title, out_path):
    ordered = sorted(rows, key=lambda r: (-r["resolution_m"], r["engine"] != "octomap", label(r)))
    names = [f"{label(r)}\n{r['resolution_m']:g} m" for r in ordered]
    traverse = [r["traverse_s"] or 0.0 for r in ordered]
    merge = [r["merge_s"] or 0.0 for r in ordered]
    # OctoMap's insertPointCloud is timed whole; octoray's remainder is the mapper's own work.
    whole = [r["wall_s"] if r["engine"] == "octomap" else 0.0 for r in ordered]
    other = [max(0.0, r["wall_s"] - t - m) if r["engine"] != "octomap" else 0.0
             for r, t, m in zip(ordered, traverse, merge)]
    fig, ax = plt.subplots(figsize=(max(7, 0.75 * len(ordered)), 4.8))
    xs = range(len(ordered))
    ax.bar(xs, whole, color="0.6", hatch="//", label="OctoMap insertPointCloud (not split)")
    ax.bar(xs, traverse, color="tab:blue", label="stage 1-2: traverse + dedup")
    ax.bar(xs, merge, bottom=traverse, color="tab:orange", label="stage 3: octree merge + prune")
    ax.bar(xs, other, bottom=[t + m for t, m in zip(traverse, merge)], color="tab:gray", label="other")
    ax.set_xticks(list(xs))
    ax.set_xticklabels(names, fontsize=7, rotation=45, ha="right")
    ax.set_ylabel("seconds (median wall time)")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(out_path, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", nargs="+", help="octoray bench --json files")
    parser.add_argument("-o", "--output", required=True, help="output prefix: PREFIX_throughput.png, PREFIX_stages.png")
    parser.add_argument("--title", help="figure title (default: the inputs)")
    args = parser.parse_args()
    rows, inputs = load_rows(args.results)
    title = args.title or ", ".join(inputs)
    plot_throughput(rows, title, f"{args.output}_throughput.png")
    plot_stages(rows, title, f"{args.output}_stages.png")
    print(f"wrote {args.output}_throughput.png and {args.output}_stages.png")


if __name__ == "__main__":
    main()
