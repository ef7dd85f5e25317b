// SPDX-License-Identifier: BSD-3-Clause
#include "job_launcher.hpp"

#include "rank_status.hpp"

#include "io/atomic_file.hpp"

#include <mpi.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace octoray::mpi {

namespace {

namespace fs = std::filesystem;

volatile sig_atomic_t job_pid = 0;
volatile sig_atomic_t forwarded_signal = 0;

// Ctrl-C reaches mpirun by itself (same process group); a signal sent to the launcher
// alone (a batch system's time limit) must reach the job too.
void forward_to_job(int signal_number) {
  forwarded_signal = signal_number;
  if (job_pid > 0) kill(job_pid, signal_number);
}

bool under_mpi_launcher() {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(variable) != nullptr) return true;
  return false;
}

std::string mpirun_program() {
  // The mpirun of the MPI octoray-mpi was built with, when installed where it was found.
  const fs::path configured = OCTORAY_MPIEXEC_PATH;
  std::error_code error;
  return !configured.empty() && fs::exists(configured, error) ? configured.string() : "mpirun";
}

/// A folder of its own for the job's status lines, in TMPDIR.
fs::path make_status_folder() {
  std::string pattern = (fs::temp_directory_path() / "octoray-mpi-job-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr)
    throw std::runtime_error("cannot create a status folder " + pattern + ": " + std::strerror(errno));
  return pattern;
}

std::string first_line(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

int wait_for(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return status;
}

/// The lines for a job that ended on a signal: each rank that neither ended by itself nor
/// was ended by mpirun died.
void report_death(const fs::path& folder, int ranks, int signal_number, const char* who) {
  const std::string signal_text =
      "signal " + std::to_string(signal_number) + " (" + strsignal(signal_number) + ")";
  const bool written = first_line(folder / "rank-0").rfind("ending after writing", 0) == 0;
  const std::string outcome = written ? "; the output was written before" : "; no output written";
  bool named = false;
  for (int rank = 0; rank < ranks; ++rank) {
    const fs::path line = folder / ("rank-" + std::to_string(rank));
    if (!fs::exists(line) || fs::exists(line.string() + ".ended")) continue;
    const std::string doing = first_line(line);
    std::cerr << "octoray: rank " << rank << ": died of " << signal_text
              << (doing.empty() ? "" : " while " + doing) << outcome << std::endl;
    named = true;
  }
  if (!named) std::cerr << "octoray: " << who << " died of " << signal_text << outcome << std::endl;
}

}  // namespace

std::optional<LaunchRequest> launch_request(int argc, char** argv) {
  LaunchRequest request;
  bool asked = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&](const std::string& option) -> std::optional<std::string> {
      if (arg.rfind(option + "=", 0) == 0) return arg.substr(option.size() + 1);
      if (arg != option) return std::nullopt;
      if (++i == argc) throw std::invalid_argument(option + ": a value is missing");
      return std::string(argv[i]);
    };
    if (const auto ranks = value("--ranks")) {
      char* end = nullptr;
      const long count = std::strtol(ranks->c_str(), &end, 10);
      if (ranks->empty() || *end != '\0' || count < 1 || count > 1 << 20)
        throw std::invalid_argument("--ranks: '" + *ranks + "' is not a number of ranks (1 or more)");
      request.ranks = static_cast<int>(count);
      asked = true;
    } else if (const auto mpirun_arg = value("--mpirun-arg")) {
      request.mpirun_args.push_back(*mpirun_arg);
      asked = true;
    } else {
      request.rank_args.push_back(arg);
    }
  }
  if (!asked) return std::nullopt;
  if (request.ranks == 0) throw std::invalid_argument("--mpirun-arg: only with --ranks N");
  if (under_mpi_launcher())
    throw std::invalid_argument("--ranks: already running under mpirun or srun; give one or the other");
  return request;
}

int launch_ranks(const LaunchRequest& request) {
  const fs::path folder = make_status_folder();
  setenv(rank_status::kFolderVariable, folder.c_str(), 1);
  std::vector<std::string> command{mpirun_program()};
#ifdef OPEN_MPI
  // Open MPI passes the environment to ranks on this host only; -x to the others too.
  command.insert(command.end(), {"-x", rank_status::kFolderVariable});
#endif
  command.insert(command.end(), request.mpirun_args.begin(), request.mpirun_args.end());
  command.insert(command.end(), {"-n", std::to_string(request.ranks), fs::read_symlink("/proc/self/exe").string()});
  command.insert(command.end(), request.rank_args.begin(), request.rank_args.end());
  std::vector<char*> argv;
  for (std::string& arg : command) argv.push_back(arg.data());
  argv.push_back(nullptr);

  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) ::signal(signal_number, forward_to_job);
  const pid_t pid = fork();
  if (pid == 0) {
    for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) ::signal(signal_number, SIG_DFL);
    execvp(argv[0], argv.data());
    std::cerr << "octoray: cannot run " << argv[0] << ": " << std::strerror(errno) << std::endl;
    _exit(2);
  }
  if (pid < 0) {
    fs::remove_all(folder);
    throw std::runtime_error(std::string("cannot start mpirun: ") + std::strerror(errno));
  }
  job_pid = pid;
  const int status = wait_for(pid);
  job_pid = 0;

  int exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 2;
  const int signal_number = WIFSIGNALED(status) ? WTERMSIG(status) : exit_code > 128 ? exit_code - 128 : 0;
  if (forwarded_signal != 0) {
    exit_code = 128 + forwarded_signal;  // asked to stop: not a death
  } else if (signal_number != 0) {
    report_death(folder, request.ranks, signal_number, WIFSIGNALED(status) ? "mpirun" : "a rank");
    exit_code = 2;
  }
  if (exit_code != 0) {
    const std::string output = first_line(folder / "output");
    if (!output.empty()) detail::remove_stale_temporaries(output);
  }
  std::error_code ignored;
  fs::remove_all(folder, ignored);
  return exit_code;
}

}  // namespace octoray::mpi
