// SPDX-License-Identifier: BSD-3-Clause
// `octoray query MAP X Y Z [--depth D]`: what the tree holds at a point, at one depth
// (OcTree::search(key, depth)), one "name value" a line.
#include "cli_checks.hpp"
#include "commands.hpp"
#include "tree_view_args.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

namespace octoray::cli {

namespace {

struct QueryArgs {
  std::filesystem::path map;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  int depth = kTreeDepth;
};

int run_query(const QueryArgs& args) {
  const Octree tree = read_map(args.map);
  const Eigen::Vector3d point_m(args.x_m, args.y_m, args.z_m);
  const auto key = tree.coord_to_key(point_m);
  if (!key) {
    std::ostringstream message;
    message << "point (" << args.x_m << ", " << args.y_m << ", " << args.z_m << ") m is outside the key range of "
            << args.map.string() << " (+-" << tree.resolution_m() * kTreeMaxVal << " m at " << tree.resolution_m()
            << " m)";
    throw std::invalid_argument(message.str());
  }
  const auto hit = tree.search(*key, args.depth);
  // An unknown point has no node: report the node of the asked depth that would hold it.
  const int depth = hit ? hit->depth : args.depth;
  const Eigen::Vector3d centre_m = tree.key_to_coord(*key, depth);
  char line[160];
  if (hit) {
    // Nine digits give the float back exactly.
    std::snprintf(line, sizeof(line), "state       %s\nprobability %.9g\nlog_odds    %.9g\n",
                  tree.is_occupied(hit->log_odds) ? "occupied" : "free", probability(hit->log_odds),
                  double(hit->log_odds));
  } else {
    std::snprintf(line, sizeof(line), "state       unknown\n");
  }
  std::cout << line;
  std::snprintf(line, sizeof(line), "depth       %d\nsize_m      %.9g\ncentre_m    %.9g %.9g %.9g\n", depth,
                tree.node_size_m(depth), centre_m.x(), centre_m.y(), centre_m.z());
  std::cout << line;
  return kExitOk;
}

}  // namespace

void add_query_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<QueryArgs>();
  CLI::App* query = app.add_subcommand(
      "query", "Print occupancy, probability, log-odds and node size of an .ot/.bt map at X Y Z and a depth");
  query->add_option("map", args->map, "Tree file (.ot or .bt)")->required();
  query->add_option("x", args->x_m, "X in metres")->required()->check(finite_number());
  query->add_option("y", args->y_m, "Y in metres")->required()->check(finite_number());
  query->add_option("z", args->z_m, "Z in metres")->required()->check(finite_number());
  add_depth_option(*query, args->depth);
  query->footer(
      "state is occupied, free or unknown (no node holds the point). depth and size_m are the node's: a pruned "
      "node coarser than --depth answers for all its children, as OcTree::search(key, depth) does.");
  query->callback([args, &exit_code] { exit_code = run_command([&] { return run_query(*args); }); });
}

}  // namespace octoray::cli
