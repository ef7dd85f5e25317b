// SPDX-License-Identifier: BSD-3-Clause
// Fuzzes read_mls. The input is an .mls file without its last 4 bytes: the harness appends
// the input's true CRC-32, so mutations reach the cell parser and the success path instead
// of stopping at the checksum (whose check is a plain comparison). A map that reads is
// written back and must read again.
#include "fuzz_file.hpp"

#include <octoray/mls_io.hpp>

#include <vector>
#include <zlib.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& dir = octoray::fuzz::fuzz_dir();
  std::vector<std::uint8_t> file(data, data + size);
  const auto crc = static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), data, static_cast<uInt>(size)));
  for (int byte = 0; byte < 4; ++byte) file.push_back(static_cast<std::uint8_t>(crc >> (8 * byte)));
  try {
    const octoray::MlsMap map = octoray::read_mls(dir.write("input.mls", file.data(), file.size()));
    octoray::write_mls(map, dir.path() / "copy.mls");
    if (octoray::read_mls(dir.path() / "copy.mls").cell_count() != map.cell_count()) __builtin_trap();
  } catch (const octoray::IoError&) {
    // Bad input answered as designed.
  }
  return 0;
}
