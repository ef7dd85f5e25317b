// SPDX-License-Identifier: BSD-3-Clause
// Fuzzes the .xyz reader and the 4x4 pose file reader. Input layout: when it holds a NUL
// byte, the bytes before it are a pose file (ScanSourceOptions::pose_file) and the bytes
// after it the .xyz; otherwise the whole input is the .xyz, without a pose.
#include "fuzz_file.hpp"
#include "scan_reader_fuzzer.hpp"

#include <algorithm>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& dir = octoray::fuzz::fuzz_dir();
  octoray::ScanSourceOptions options;
  const std::uint8_t* end = data + size;
  const std::uint8_t* nul = std::find(data, end, std::uint8_t{0});
  const std::uint8_t* xyz = data;
  if (nul != end) {
    options.pose_file = dir.write("pose.txt", data, static_cast<std::size_t>(nul - data));
    xyz = nul + 1;
  }
  octoray::fuzz::read_all_scans(dir.write("input.xyz", xyz, static_cast<std::size_t>(end - xyz)), options);
  return 0;
}
