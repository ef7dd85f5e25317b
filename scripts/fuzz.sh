#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Builds the libFuzzer targets in build-fuzz/ (clang) and runs each for a bounded time,
# niced, one after another. Usage: scripts/fuzz.sh [SECONDS_PER_TARGET [TARGET...]]
# (default 600 s, every target). Per target: corpus in build-fuzz/corpus/<target>/ (seeded
# from tests/data by make-fuzz-corpus.py, grown by the run), crashes in
# build-fuzz/artifacts/<target>/, the log in build-fuzz/logs/<target>.log.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:-600}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_graph fuzz_kitti fuzz_ply fuzz_xyz fuzz_ot fuzz_bt fuzz_mls)
build_dir="${BUILD_DIR:-build-fuzz}"

CXX="${CXX:-clang++}" cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DOCTORAY_BUILD_FUZZERS=ON -DOCTORAY_BUILD_TESTS=OFF -DOCTORAY_BUILD_BENCH=OFF -DOCTORAY_BUILD_APPS=OFF -DOCTORAY_BUILD_PYTHON=OFF >/dev/null
nice -n 10 cmake --build "$build_dir" -j "${JOBS:-2}"
python3 scripts/make-fuzz-corpus.py "$build_dir/corpus"

export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
for target in "${targets[@]}"; do
  mkdir -p "$build_dir/artifacts/$target" "$build_dir/logs"
  log="$build_dir/logs/$target.log"
  # A reader needs no more than a few MB for an 8 KB input: a bigger allocation is a
  # missing size check. A 10 s input is a hang.
  if nice -n 10 "$build_dir/fuzz/$target" -max_total_time="$seconds" -max_len=8192 -timeout=10 \
      -malloc_limit_mb=512 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$build_dir/artifacts/$target/" "$build_dir/corpus/$target" >"$log" 2>&1; then
    echo "$target: ok: $(grep -E '^#[0-9]+.*(pulse|DONE)' "$log" | tail -1)"
  else
    status=1
    echo "$target: FAILED, see $log and $build_dir/artifacts/$target/"
  fi
  grep -E '^stat::(number_of_executed_units|peak_rss_mb)' "$log" | sed "s/^/  /"
done
exit "$status"
