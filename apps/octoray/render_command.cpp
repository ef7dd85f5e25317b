// SPDX-License-Identifier: BSD-3-Clause
// `octoray render MAP -o OUT.png [--depth D] [--z Z | --top]`: a picture of an .ot/.bt map
// at one depth, as the lecture's 0.08 / 0.64 / 1.28 m views of one map.
#include "cli_checks.hpp"
#include "commands.hpp"
#include "tree_view_args.hpp"

#include <octoray/octree_views.hpp>

#include <iostream>
#include <memory>

namespace octoray::cli {

namespace {

struct RenderArgs {
  std::filesystem::path map, output;
  OctreeView view;
  bool top = false;  // the default; the flag says so explicitly
};

int run_render(const RenderArgs& args) {
  check_output(args.output, {".png"}, {args.map});
  const Octree tree = read_map(args.map);
  write_octree_png(tree, args.output, args.view);
  std::cout << "wrote " << args.output.string() << ": " << (args.view.slice_z_m ? "slice" : "top view")
            << " at depth " << args.view.depth << ", " << tree.node_size_m(args.view.depth) << " m a pixel\n";
  return kExitOk;
}

}  // namespace

void add_render_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* render =
      app.add_subcommand("render", "Render an .ot/.bt map as PNG at a depth: a slice at height Z, or the top view");
  render->add_option("map", args->map, "Tree file (.ot or .bt)")->required();
  render->add_option("-o,--output", args->output, "Output .png")->required();
  add_depth_option(*render, args->view.depth);
  CLI::Option* slice = render->add_option("--z", args->view.slice_z_m, "Slice at this height, metres")
                           ->check(finite_number());
  render->add_flag("--top", args->top, "Top view: height of the highest occupied node of each column (the default)")
      ->excludes(slice);
  render->footer(
      "One pixel a node at --depth, north up. Slice: occupied black, free white, unknown grey. Top view: height "
      "of the highest occupied node's top face, blue (low) to red (high); free-only columns white, unknown grey.");
  render->callback([args, &exit_code] { exit_code = run_command([&] { return run_render(*args); }); });
}

}  // namespace octoray::cli
