// SPDX-License-Identifier: BSD-3-Clause
#include "rank_summary.hpp"

#include "map_summary.hpp"
#include "rank_agreement.hpp"

#include <algorithm>
#include <iomanip>
#include <ostream>
#include <vector>

namespace octoray::mpi {

namespace {

constexpr double kMiB = 1024.0 * 1024.0;

}  // namespace

void print_rank_summary(std::ostream& out, const RunDescription& run, const RankReport& mine, MPI_Comm comm) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  std::vector<RankReport> reports(rank == 0 ? static_cast<std::size_t>(ranks) : 0);
  check_mpi(MPI_Gather(&mine, sizeof(RankReport), MPI_BYTE, reports.data(), sizeof(RankReport), MPI_BYTE, 0, comm),
            "MPI_Gather");
  if (rank != 0) return;

  InsertStats total;
  uint64_t bytes_sent = 0;
  double total_s = 0.0;
  for (const RankReport& r : reports) {
    total.scans += r.stats.scans;
    total.points += r.stats.points;
    total += static_cast<const RayCounters&>(r.stats);
    total.voxel_updates += r.stats.voxel_updates;
    bytes_sent += r.traffic.bytes_sent;
    total_s = std::max(total_s, r.total_s);
  }
  out << "octoray-mpi: " << run.output.string() << " (resolution " << run.resolution_m << " m, backend "
      << run.backend << ", shard depth " << run.shard_depth << ")\n";
  cli::summary_row(out, "ranks", static_cast<uint64_t>(ranks));
  cli::print_insert_counts(out, total);
  cli::summary_row(out, "nodes", run.node_count);
  cli::summary_row(out, "bytes sent", bytes_sent);
  cli::summary_row(out, "bytes sent / scan", total.scans > 0 ? bytes_sent / total.scans : 0);
  cli::summary_row(out, "exchange batches", reports[0].traffic.batches);
  cli::summary_time_row(out, "time total", total_s);
  out << "  rank  scans   read s  traverse s  exchange s  merge s  write s  total s  updates owned  map MiB"
         "  peak MiB  sent MiB\n";
  for (int r = 0; r < ranks; ++r) {
    const RankReport& p = reports[static_cast<std::size_t>(r)];
    out << "  " << std::setw(4) << r << std::setw(7) << p.stats.scans << std::setprecision(3) << std::setw(9)
        << p.read_s << std::setw(12) << p.times.traverse_s << std::setw(12) << p.times.exchange_s << std::setw(9)
        << p.times.merge_s << std::setw(9) << p.write_s << std::setw(9) << p.total_s << std::setw(15)
        << p.traffic.updates_owned << std::setprecision(1) << std::setw(9) << p.map_bytes / kMiB << std::setw(10)
        << p.peak_bytes / kMiB << std::setw(10) << p.traffic.bytes_sent / kMiB << "\n";
  }
  out.unsetf(std::ios::floatfield);
}

}  // namespace octoray::mpi
