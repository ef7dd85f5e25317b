// SPDX-License-Identifier: BSD-3-Clause
// .npy version 1.0: magic, version, a little-endian u16 header length, a Python dict
// literal padded with spaces to a multiple of 64 bytes, then the data.
#include "io/npy_file.hpp"

#include "io/atomic_file.hpp"

#include <octoray/voxel_grid.hpp>

#include <cstdint>
#include <ostream>
#include <string>

namespace octoray {

void detail::write_npy_float32(const std::filesystem::path& path, std::span<const std::size_t> shape,
                               std::span<const float> values) {
  std::string dims;
  for (const std::size_t extent : shape) dims += (dims.empty() ? "" : ", ") + std::to_string(extent);
  if (shape.size() == 1) dims += ",";  // a Python tuple of one
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + dims + "), }";
  const std::size_t prefix = 10;  // magic (6), version (2), header length (2)
  header.append(63 - (prefix + header.size()) % 64, ' ');
  header.push_back('\n');
  const auto length = static_cast<uint16_t>(header.size());
  write_atomically(path, [&](std::ostream& out) {
    out.write("\x93NUMPY\x01\x00", 8);
    const char length_bytes[2] = {static_cast<char>(length & 0xFF), static_cast<char>(length >> 8)};
    out.write(length_bytes, 2);
    out << header;
    // float32 in memory is the file's '<f4' (x86-64 and arm64 are little endian).
    out.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(values.size_bytes()));
  });
}

void VoxelGrid::write_npy(const std::filesystem::path& path) const {
  detail::write_npy_float32(path, shape_, values_);
}

}  // namespace octoray
