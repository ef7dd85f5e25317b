// SPDX-License-Identifier: BSD-3-Clause
// Numbers in the one-line summaries of the representations `octoray map` writes beside the
// octree, the same whatever the stream's format flags.
#pragma once

#include "core/value_checks.hpp"

#include <cstddef>
#include <cstdio>
#include <string>

namespace octoray::cli {

/// As `std::ostream << value` with default flags: "0.2", "-30.2", "1e+03".
using detail::number_text;

/// Seconds to two decimals: "0.02 s".
inline std::string seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f s", seconds);
  return text;
}

/// Megabytes (10^6 bytes) to one decimal: "25.4 MB".
inline std::string megabytes_text(std::size_t bytes) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f MB", double(bytes) / 1e6);
  return text;
}

}  // namespace octoray::cli
