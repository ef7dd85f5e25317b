// SPDX-License-Identifier: BSD-3-Clause
#include "cli_checks.hpp"
#include "commands.hpp"

#include <iostream>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace {

/// glibc gives freed memory back to the kernel when a heap's free top grows past a
/// threshold, and the next allocation takes fresh zero pages, one fault each. The reader
/// thread allocates every scan's points and the mapping frees them: its heap was trimmed
/// and refilled scan after scan (perf, indoor log at 0.2 m: the reader's writes into new
/// points 7 % of the process, faults 5 %). Blocks below 4 MiB come from the heaps (a scan
/// of points is 1-3 MiB), and a heap keeps up to 32 MiB free. Larger blocks stay mapped on
/// their own: with blocks below 32 MiB on the heaps and 256 MiB kept free, the peak memory at
/// Ouster 0.2 m grew from 30.8 to 51.6 MiB.
void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 4 << 20);
  mallopt(M_TRIM_THRESHOLD, 32 << 20);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory();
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
