// SPDX-License-Identifier: BSD-3-Clause
// A one-line progress bar with rate and ETA, drawn on stderr only when stderr is a
// terminal, so logs and pipes get no control characters.
#pragma once

#include <chrono>
#include <cstdint>

namespace octoray::cli {

class ProgressBar {
 public:
  /// Draws only when stderr is a terminal.
  ProgressBar();
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// `fraction_done` in [0, 1]; `points` inserted so far. Redraws at most ~10 times a second.
  void update(double fraction_done, uint64_t points);
  /// Clears the line so the summary starts on a clean one.
  void finish();

 private:
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace octoray::cli
