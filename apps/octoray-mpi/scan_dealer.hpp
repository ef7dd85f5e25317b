// SPDX-License-Identifier: BSD-3-Clause
// The scans one rank traces: scan k of the log (counted over all inputs, in order, as
// `octoray map` reads them) belongs to rank k mod N.
#pragma once

#include "map_args.hpp"

#include <octoray/io.hpp>
#include <octoray/scan.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>

namespace octoray::mpi {

struct DealtScan {
  Scan scan;  ///< posed, with --origin-shift applied
  std::filesystem::path input;
  std::uint64_t index_in_input = 0;
};

class ScanDealer {
 public:
  /// Deals from scan `first_scan` of the log on (a resumed run: the scans its checkpoint holds).
  ScanDealer(const cli::MapArgs& args, int rank, int ranks, std::uint64_t first_scan = 0);
  /// This rank's scan of the next round; nothing once the log ends before it. An input
  /// whose scan count is known and holds none of this rank's scans is not read. Throws
  /// IoError (naming the file) on bad input.
  std::optional<DealtScan> next();
  double read_s() const { return read_s_; }

 private:
  const cli::MapArgs& args_;
  ScanSourceOptions options_;
  int ranks_;
  std::uint64_t target_;  ///< index of the scan to deal next, over the whole log
  std::size_t input_ = 0;
  std::unique_ptr<ScanSource> source_;
  std::uint64_t first_of_input_ = 0;  ///< log index of the current input's first scan
  std::uint64_t read_in_input_ = 0;
  double read_s_ = 0.0;
};

}  // namespace octoray::mpi
