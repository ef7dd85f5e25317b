// SPDX-License-Identifier: BSD-3-Clause
// Ctrl-C (SIGINT) and SIGTERM during `octoray map`: the run stops after the scan being
// inserted and writes the map so far, instead of dying with hours of work unsaved.
#pragma once

#include <csignal>

namespace octoray::cli {

/// Catches SIGINT and SIGTERM while it lives. The handler only records the signal; a
/// second signal finds the default action back and ends the process at once.
class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

  /// The signal received, or 0.
  int signal() const;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

}  // namespace octoray::cli
