#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# On a machine with an NVIDIA GPU: builds octoray, runs the Vulkan tests (byte-exactness
# against liboctomap, stage equality, shared layout) and the Vulkan benchmark through
# NVIDIA's Vulkan driver, and prints one table. A few minutes on 16 cores.
#
#   scripts/gpu-check.sh            build, test, benchmark, print the table
#   scripts/gpu-check.sh prepare    (on a Debian 12 machine with network) download the
#                                   build dependencies as .debs into .gpu-deps/, for a GPU
#                                   machine that has a compiler, CMake and ninja but not
#                                   them; the run then unpacks them under /tmp, not /.
#
# The machine needs NVIDIA's driver with its Vulkan ICD and a Vulkan loader (libvulkan1).
# Results go to $OCTORAY_GPU_OUT (default build-gpu/gpu-check): logs, gtest and benchmark
# JSON, table.txt.
set -euo pipefail
cd "$(dirname "$0")/.."

deps_dir=.gpu-deps
packages=(liboctomap-dev liboctomap1.9 libtbb-dev libtbb12 libtbbmalloc2 libhwloc15 libtbbbind-2-5
          libeigen3-dev libgtest-dev libbenchmark-dev libbenchmark1debian libvulkan-dev libvulkan1
          glslang-tools spirv-tools libcli11-dev)

if [[ ${1:-} == prepare ]]; then
  mkdir -p "$deps_dir"
  (cd "$deps_dir" && apt-get download "${packages[@]}")
  echo "downloaded $(ls "$deps_dir" | wc -l) packages into $deps_dir"
  exit 0
fi

if compgen -G "$deps_dir/*.deb" >/dev/null; then
  prefix=/tmp/octoray-gpu-deps
  mkdir -p "$prefix"
  for deb in "$deps_dir"/*.deb; do dpkg -x "$deb" "$prefix"; done
  export PATH="$prefix/usr/bin:$PATH"
  export CMAKE_PREFIX_PATH="$prefix/usr${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
  export CPATH="$prefix/usr/include${CPATH:+:$CPATH}"
  export LIBRARY_PATH="$prefix/usr/lib/x86_64-linux-gnu${LIBRARY_PATH:+:$LIBRARY_PATH}"
  export LD_LIBRARY_PATH="$prefix/usr/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi

# NVIDIA's ICD manifest: the usual places, and where container images mount it.
if [[ -z ${VK_DRIVER_FILES:-} ]]; then
  for icd in /usr/share/vulkan/icd.d/nvidia_icd.json /etc/vulkan/icd.d/nvidia_icd.json \
             /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json; do
    if [[ -f $icd ]]; then export VK_DRIVER_FILES=$icd VK_ICD_FILENAMES=$icd; break; fi
  done
fi
# The validation layer is seldom installed beside NVIDIA's driver; lavapipe runs check it.
export OCTORAY_VULKAN_VALIDATION=${OCTORAY_VULKAN_VALIDATION:-0}

build=${OCTORAY_GPU_BUILD:-build-gpu}
out=${OCTORAY_GPU_OUT:-$build/gpu-check}
mkdir -p "$out"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DOCTORAY_BUILD_APPS=OFF >"$out/cmake.log"
ninja -C "$build" exactness_test vulkan_stage_test vulkan_layout_test octoray_vulkan_bench >"$out/build.log"

run_test() {  # name filter
  "$build/tests/$1" --gtest_filter="$2" --gtest_output="json:$out/$1.json" >"$out/$1.log" 2>&1 || true
}
run_test vulkan_layout_test '*'
run_test vulkan_stage_test '*'
run_test exactness_test '*vulkan*:*tbb*'
"$build/bench/octoray_vulkan_bench" --benchmark_min_time=1 --benchmark_out="$out/bench.json" \
  --benchmark_out_format=json >"$out/bench.log" 2>&1 || true

python3 - "$out" <<'PY' | tee "$out/table.txt"
import json, os, sys
out = sys.argv[1]
rows = []
for name in ("vulkan_layout_test", "vulkan_stage_test", "exactness_test"):
    path = os.path.join(out, name + ".json")
    if not os.path.exists(path):
        rows.append((name, "did not run (see %s.log)" % name)); continue
    suites = json.load(open(path))["testsuites"]
    for suite in suites:
        for t in suite["testsuite"]:
            status = "FAIL" if t.get("failures") else ("skip" if t.get("result") == "SKIPPED" else "ok")
            rows.append(("%s.%s" % (suite["name"], t["name"]), status))
print("%-60s %s" % ("test", "result"))
for r in rows: print("%-60s %s" % r)
bench = os.path.join(out, "bench.json")
if os.path.exists(bench):
    data = json.load(open(bench))
    print("\ndevice: %s" % data["context"].get("vulkan_device", "?"))
    cols = ["real_time", "points_per_s", "x_octomap", "stage12_ms", "merge_ms", "gpu_traverse_ms",
            "gpu_compact_ms", "identical_leaves"]
    print("%-28s" % "benchmark" + "".join("%16s" % c for c in cols))
    for b in data["benchmarks"]:
        cells = []
        for c in cols:
            v = b.get(c)
            cells.append("%16s" % ("-" if v is None else ("%.4g" % v)))
        print("%-28s" % b["name"] + "".join(cells) + ("  " + b["error_message"] if b.get("error_occurred") else ""))
PY
