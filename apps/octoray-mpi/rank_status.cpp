// SPDX-License-Identifier: BSD-3-Clause
#include "rank_status.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

namespace octoray::mpi::rank_status {

namespace {

int line_fd = -1;
// Written once in start(), read in the SIGTERM handler, which may only make async-signal-safe calls.
char ended_path[4096] = {};

void mark_ended() {
  const int fd = open(ended_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd >= 0) close(fd);
}

void on_terminate(int signal_number, siginfo_t* info, void*) {
  // mpirun (or orted) ends the survivors of a death with SIGTERM; a SIGTERM from anyone
  // else may be the death itself.
  if (info->si_pid == getppid()) mark_ended();
  ::signal(signal_number, SIG_DFL);
  raise(signal_number);
}

}  // namespace

void start(int rank) {
  const char* folder = std::getenv(kFolderVariable);
  if (folder == nullptr || *folder == '\0') return;
  const std::filesystem::path line_path = std::filesystem::path(folder) / ("rank-" + std::to_string(rank));
  const std::string ended = line_path.string() + ".ended";
  if (ended.size() >= sizeof(ended_path)) return;
  ended.copy(ended_path, ended.size());
  // A folder this rank cannot write (another host's /tmp) only costs the launcher the file name.
  line_fd = open(line_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (line_fd < 0) return;
  struct sigaction action {};
  action.sa_sigaction = on_terminate;
  action.sa_flags = SA_SIGINFO;
  sigemptyset(&action.sa_mask);
  sigaction(SIGTERM, &action, nullptr);
  report("starting (checking the arguments, opening the inputs)");
}

void report(const std::string& doing) {
  if (line_fd < 0) return;
  const std::string line = doing + "\n";
  // Best effort: the launcher only reads it after the job ended.
  if (pwrite(line_fd, line.data(), line.size(), 0) == static_cast<ssize_t>(line.size()))
    (void)ftruncate(line_fd, static_cast<off_t>(line.size()));
}

void report_output(const std::filesystem::path& output) {
  const char* folder = std::getenv(kFolderVariable);
  if (line_fd < 0 || folder == nullptr) return;
  std::ofstream(std::filesystem::path(folder) / "output") << output.string();
}

void end() {
  if (line_fd < 0) return;
  mark_ended();
}

}  // namespace octoray::mpi::rank_status
