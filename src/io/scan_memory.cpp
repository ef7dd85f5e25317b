// SPDX-License-Identifier: BSD-3-Clause
#include "io/scan_memory.hpp"

#include <octoray/io.hpp>

#include <cstdio>
#include <unistd.h>

namespace octoray::detail {

std::uint64_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_bytes = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_bytes <= 0) return UINT64_MAX;  // unknown: let the allocator decide
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page_bytes);
}

namespace {

std::string gib(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return text;
}

}  // namespace

void check_scan_fits_memory(std::uint64_t point_count, const std::string& place) {
  static const std::uint64_t memory_bytes = physical_memory_bytes();
  constexpr std::uint64_t kPointBytes = sizeof(Eigen::Vector3f);
  if (point_count <= memory_bytes / kPointBytes) return;
  throw IoError(place + ": a scan of " + std::to_string(point_count) + " points needs " +
                gib(static_cast<double>(point_count) * kPointBytes) + ", more than the " +
                gib(static_cast<double>(memory_bytes)) + " of memory of this machine");
}

}  // namespace octoray::detail
