// SPDX-License-Identifier: BSD-3-Clause
// Ctrl-C (SIGINT) and SIGTERM during `octoray map`. Before the first scan is mapped there is
// nothing to save, and the process may be blocked in a read: a signal ends it at once.
// After that, the run stops after the scan being inserted and saves the map so far,
// instead of dying with hours of work unsaved.
#pragma once

#include <csignal>

namespace octoray::cli {

/// Catches SIGINT and SIGTERM while it lives. Until save_on_signal(), the handler prints
/// "octoray: stopped by signal N; nothing was written" and exits with 128 + N. After it,
/// the handler only records the signal; a second signal finds the default action back and
/// ends the process at once.
class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

  /// There is work to save from now on: a signal stops the run instead of ending it.
  void save_on_signal();
  /// The signal received after save_on_signal(), or 0.
  int signal() const;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

}  // namespace octoray::cli
