#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# octoray-mpi on 1, 2 and 4 ranks against `octoray map`, side by side, REPEAT times each,
# interleaved: prints each run's summary lines (docs/benchmarks.md, "Distributed mapping"),
# and first the peak memory of a trivial MPI program on as many ranks (Open MPI's own part
# of a rank's peak). BACKEND defaults to tbb: `auto` probes Vulkan, and lavapipe's libraries,
# once loaded, stay in every process's memory.
# Usage: scripts/bench-mpi.sh BUILD_DIR INPUT RESOLUTION SHARD_DEPTH [REPEAT] [BACKEND]
set -euo pipefail
build=$1 input=$2 resolution=$3 depth=$4 repeat=${5:-3} backend=${6:-tbb}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
mpirun=(mpirun --oversubscribe --allow-run-as-root --mca mpi_yield_when_idle 1)
cat >"$out/trivial.c" <<'C'
#include <mpi.h>
#include <stdio.h>
#include <sys/resource.h>
int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, counts[256] = {0}, received[256];
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Alltoall(counts, 1, MPI_INT, received, 1, MPI_INT, MPI_COMM_WORLD);
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  printf("  trivial MPI program, rank %d: peak %.1f MiB\n", rank, usage.ru_maxrss / 1024.0);
  MPI_Finalize();
  return 0;
}
C
mpicc -O2 "$out/trivial.c" -o "$out/trivial"
uptime
for ranks in 1 2 4; do "${mpirun[@]}" -n "$ranks" "$out/trivial" | sort; done
for run in $(seq "$repeat"); do
  for threads in 1 2; do
    echo "== octoray map --threads $threads (run $run)"
    "$build/apps/octoray/octoray" map "$input" -o "$out/single.bt" --resolution "$resolution" --max-range 30 \
      --threads "$threads" --backend "$backend" | grep -E "time total|map memory|peak memory|nodes"
  done
  for ranks in 1 2 4; do
    echo "== octoray-mpi -n $ranks --threads 1 (run $run)"
    # yield_when_idle: a rank waiting in MPI gives its core to one that works (oversubscribed).
    "${mpirun[@]}" -n "$ranks" "$build/apps/octoray-mpi/octoray-mpi" "$input" -o "$out/ranks.bt" \
      --resolution "$resolution" --max-range 30 --threads 1 --backend "$backend" --shard-depth "$depth" |
      sed -n -e '/time total\|bytes sent \/ scan\|exchange batches/p' -e '/  rank  /,$p'
    cmp "$out/single.bt" "$out/ranks.bt"
  done
done
uptime
