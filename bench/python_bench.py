#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Python insertion and ray casting against the C++ API on the same inputs, side by side.

insert: each repetition maps the bundled Ouster scans into a fresh octoray.Mapper from
Python (numpy arrays from open_scans, loaded beforehand) and then runs the same case of
octoray_insert_bench (the C++ Mapper, Google Benchmark, one iteration).
cast_rays: octoray_query_bench --write_rays writes its Ouster 0.1 m map and its 1,000,000
rays; each repetition casts them with Tree.cast_rays (max range 30 m, on 1 and 2 threads:
numpy in, the three result arrays out) and then runs the query bench's RayCaster case of
the same thread count on the same map and rays.
Python and C++ alternate so both see the same machine load. Prints the median wall time
of each and their ratio.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--build build] [--repetitions 3]
        [--only insert|cast_rays]
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import octoray

ROOT = Path(__file__).resolve().parents[1]
# (Google Benchmark case of insert_bench.cpp, backend, threads, resolution_m)
CASES = [
    ("serial_ouster_10cm_30m", "serial", 0, 0.1),
    ("tbb2_ouster_10cm_30m", "tbb", 2, 0.1),
    ("serial_ouster_20cm_30m", "serial", 0, 0.2),
    ("tbb2_ouster_20cm_30m", "tbb", 2, 0.2),
]
MAX_RANGE_M = 30.0
CAST_THREADS = [1, 2]
RAYS = 1000000


def python_insert_s(scans, backend, threads, resolution_m):
    """What BM_OctorayInsert times: a fresh Mapper, every scan inserted, the merged tree."""
    start = time.perf_counter()
    mapper = octoray.Mapper(resolution=resolution_m, max_range=MAX_RANGE_M, backend=backend, threads=threads)
    for origin, points in scans:
        mapper.insert(points, origin)
    mapper.tree.node_count
    return time.perf_counter() - start


def cpp_benchmark_s(bench_binary, benchmark_filter):
    """Wall time of the one Google Benchmark case `benchmark_filter` selects."""
    result = subprocess.run([bench_binary, f"--benchmark_filter={benchmark_filter}", "--benchmark_format=json"],
                            check=True, capture_output=True, text=True)
    (run,) = json.loads(result.stdout)["benchmarks"]
    assert run["time_unit"] == "ms"
    return run["real_time"] / 1e3


def python_cast_rays_s(tree, origins, directions, threads):
    start = time.perf_counter()
    hit, _, _ = tree.cast_rays(origins, directions, max_range=MAX_RANGE_M, threads=threads)
    elapsed = time.perf_counter() - start
    return elapsed, hit.mean()


def print_row(case, cpp_s, python_s):
    python_median, cpp_median = statistics.median(python_s), statistics.median(cpp_s)
    print(f"| {case} | {cpp_median * 1e3:.1f} ms | {python_median * 1e3:.1f} ms | {python_median / cpp_median:.3f} |",
          flush=True)


def bench_insert(build, repetitions):
    bench_binary = build / "bench" / "octoray_insert_bench"
    scans = list(octoray.open_scans(ROOT / "tests" / "data" / "ouster-os1-128" / "scans.graph"))
    print("| case | C++ Mapper (median) | Python insert (median) | Python / C++ |")
    print("|---|---|---|---|")
    for case, backend, threads, resolution_m in CASES:
        python_s, cpp_s = [], []
        for _ in range(repetitions):
            python_s.append(python_insert_s(scans, backend, threads, resolution_m))
            cpp_s.append(cpp_benchmark_s(bench_binary, f"BM_OctorayInsert/{case}/"))
        print_row(case, cpp_s, python_s)


def bench_cast_rays(build, repetitions):
    bench_binary = build / "bench" / "octoray_query_bench"
    with tempfile.TemporaryDirectory() as directory:
        subprocess.run([bench_binary, f"--write_rays={directory}"], check=True)
        tree = octoray.read_tree(Path(directory) / "map.ot")
        rays = np.fromfile(Path(directory) / "rays.f32", dtype="<f4").reshape(-1, 6)
    assert len(rays) == RAYS
    origins, directions = np.ascontiguousarray(rays[:, :3]), np.ascontiguousarray(rays[:, 3:])
    print("| case | C++ RayCaster (median) | Python cast_rays (median) | Python / C++ |")
    print("|---|---|---|---|")
    for threads in CAST_THREADS:
        python_s, cpp_s = [], []
        for _ in range(repetitions):
            elapsed, hit_fraction = python_cast_rays_s(tree, origins, directions, threads)
            python_s.append(elapsed)
            cpp_s.append(cpp_benchmark_s(bench_binary, f"BM_OctorayCastRays/{RAYS}/{threads}/"))
        print_row(f"{RAYS} rays, {threads} thread(s), hit fraction {hit_fraction:.3f}", cpp_s, python_s)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=ROOT / "build", type=Path)
    parser.add_argument("--repetitions", default=3, type=int)
    parser.add_argument("--only", choices=["insert", "cast_rays"])
    args = parser.parse_args()
    print(f"load before: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f}")
    if args.only != "cast_rays":
        bench_insert(args.build, args.repetitions)
    if args.only != "insert":
        bench_cast_rays(args.build, args.repetitions)
    print(f"load after: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f}")


if __name__ == "__main__":
    main()
