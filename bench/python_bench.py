#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Python insertion against the C++ Mapper on the same scans, side by side.

Each repetition maps the bundled Ouster scans into a fresh octoray.Mapper from Python
(numpy arrays from open_scans, loaded beforehand) and then runs the same case of
octoray_insert_bench (the C++ Mapper, Google Benchmark, one iteration), alternating so
both see the same machine load. Prints the median wall time of each and their ratio.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--build build] [--repetitions 3]
"""
import argparse
import json
import os
import statistics
import subprocess
import time
from pathlib import Path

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


def python_insert_s(scans, backend, threads, resolution_m):
    """What BM_OctorayInsert times: a fresh Mapper, every scan inserted, the merged tree."""
    start = time.perf_counter()
    mapper = octoray.Mapper(resolution=resolution_m, max_range=MAX_RANGE_M, backend=backend, threads=threads)
    for origin, points in scans:
        mapper.insert(points, origin)
    mapper.tree.node_count
    return time.perf_counter() - start


def cpp_insert_s(bench_binary, case):
    result = subprocess.run([bench_binary, f"--benchmark_filter=BM_OctorayInsert/{case}/",
                             "--benchmark_format=json"], check=True, capture_output=True, text=True)
    (run,) = json.loads(result.stdout)["benchmarks"]
    assert run["time_unit"] == "ms"
    return run["real_time"] / 1e3


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=ROOT / "build", type=Path)
    parser.add_argument("--repetitions", default=3, type=int)
    args = parser.parse_args()
    bench_binary = args.build / "bench" / "octoray_insert_bench"
    scans = list(octoray.open_scans(ROOT / "tests" / "data" / "ouster-os1-128" / "scans.graph"))
    print(f"load before: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f}")
    print("| case | C++ Mapper (median) | Python insert (median) | Python / C++ |")
    print("|---|---|---|---|")
    for case, backend, threads, resolution_m in CASES:
        python_s, cpp_s = [], []
        for _ in range(args.repetitions):
            python_s.append(python_insert_s(scans, backend, threads, resolution_m))
            cpp_s.append(cpp_insert_s(bench_binary, case))
        python_median, cpp_median = statistics.median(python_s), statistics.median(cpp_s)
        print(f"| {case} | {cpp_median * 1e3:.1f} ms | {python_median * 1e3:.1f} ms | "
              f"{python_median / cpp_median:.3f} |", flush=True)
    print(f"load after: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f}")


if __name__ == "__main__":
    main()
