// SPDX-License-Identifier: BSD-3-Clause
// `octoray mls query|render|export|from-octree`: look into and convert .mls maps.
#include "cli_checks.hpp"
#include "commands.hpp"

#include <octoray/elevation.hpp>
#include <octoray/mls_io.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace octoray::cli {

namespace {

struct MlsArgs {
  std::filesystem::path input;
  std::filesystem::path output;
  double x_m = 0.0, y_m = 0.0;
  std::string layer = "top";
  MlsConfig config;
};

int run_query(const MlsArgs& args) {
  const MlsMap map = read_mls(args.input);
  const CellIndex cell = map.cell_of(args.x_m, args.y_m);
  const auto patches = map.patches(cell);
  std::cout << "cell " << cell.x << " " << cell.y << ": " << patches.size() << " patches, "
            << to_string(extended_cell(map, cell).cell_class) << "\n";
  if (!patches.empty()) std::cout << "mean_m variance_m2 depth_m class\n";
  for (std::size_t i = 0; i < patches.size(); ++i) {
    char line[96];
    std::snprintf(line, sizeof(line), "%.4f %.3g %.4f ", patches[i].mean_m, patches[i].variance_m2, patches[i].depth_m);
    std::cout << line << to_string(classify_patch(map, cell, i)) << "\n";
  }
  return kExitOk;
}

int run_render(const MlsArgs& args) {
  check_output(args.output, {".png"}, {args.input});
  write_mls_png(read_mls(args.input), args.output, *parse_mls_layer(args.layer));
  std::cout << "wrote " << args.output.string() << "\n";
  return kExitOk;
}

int run_export(const MlsArgs& args) {
  check_output(args.output, {".ply"}, {args.input});
  const MlsMap map = read_mls(args.input);
  write_mls_ply(map, args.output);
  std::cout << "wrote " << args.output.string() << " (" << map.patch_count() << " patches)\n";
  return kExitOk;
}

int run_from_octree(const MlsArgs& args) {
  validate_as_options({{"gap_m", "--gap"}, {"robot_height_m", "--robot-height"}}, [&] { validate(args.config); });
  check_output(args.output, {".mls"}, {args.input});
  // A .bt stores no values: its leaves take the clamp bounds, which are either side of the
  // occupancy threshold whatever the parameters, so the defaults serve.
  const Octree tree = read_tree(args.input, to_log_odds(MapConfig{}));
  std::optional<MlsMap> built;
  try {
    built.emplace(mls_from_octree(tree, args.config));
  } catch (const std::length_error& error) {
    throw IoError(args.input.string() + ": " + error.what());
  }
  const MlsMap& map = *built;
  write_mls(map, args.output);
  std::cout << "wrote " << args.output.string() << ": " << map.cell_count() << " cells, "
            << map.patch_count() << " patches at " << map.resolution_m() << " m\n";
  return kExitOk;
}

}  // namespace

void add_mls_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<MlsArgs>();
  CLI::App* mls = app.add_subcommand("mls", "Query, render, export or build multi-level surface maps (.mls)");
  mls->require_subcommand(1);
  auto run = [args, &exit_code](int (*body)(const MlsArgs&)) {
    return [args, &exit_code, body] { exit_code = run_command([&] { return body(*args); }); };
  };

  CLI::App* query = mls->add_subcommand("query", "Print the patches of the cell at X Y: mean, variance, depth, class");
  query->add_option("file", args->input, "Map (.mls)")->required();
  query->add_option("x", args->x_m, "X in metres")->required()->check(finite_number());
  query->add_option("y", args->y_m, "Y in metres")->required()->check(finite_number());
  query->callback(run(run_query));

  CLI::App* render = mls->add_subcommand("render", "Render a layer as PNG, one pixel a cell, north up");
  render->add_option("file", args->input, "Map (.mls)")->required();
  render->add_option("-o,--output", args->output, "Output .png")->required();
  render->add_option("--layer", args->layer,
                     "top: highest surface; bottom: lowest; class: traversability; extended: the extended elevation "
                     "map's class (seen from above grey, vertical blue, gap yellow)")
      ->check(CLI::IsMember({"top", "bottom", "class", "extended"}))
      ->capture_default_str();
  render->callback(run(run_render));

  CLI::App* exporter = mls->add_subcommand("export", "Export the patches as PLY boxes coloured by class");
  exporter->add_option("file", args->input, "Map (.mls)")->required();
  exporter->add_option("-o,--output", args->output, "Output .ply")->required();
  exporter->callback(run(run_export));

  CLI::App* from_octree = mls->add_subcommand("from-octree", "Build an MLS map from the occupied voxels of an .ot/.bt");
  from_octree->add_option("input", args->input, "Octree (.ot or .bt)")->required();
  from_octree->add_option("-o,--output", args->output, "Output .mls")->required();
  from_octree->add_option("--gap", args->config.gap_m, "Free height that separates two surfaces, metres")
      ->check(positive_number())
      ->capture_default_str();
  from_octree->add_option("--robot-height", args->config.robot_height_m, "Robot height in metres")
      ->check(positive_number())
      ->capture_default_str();
  from_octree->callback(run(run_from_octree));
}

}  // namespace octoray::cli
