// SPDX-License-Identifier: BSD-3-Clause
// Wall-clock stage times, as the summaries report them.
#pragma once

#include <chrono>

namespace octoray::detail {

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace octoray::detail
