// SPDX-License-Identifier: BSD-3-Clause
// A scan is held in memory while it is inserted. A file whose point count would not fit
// in this machine's memory is refused before anything is allocated: with Linux's
// overcommit a huge reserve() does not throw, the process is killed later instead.
#pragma once

#include <cstdint>
#include <string>

namespace octoray::detail {

/// This machine's physical memory in bytes (UINT64_MAX when unknown).
std::uint64_t physical_memory_bytes();

/// Throws IoError "<place>: a scan of N points needs X GiB, more than the Y GiB of memory
/// of this machine" when `point_count` float points exceed the physical memory.
void check_scan_fits_memory(std::uint64_t point_count, const std::string& place);

}  // namespace octoray::detail
