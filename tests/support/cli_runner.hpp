// SPDX-License-Identifier: BSD-3-Clause
// Runs the built `octoray` binary (and graph2tree) as a user would, in a scratch folder.
#pragma once

#include <filesystem>
#include <sys/types.h>
#include <string>
#include <vector>

namespace octoray::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `program` with `args` (no shell interpretation of the arguments).
CommandResult run_program(const std::string& program, const std::vector<std::string>& args);

/// The octoray CLI of this build.
CommandResult run_octoray(const std::vector<std::string>& args);
/// Path of the octoray CLI of this build (for tests that start it themselves).
std::string octoray_cli_path();

/// Starts the CLI without waiting for it; its stdout is discarded, its stderr goes to
/// `err_path`.
pid_t spawn_octoray(const std::vector<std::string>& args, const std::string& err_path = "/dev/null");
/// spawn_octoray for any program (a path, not searched in PATH).
pid_t spawn_program(const std::string& program, const std::vector<std::string>& args,
                    const std::string& err_path = "/dev/null");
/// Waits up to `seconds` for `pid` to end: its exit code (128 + N when killed by signal N),
/// or -1 when it was still running (it is then killed with SIGKILL and reaped).
int wait_exit_within(pid_t pid, double seconds);

/// Path of Debian's graph2tree, or empty when it was not found at configure time.
std::string graph2tree_path();

/// A fresh folder under the system temp folder, removed with everything in it.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// Number of lines in `text` (a last line without '\n' counts).
int line_count(const std::string& text);

}  // namespace octoray::test
