// SPDX-License-Identifier: BSD-3-Clause
// `octoray compare A B`: exit 0 when both files hold the same tree, else say where not.
#include "commands.hpp"
#include "tree_diff.hpp"

#include <octoray/io.hpp>

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

namespace octoray::cli {

namespace {

struct CompareArgs {
  std::filesystem::path a, b;
};

std::string describe(const DiffSide& side) {
  if (!side.exists) return "absent";
  std::ostringstream text;
  text << "log-odds " << std::setprecision(9) << side.log_odds;
  if (side.child_mask == 0) text << ", leaf";
  else text << ", children 0x" << std::hex << std::setw(2) << std::setfill('0') << int(side.child_mask);
  return text.str();
}

void print_difference(const CompareArgs& args, const Octree& a, const Octree& b) {
  const TreeDiff diff = diff_trees(a, b);
  std::cout << args.a.string() << " and " << args.b.string() << " differ\n";
  if (diff.first) {
    const FirstDifference& first = *diff.first;
    const double res = a.resolution_m();
    std::cout << "  first difference at depth " << first.depth << ", key (" << first.key.x << ", " << first.key.y
              << ", " << first.key.z << "), centre (" << node_centre_m(first.key.x, first.depth, res) << ", "
              << node_centre_m(first.key.y, first.depth, res) << ", " << node_centre_m(first.key.z, first.depth, res)
              << ") m\n";
    std::cout << "    A: " << describe(first.a) << "\n    B: " << describe(first.b) << "\n";
  }
  std::cout << "  nodes: " << a.node_count() << " vs " << b.node_count() << "; leaves: " << a.leaf_count() << " vs "
            << b.leaf_count() << "\n";
  std::cout << "  differing nodes: " << diff.differing_nodes << ", only in A: " << diff.only_in_a
            << ", only in B: " << diff.only_in_b << "\n";
}

int run_compare(const CompareArgs& args) {
  // Both sides read with the same parameters, so .bt leaves compare alike.
  const LogOddsParams params = to_log_odds(MapConfig{});
  const Octree a = read_tree(args.a, params);
  const Octree b = read_tree(args.b, params);
  if (a == b) {
    std::cout << "identical: " << a.node_count() << " nodes\n";
    return kExitOk;
  }
  if (a.resolution_m() != b.resolution_m()) {
    std::cout << args.a.string() << " and " << args.b.string() << " differ: resolution " << std::setprecision(17)
              << a.resolution_m() << " m vs " << b.resolution_m() << " m\n";
    return kExitDiffers;
  }
  print_difference(args, a, b);
  return kExitDiffers;
}

}  // namespace

void add_compare_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* compare = app.add_subcommand("compare", "Exit 0 when two .ot/.bt files hold the same tree, else 1");
  compare->add_option("a", args->a, "First tree file")->required();
  compare->add_option("b", args->b, "Second tree file")->required();
  compare->callback([args, &exit_code] { exit_code = run_command([&] { return run_compare(*args); }); });
}

}  // namespace octoray::cli
