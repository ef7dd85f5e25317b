#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# octoray-mpi on 1, 2 and 4 ranks against `octoray map`, side by side, REPEAT times each,
# interleaved: prints each run's summary lines (docs/benchmarks.md, "Distributed mapping").
# Usage: scripts/bench-mpi.sh BUILD_DIR INPUT RESOLUTION SHARD_DEPTH [REPEAT]
set -euo pipefail
build=$1 input=$2 resolution=$3 depth=$4 repeat=${5:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
uptime
for run in $(seq "$repeat"); do
  for threads in 1 2; do
    echo "== octoray map --threads $threads (run $run)"
    "$build/apps/octoray/octoray" map "$input" -o "$out/single.bt" --resolution "$resolution" --max-range 30 \
      --threads "$threads" | grep -E "time total|map memory|peak memory|nodes"
  done
  for ranks in 1 2 4; do
    echo "== octoray-mpi -n $ranks --threads 1 (run $run)"
    # yield_when_idle: a rank waiting in MPI gives its core to one that works (oversubscribed).
    mpirun --oversubscribe --allow-run-as-root --mca mpi_yield_when_idle 1 -n "$ranks" \
      "$build/apps/octoray-mpi/octoray-mpi" "$input" -o "$out/ranks.bt" --resolution "$resolution" --max-range 30 \
      --threads 1 --shard-depth "$depth" | sed -n -e '/time total\|bytes sent \/ scan/p' -e '/  rank  /,$p'
    cmp "$out/single.bt" "$out/ranks.bt"
  done
done
uptime
