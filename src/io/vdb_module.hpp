// SPDX-License-Identifier: BSD-3-Clause
// The boundary between the library and the OpenVDB writer module (liboctoray_vdb.so).
// OpenVDB and the libraries it needs cost every process that links them about 60-120 ms
// of dynamic linking and 31 MiB of resident memory at start, whether it writes a .vdb or
// not; as a module loaded on the first .vdb write, only that write pays. Plain types
// only, so the library does not see OpenVDB's headers.
#pragma once

#include <array>
#include <cstddef>
#include <ostream>
#include <string>

namespace octoray::detail {

/// A dense grid as VoxelGrid holds it: values x slowest, z fastest, NaN unknown.
struct VdbGridView {
  double resolution_m;
  std::array<int, 3> first_index;  // the OpenVDB index of values[0]: key - 32768
  std::array<std::size_t, 3> shape;
  const float* values;
};

/// The module's one entry point: writes `grid` to `out` as a .vdb stream; on failure
/// returns false with the reason in `error`.
using WriteVdbFunction = bool (*)(const VdbGridView& grid, std::ostream& out, std::string& error);
inline constexpr const char* kWriteVdbSymbol = "octoray_write_vdb_v1";

}  // namespace octoray::detail
