// SPDX-License-Identifier: BSD-3-Clause
// What every refused command must show: its exit code, one stderr line starting with the
// expected words, and exactly the files expected in its folder afterwards.
#pragma once

#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace octoray::test {

inline const char* const kSphericalScan = "/usr/share/doc/liboctomap-dev/examples/data/spherical_scan.graph";

/// Names of the files in `folder` (hidden ones too), sorted.
inline std::set<std::string> files_in(const std::filesystem::path& folder) {
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) names.insert(entry.path().filename().string());
  return names;
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// Exit `code`, and a single stderr line that starts with `first_words`.
inline void expect_refused(const CommandResult& result, int code, const std::string& first_words) {
  EXPECT_EQ(result.exit_code, code) << result.err;
  EXPECT_EQ(line_count(result.err), 1) << result.err;
  EXPECT_EQ(result.err.rfind(first_words, 0), 0u) << "expected '" << first_words << "...', got: " << result.err;
}

}  // namespace octoray::test
