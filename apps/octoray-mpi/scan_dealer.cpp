// SPDX-License-Identifier: BSD-3-Clause
#include "scan_dealer.hpp"

#include "rank_status.hpp"

#include "core/clock.hpp"

namespace octoray::mpi {

ScanDealer::ScanDealer(const cli::MapArgs& args, int rank, int ranks, std::uint64_t first_scan)
    : args_(args),
      options_(cli::source_options(args)),
      ranks_(ranks),
      target_(first_scan + static_cast<std::uint64_t>(rank)) {}

std::optional<DealtScan> ScanDealer::next() {
  const auto start = std::chrono::steady_clock::now();
  const auto next_input = [&] {
    first_of_input_ += read_in_input_;
    read_in_input_ = 0;
    source_.reset();
    ++input_;
  };
  std::size_t reported_input = args_.inputs.size();
  while (input_ < args_.inputs.size()) {
    if (reported_input != input_) {
      rank_status::report("reading " + args_.inputs[input_].string() + " scan " +
                          std::to_string(target_ - first_of_input_));
      reported_input = input_;
    }
    if (!source_) source_ = open_scan_source(args_.inputs[input_], options_);
    if (const auto scans = source_->size_hint(); scans && first_of_input_ + *scans <= target_) {
      read_in_input_ = *scans;  // every scan of it belongs to other ranks
      next_input();
      continue;
    }
    std::optional<Scan> scan = source_->next();
    if (!scan) {
      next_input();
      continue;
    }
    const std::uint64_t index = first_of_input_ + read_in_input_++;
    if (index < target_) continue;  // another rank's
    target_ += static_cast<std::uint64_t>(ranks_);
    if (args_.origin_shift) cli::shift_scan(*scan, *args_.origin_shift);
    read_s_ += detail::seconds_since(start);
    return DealtScan{std::move(*scan), args_.inputs[input_], index - first_of_input_};
  }
  read_s_ += detail::seconds_since(start);
  return std::nullopt;
}

}  // namespace octoray::mpi
