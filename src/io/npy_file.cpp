// SPDX-License-Identifier: BSD-3-Clause
// numpy's .npy format, version 1.0: magic, version, a little-endian u16 header length,
// a Python dict literal padded with spaces to a multiple of 64 bytes, then the data.
#include "io/atomic_file.hpp"

#include <octoray/voxel_grid.hpp>

#include <ostream>
#include <string>

namespace octoray {

void VoxelGrid::write_npy(const std::filesystem::path& path) const {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(shape_[0]) + ", " +
                       std::to_string(shape_[1]) + ", " + std::to_string(shape_[2]) + "), }";
  const std::size_t prefix = 10;  // magic (6), version (2), header length (2)
  header.append(63 - (prefix + header.size()) % 64, ' ');
  header.push_back('\n');
  const auto length = static_cast<uint16_t>(header.size());
  detail::write_atomically(path, [&](std::ostream& out) {
    out.write("\x93NUMPY\x01\x00", 8);
    const char length_bytes[2] = {static_cast<char>(length & 0xFF), static_cast<char>(length >> 8)};
    out.write(length_bytes, 2);
    out << header;
    // float32 in memory is the file's '<f4' (x86-64 and arm64 are little endian).
    out.write(reinterpret_cast<const char*>(values_.data()), static_cast<std::streamsize>(memory_bytes()));
  });
}

}  // namespace octoray
