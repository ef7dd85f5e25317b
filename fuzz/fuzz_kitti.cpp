// SPDX-License-Identifier: BSD-3-Clause
// Fuzzes the KITTI .bin reader with its poses.txt. Input layout: byte 0 picks the scan
// number (0-3: 00000N.bin, its line of poses.txt); the bytes up to the next NUL are
// poses.txt and the rest is the .bin (float32 x y z w records).
#include "fuzz_file.hpp"
#include "scan_reader_fuzzer.hpp"

#include <algorithm>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto& dir = octoray::fuzz::fuzz_dir();
  const std::string bin_name = "00000" + std::to_string(data[0] % 4) + ".bin";
  const std::uint8_t* end = data + size;
  const std::uint8_t* poses = data + 1;
  const std::uint8_t* nul = std::find(poses, end, std::uint8_t{0});
  dir.write("poses.txt", poses, static_cast<std::size_t>(nul - poses));
  const std::uint8_t* bin = nul == end ? end : nul + 1;
  octoray::fuzz::read_all_scans(dir.write(bin_name, bin, static_cast<std::size_t>(end - bin)));
  return 0;
}
