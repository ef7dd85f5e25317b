// SPDX-License-Identifier: BSD-3-Clause
// What every scan reader fuzz target checks: reading all scans of a file either succeeds
// or throws IoError. Any other exception, a crash, a leak or a sanitizer report is a bug.
#pragma once

#include <octoray/io.hpp>

#include <filesystem>

namespace octoray::fuzz {

inline void read_all_scans(const std::filesystem::path& path, const ScanSourceOptions& options = {}) {
  try {
    auto source = open_scan_source(path, options);
    while (const auto scan = source->next()) {
      // Touch every point so a reader that returns uninitialised or stale memory shows up.
      float sum = scan->origin_world.sum();
      for (const auto& p : scan->points_world) sum += p.sum();
      asm volatile("" : : "r"(sum));
    }
  } catch (const IoError&) {
    // Bad input answered as designed.
  }
}

}  // namespace octoray::fuzz
