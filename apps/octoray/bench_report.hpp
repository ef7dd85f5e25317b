// SPDX-License-Identifier: BSD-3-Clause
// `octoray bench`'s outputs: the table on stdout and the --json file scripts/plot_bench.py reads.
#pragma once

#include "bench_runner.hpp"

#include <iosfwd>

namespace octoray::cli {

/// The workload, the notes a reader needs (OpenMP, load), one row per configuration, and a
/// FAIL line for every octoray map that differs from OctoMap's.
void print_bench_table(std::ostream& out, const BenchResults& results);

/// All rows with their raw samples, rates derived from the medians, and the machine.
void write_bench_json(std::ostream& out, const BenchResults& results);

}  // namespace octoray::cli
