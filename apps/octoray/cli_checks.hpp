// SPDX-License-Identifier: BSD-3-Clause
// The checks every subcommand makes before it reads a scan or a map, in one place: numbers
// of options (finite, in range, one short line), the library's validate() named by option,
// inputs (regular files), outputs (extension, folder, never one of the inputs), and the
// help text common to all commands (exit codes, input rules).
#pragma once

#include <octoray/config.hpp>

#include <CLI/CLI.hpp>

#include <filesystem>
#include <initializer_list>
#include <map>
#include <string>
#include <vector>

namespace octoray::cli {

/// CLI11 checks with short messages ("--threads: must be at least 0 (got -1)"), also
/// refusing NaN, Inf and numbers out of double's range for options of any number type.
CLI::Validator finite_number();
CLI::Validator at_least(double minimum);
CLI::Validator positive_number();

/// Which option sets each field of a library config, to name in an error.
using OptionNames = std::map<std::string, std::string>;

/// Runs `check` (a validate() call); an InvalidConfig becomes std::invalid_argument
/// "OPTION: <reason>", naming the option that sets the field.
template <class Check>
void validate_as_options(const OptionNames& options, Check&& check) {
  try {
    check();
  } catch (const InvalidConfig& error) {
    const auto option = options.find(error.field());
    throw std::invalid_argument((option == options.end() ? error.field() : option->second) + ": " + error.what());
  }
}

/// Checks that an output can be written at the end, before any work: its extension is one
/// of `extensions`, it is not a folder, its folder (through a symlink: the target's) is
/// writable, and it is none of `inputs` (the same file by device and inode, also through
/// links). Removes the temporaries of earlier killed writes to it. Throws IoError.
void check_output(const std::filesystem::path& output, std::initializer_list<const char*> extensions,
                  const std::vector<std::filesystem::path>& inputs);

/// Exit codes and input rules, printed under every --help.
const std::string& help_footer();
/// Adds help_footer() below the footer of `app` and of every subcommand below it.
void add_help_footers(CLI::App& app);

}  // namespace octoray::cli
