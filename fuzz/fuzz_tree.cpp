// SPDX-License-Identifier: BSD-3-Clause
// Fuzzes read_tree on .ot or .bt files (built twice, OCTORAY_FUZZ_TREE_EXTENSION naming
// which corpus it is meant for; read_tree itself tells the formats by their first line).
// A tree that reads must also survive what a user does next: bounds, counts, writing
// both formats; and an .ot written from it must read back and write the same bytes again.
// (Not the same tree: the header prints the resolution to 6 digits, as OctoMap does, so
// a resolution like 0.0666666666 reads back rounded; fuzz_ot and fuzz_bt first tripped on
// that with operator==.)
#include "fuzz_file.hpp"

#include <octoray/io.hpp>

#include <fstream>
#include <iterator>
#include <string>

namespace {

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

const octoray::LogOddsParams& params() {
  static const octoray::LogOddsParams log_odds = octoray::to_log_odds(octoray::MapConfig{});
  return log_odds;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& dir = octoray::fuzz::fuzz_dir();
  try {
    const octoray::Octree tree = octoray::read_tree(dir.write("input" OCTORAY_FUZZ_TREE_EXTENSION, data, size), params());
    const std::size_t nodes = tree.node_count();
    if (tree.leaf_count() > nodes) __builtin_trap();
    (void)tree.metric_bounds();
    octoray::write_bt(tree, dir.path() / "copy.bt");
    octoray::write_ot(tree, dir.path() / "copy.ot");
    const octoray::Octree again = octoray::read_tree(dir.path() / "copy.ot", params());
    if (again.node_count() != nodes) __builtin_trap();
    octoray::write_ot(again, dir.path() / "again.ot");
    if (file_bytes(dir.path() / "copy.ot") != file_bytes(dir.path() / "again.ot")) __builtin_trap();
  } catch (const octoray::IoError&) {
    // Bad input answered as designed.
  }
  return 0;
}
