// SPDX-License-Identifier: BSD-3-Clause
// `octoray export MAP -o OUT.ply [--depth D] [--occupied|--free]`: voxel centres as
// points, as OctoMap's octree2pointcloud lists them (it writes .pcd; this writes PLY).
#include "cli_checks.hpp"
#include "commands.hpp"
#include "tree_view_args.hpp"

#include <octoray/octree_views.hpp>

#include <iostream>
#include <memory>

namespace octoray::cli {

namespace {

struct ExportArgs {
  std::filesystem::path map, output;
  int depth = kTreeDepth;
  bool occupied = false;  // the default; the flag says so explicitly
  bool free = false;
};

int run_export(const ExportArgs& args) {
  check_output(args.output, {".ply"}, {args.map});
  const Octree tree = read_map(args.map);
  const auto selection = args.free ? VoxelSelection::free : VoxelSelection::occupied;
  const std::vector<Eigen::Vector3f> centres = voxel_centres(tree, args.depth, selection);
  const std::string what = std::string(args.free ? "free" : "occupied") + " voxel centres at depth " +
                           std::to_string(args.depth);
  write_points_ply(centres, args.output, "octoray export: " + what + " of " + args.map.filename().string());
  std::cout << "wrote " << args.output.string() << ": " << centres.size() << " " << what << "\n";
  return kExitOk;
}

}  // namespace

void add_export_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* exporter =
      app.add_subcommand("export", "Write the centres of an .ot/.bt map's occupied (or free) voxels as binary PLY");
  exporter->add_option("map", args->map, "Tree file (.ot or .bt)")->required();
  exporter->add_option("-o,--output", args->output, "Output .ply")->required();
  add_depth_option(*exporter, args->depth);
  CLI::Option* occupied = exporter->add_flag("--occupied", args->occupied, "Occupied voxels (the default)");
  exporter->add_flag("--free", args->free, "Free voxels instead")->excludes(occupied);
  exporter->footer(
      "One point a leaf of the tree cut at --depth, at its centre: a node at that depth holds the max of its "
      "children; a pruned leaf coarser than it stays one point, as in octree2pointcloud.");
  exporter->callback([args, &exit_code] { exit_code = run_command([&] { return run_export(*args); }); });
}

}  // namespace octoray::cli
