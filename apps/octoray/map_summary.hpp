// SPDX-License-Identifier: BSD-3-Clause
// The report `octoray map` prints on stdout when it is done.
#pragma once

#include <octoray/mapper.hpp>

#include <filesystem>
#include <iosfwd>

namespace octoray::cli {

/// Wall-clock seconds of the parts of a map run that InsertStats does not time.
struct MapTimes {
  double read_s = 0.0;   ///< waiting for scans to be read and posed (the reader reads ahead)
  double write_s = 0.0;  ///< writing the output file
  double total_s = 0.0;  ///< the whole command
};

void print_map_summary(std::ostream& out, const Mapper& mapper, const MapTimes& times,
                       const std::filesystem::path& output);

/// One summary line: the name left in 20 columns, the value right in 14 (`octoray map`'s
/// and `octoray-mpi`'s summaries share the layout).
void summary_row(std::ostream& out, const char* name, uint64_t value);
void summary_time_row(std::ostream& out, const char* name, double seconds, const char* note = "");
/// The rows of the scans' counters: scans, points, non-finite skipped, rays, dropped rays,
/// ray steps, voxel updates.
void print_insert_counts(std::ostream& out, const InsertStats& stats);

/// Peak resident memory of this process so far, in bytes (getrusage's ru_maxrss).
std::size_t peak_memory_bytes();

}  // namespace octoray::cli
