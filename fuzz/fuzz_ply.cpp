// SPDX-License-Identifier: BSD-3-Clause
// Fuzzes the PLY reader (ascii and binary little endian): the input is the whole file.
#include "fuzz_file.hpp"
#include "scan_reader_fuzzer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  octoray::fuzz::read_all_scans(octoray::fuzz::fuzz_dir().write("input.ply", data, size));
  return 0;
}
