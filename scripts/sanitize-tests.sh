#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Builds the test suite with AddressSanitizer + UBSan in build-asan/ and runs it (without
# the `long` label). Extra arguments go to ctest, e.g. `-E Exactness` to pick a subset.
# Environment: BUILD_DIR (default build-asan), JOBS (default 2), CXX (default compiler).
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir="${BUILD_DIR:-build-asan}"
jobs="${JOBS:-2}"

# octoray-mpi is left out: its ranks run inside Open MPI's runtime (mpirun, its libraries),
# which is not built with the sanitizers; the plain build tests it.
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DOCTORAY_SANITIZE=ON -DOCTORAY_BUILD_BENCH=OFF -DOCTORAY_MPI=OFF
cmake --build "$build_dir" -j "$jobs"

# Leaks count as failures; a report names its source line and aborts the test.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The Vulkan driver's own leaks (see the file) would fail every test that touches lavapipe.
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan-suppressions.txt:print_suppressions=0"
ctest --test-dir "$build_dir" -LE long --output-on-failure -j "$jobs" "$@"
