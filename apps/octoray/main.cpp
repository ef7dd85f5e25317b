// SPDX-License-Identifier: BSD-3-Clause
#include "cli_checks.hpp"
#include "commands.hpp"

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"octoray: OctoMap-exact parallel occupancy mapping"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "octoray " OCTORAY_VERSION);
  int exit_code = octoray::cli::kExitOk;
  octoray::cli::add_map_command(app, exit_code);
  octoray::cli::add_info_command(app, exit_code);
  octoray::cli::add_compare_command(app, exit_code);
  octoray::cli::add_query_command(app, exit_code);
  octoray::cli::add_export_command(app, exit_code);
  octoray::cli::add_render_command(app, exit_code);
  octoray::cli::add_devices_command(app, exit_code);
  octoray::cli::add_mls_command(app, exit_code);
  octoray::cli::add_simulate_command(app, exit_code);
  octoray::cli::add_bench_command(app, exit_code);
  octoray::cli::add_localize_command(app, exit_code);
  octoray::cli::add_help_footers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help and friends print their text and succeed; a bad argument is one error line.
    if (error.get_exit_code() == 0) return app.exit(error);
    std::cerr << "octoray: " << error.what() << " (see octoray --help)" << std::endl;
    return octoray::cli::kExitBadInput;
  }
  return exit_code;
}
