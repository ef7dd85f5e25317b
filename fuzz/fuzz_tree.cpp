// SPDX-License-Identifier: BSD-3-Clause
// Fuzzes read_tree on .ot or .bt files (built twice, OCTORAY_FUZZ_TREE_EXTENSION naming
// which corpus it is meant for; read_tree itself tells the formats by their first line).
// A tree that reads must also survive what a user does next: bounds, counts, writing
// both formats; and an .ot written from it must read back as the same tree.
#include "fuzz_file.hpp"

#include <octoray/io.hpp>

namespace {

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
    if (!(octoray::read_tree(dir.path() / "copy.ot", params()) == tree)) __builtin_trap();
  } catch (const octoray::IoError&) {
    // Bad input answered as designed.
  }
  return 0;
}
