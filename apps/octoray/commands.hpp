// SPDX-License-Identifier: BSD-3-Clause
// Each subcommand lives in its own file and registers itself on the CLI here.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace octoray::cli {

/// Exit codes of every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitDiffers = 1;   ///< compare: the trees differ; bench: a map differs from OctoMap's
inline constexpr int kExitBadInput = 2;  ///< bad input, bad arguments or a failed write
inline constexpr int kExitDiverged = 3;  ///< localize: the map does not explain the scans

/// Adds `map` to `app`; the callback runs the command and sets `exit_code`.
void add_map_command(CLI::App& app, int& exit_code);
void add_info_command(CLI::App& app, int& exit_code);
void add_compare_command(CLI::App& app, int& exit_code);
void add_devices_command(CLI::App& app, int& exit_code);

/// Adds `--device N` to a command that maps (sets MapperOptions::device_index).
void add_device_option(CLI::App& command, int& device_index);
/// What `--backend` and `--backends` take: "auto" and every backend of the build.
std::vector<std::string> backend_choices();
void add_simulate_command(CLI::App& app, int& exit_code);
void add_bench_command(CLI::App& app, int& exit_code);
void add_localize_command(CLI::App& app, int& exit_code);

/// Runs one subcommand's body and returns its exit code. This is the one place an
/// error is reported: any exception becomes the line "octoray: <what>" on stderr and
/// kExitBadInput.
int run_command(const std::function<int()>& body);
/// Add `query`, `export` and `render`: an .ot/.bt map at one depth.
void add_query_command(CLI::App& app, int& exit_code);
void add_export_command(CLI::App& app, int& exit_code);
void add_render_command(CLI::App& app, int& exit_code);
/// Adds `mls` with its subcommands query, render, export and from-octree.
void add_mls_command(CLI::App& app, int& exit_code);

}  // namespace octoray::cli
