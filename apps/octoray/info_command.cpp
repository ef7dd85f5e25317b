// SPDX-License-Identifier: BSD-3-Clause
// `octoray info FILE`: what an .ot or .bt tree holds.
#include "commands.hpp"

#include <octoray/io.hpp>

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

namespace octoray::cli {

namespace {

struct LeafCounts {
  std::size_t occupied = 0;
  std::size_t free = 0;
};

int run_info(const std::filesystem::path& path) {
  // A .bt stores no values: its leaves take the default clamping bounds, as OctoMap reads them.
  const Octree tree = read_tree(path, to_log_odds(MapConfig{}));
  LeafCounts leaves;
  tree.for_each_leaf([&](const Leaf& leaf) { ++(tree.is_occupied(leaf.log_odds) ? leaves.occupied : leaves.free); });

  std::cout << path.string() << "\n";
  std::cout << "  resolution     " << tree.resolution_m() << " m\n";
  std::cout << "  nodes          " << tree.node_count() << "\n";
  std::cout << "  leaves         " << tree.leaf_count() << " (" << leaves.occupied << " occupied, " << leaves.free
            << " free)\n";
  if (const auto bounds = tree.metric_bounds()) {
    const Eigen::IOFormat triple(Eigen::StreamPrecision, Eigen::DontAlignCols, " ", " ", "", "", "(", ")");
    const Eigen::Vector3d size_m = bounds->max_m - bounds->min_m;
    std::cout << "  bounds         min " << bounds->min_m.transpose().format(triple) << " max "
              << bounds->max_m.transpose().format(triple) << " m\n";
    std::cout << "  size           " << size_m.x() << " x " << size_m.y() << " x " << size_m.z() << " m\n";
  } else {
    std::cout << "  bounds         none (empty tree)\n";
  }
  std::cout << "  memory         " << tree.memory_bytes() << " bytes (" << std::fixed << std::setprecision(1)
            << tree.memory_bytes() / (1024.0 * 1024.0) << " MiB in octoray's node pools)\n";
  return kExitOk;
}

}  // namespace

void add_info_command(CLI::App& app, int& exit_code) {
  auto path = std::make_shared<std::filesystem::path>();
  CLI::App* info = app.add_subcommand("info", "Print nodes, leaves, bounds and memory of an .ot or .bt tree");
  info->add_option("file", *path, "Tree file (.ot or .bt)")->required();
  info->callback([path, &exit_code] { exit_code = run_command([&] { return run_info(*path); }); });
}

}  // namespace octoray::cli
