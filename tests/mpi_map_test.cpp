// SPDX-License-Identifier: BSD-3-Clause
// octoray-mpi on 1 to 4 ranks (more ranks than cores: --oversubscribe) writes the bytes
// `octoray map` writes, .ot and .bt, at shard depths where the map spans few shards and
// where free space collapses into leaves above the shard depth; a corrupt scan on one rank ends every
// rank with one message naming the rank and the file, exit 2 and no output; a killed rank
// ends the job (mpirun's doing, naming the rank) without output, and through octoray-mpi's
// launcher (--ranks) with exit 2 and a line naming the rank and the file; a checkpointed job
// resumes to the same bytes.
#include "support/cli_expect.hpp"
#include "support/octomap_oracle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace octoray::test {
namespace {

std::string ouster_scans() { return test_data_dir() + "/ouster-os1-128/scans.graph"; }

/// The launcher's arguments before `args`: --ranks with the mpirun options run_mpi gives.
std::vector<std::string> launcher_args(int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> command{"--ranks", std::to_string(ranks), "--mpirun-arg", "--oversubscribe",
                                   "--mpirun-arg=--allow-run-as-root"};
  command.insert(command.end(), args.begin(), args.end());
  return command;
}

/// Sets TMPDIR (where the launcher keeps its job's status folder) for the programs this test starts.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(const std::string& path) { setenv("TMPDIR", path.c_str(), 1); }
  ~TemporaryFolder() { unsetenv("TMPDIR"); }
};

CommandResult run_mpi(int ranks, const std::vector<std::string>& args) {
  // --allow-run-as-root: CI runs as root; Open MPI refuses root without it.
  std::vector<std::string> command{"--oversubscribe", "--allow-run-as-root", "-n", std::to_string(ranks),
                                   OCTORAY_MPI_PATH};
  command.insert(command.end(), args.begin(), args.end());
  return run_program(OCTORAY_MPIEXEC_PATH, command);
}

class MpiMapTest : public ::testing::TestWithParam<int> {};

/// The number a summary row of octoray-mpi shows, or -1 without that row.
long long summary_number(const std::string& out, const std::string& row) {
  std::smatch match;
  if (!std::regex_search(out, match, std::regex("\n  " + row + " +([0-9]+)\n"))) return -1;
  return std::stoll(match[1]);
}

/// `octoray map` and octoray-mpi with `ranks` on the same inputs, .ot and .bt, with each of
/// `rank_option_sets` (octoray-mpi's own options). Returns the exchange batches of each set's
/// .ot run.
std::vector<long long> expect_same_files(const ScratchDir& dir, int ranks, const std::vector<std::string>& inputs,
                                         const std::vector<std::string>& options,
                                         const std::vector<std::vector<std::string>>& rank_option_sets) {
  std::vector<long long> batches;
  for (const std::string extension : {".ot", ".bt"}) {
    std::vector<std::string> map_args{"map"};
    map_args.insert(map_args.end(), inputs.begin(), inputs.end());
    map_args.insert(map_args.end(), {"-o", dir / ("single" + extension)});
    map_args.insert(map_args.end(), options.begin(), options.end());
    const CommandResult single = run_octoray(map_args);
    EXPECT_EQ(single.exit_code, 0) << single.err;
    const std::string expected = read_file_bytes(dir / ("single" + extension));
    for (std::size_t set = 0; set < rank_option_sets.size(); ++set) {
      const std::string output = dir / ("ranks" + std::to_string(set) + extension);
      std::vector<std::string> args = inputs;
      args.insert(args.end(), {"-o", output});
      args.insert(args.end(), rank_option_sets[set].begin(), rank_option_sets[set].end());
      args.insert(args.end(), options.begin(), options.end());
      const CommandResult distributed = run_mpi(ranks, args);
      EXPECT_EQ(distributed.exit_code, 0) << distributed.err;
      EXPECT_EQ(summary_number(distributed.out, "ranks"), ranks) << distributed.out;
      if (extension == ".ot") batches.push_back(summary_number(distributed.out, "exchange batches"));
      EXPECT_TRUE(read_file_bytes(output) == expected)
          << extension << " with octoray-mpi option set " << set << " on " << ranks << " ranks differs";
    }
  }
  return batches;
}

// At depth 15 the Ouster map at 0.4 m has pruned leaves above the shard depth (at depths 13
// and 14), rebuilt from the shards' nodes by TopTree; with 0.05 MiB of exchange buffers the
// round's updates (0.19 M a scan) go in about a hundred key ranges.
TEST_P(MpiMapTest, OusterScansGiveTheSingleProcessBytes) {
  ScratchDir dir;
  const std::vector<long long> batches = expect_same_files(
      dir, GetParam(), {ouster_scans()}, {"--resolution", "0.4", "--max-range", "30", "--threads", "1"},
      {{"--shard-depth", "15", "--exchange-buffer-mib", "0.05"}});
  EXPECT_GE(batches.at(0), 50);
}

// A simulated log of 5 scans: rounds of several scans a rank, the last one short; at depth 8
// the map spans a few shards (the 8 around the first sensor pose are 51 m cubes), at depth 15
// it has pruned leaves above the shard depth (at depth 14).
TEST_P(MpiMapTest, SimulatedLogGivesTheSingleProcessBytes) {
  ScratchDir dir;
  ASSERT_EQ(run_octoray({"map", ouster_scans(), "-o", dir / "world.bt", "--resolution", "0.4", "--max-range", "30"})
                .exit_code,
            0);
  const CommandResult simulated = run_octoray({"simulate", "--world", dir / "world.bt", "-o", dir / "log.graph",
                                               "--scans", "5", "--beams", "16", "--azimuths", "360", "--max-range",
                                               "30", "--seed", "3"});
  ASSERT_EQ(simulated.exit_code, 0) << simulated.err;
  const std::vector<long long> batches = expect_same_files(
      dir, GetParam(), {dir / "log.graph"}, {"--resolution", "0.2", "--threads", "1"},
      {{"--shard-depth", "8"}, {"--shard-depth", "15"}});
  // The default buffers hold a round of this small map: one batch a round.
  const long long rounds = (5 + GetParam() - 1) / GetParam();
  EXPECT_EQ(batches, (std::vector<long long>{rounds, rounds}));
}

INSTANTIATE_TEST_SUITE_P(Ranks, MpiMapTest, ::testing::Values(1, 2, 3, 4),
                         [](const ::testing::TestParamInfo<int>& info) { return std::to_string(info.param); });

// The Ouster log's 3 scans and then a corrupt .xyz: scan 3, rank 1's on 2 ranks.
TEST(MpiMapErrors, CorruptScanOnOneRankEndsEveryRank) {
  ScratchDir dir;
  write_text(dir / "bad.xyz", "1 2 3\n4 5 6\n7 8 x\n");
  const CommandResult result =
      run_mpi(2, {ouster_scans(), dir / "bad.xyz", "-o", dir / "out.bt", "--resolution", "0.4", "--threads", "1"});
  EXPECT_EQ(result.exit_code, 2) << result.err;
  // mpirun adds its own lines about the non-zero exit; octoray's is one line.
  const std::string expected = "octoray: rank 1: " + (dir / "bad.xyz") + ":3: bad number 'x'\n";
  EXPECT_EQ(result.err.rfind(expected, 0), 0u) << result.err;
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"bad.xyz"}));
}

// Through the launcher the job's own failure keeps its exit status and its line, and the
// launcher leaves no status folder.
TEST(MpiMapErrors, LauncherKeepsTheJobsOwnFailure) {
  ScratchDir dir;
  const TemporaryFolder temporary(dir.path());
  write_text(dir / "bad.xyz", "1 2 3\n4 5 6\n7 8 x\n");
  const CommandResult result = run_program(
      OCTORAY_MPI_PATH,
      launcher_args(2, {ouster_scans(), dir / "bad.xyz", "-o", dir / "out.bt", "--resolution", "0.4", "--threads", "1"}));
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_EQ(result.err.rfind("octoray: rank 1: " + (dir / "bad.xyz") + ":3: bad number 'x'\n", 0), 0u) << result.err;
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"bad.xyz"}));
}

TEST(MpiMapLauncher, WritesTheSingleProcessBytes) {
  ScratchDir dir;
  const TemporaryFolder temporary(dir.path());
  const std::vector<std::string> options{"--resolution", "0.4", "--max-range", "30", "--threads", "1"};
  std::vector<std::string> args{ouster_scans(), "-o", dir / "ranks.ot"};
  args.insert(args.end(), options.begin(), options.end());
  const CommandResult launched = run_program(OCTORAY_MPI_PATH, launcher_args(2, args));
  ASSERT_EQ(launched.exit_code, 0) << launched.err;
  EXPECT_EQ(summary_number(launched.out, "ranks"), 2) << launched.out;
  std::vector<std::string> map_args{"map", ouster_scans(), "-o", dir / "single.ot"};
  map_args.insert(map_args.end(), options.begin(), options.end());
  ASSERT_EQ(run_octoray(map_args).exit_code, 0);
  EXPECT_TRUE(read_file_bytes(dir / "ranks.ot") == read_file_bytes(dir / "single.ot"));
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"ranks.ot", "single.ot"}));
}

TEST(MpiMapErrors, LauncherRefusesBadRanks) {
  for (const std::string ranks : {"0", "two", "-1"}) {
    const CommandResult result = run_program(OCTORAY_MPI_PATH, {"--ranks", ranks, ouster_scans(), "-o", "x.bt"});
    EXPECT_EQ(result.exit_code, 2);
    EXPECT_EQ(result.err, "octoray: --ranks: '" + ranks + "' is not a number of ranks (1 or more)\n");
  }
  const CommandResult nested = run_mpi(1, {"--ranks", "2", ouster_scans(), "-o", "x.bt"});
  EXPECT_EQ(nested.exit_code, 2);
  EXPECT_EQ(nested.err.rfind("octoray: --ranks: already running under mpirun or srun", 0), 0u) << nested.err;
}

/// The processes whose parent is `parent` (mpirun's ranks on this machine), lowest pid first.
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> children;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    // pid (comm) state ppid ...: comm may hold spaces, so read after the last ')'.
    std::istringstream rest(line.substr(line.rfind(')') + 1));
    std::string state;
    pid_t ppid = 0;
    if (rest >> state >> ppid && ppid == parent) children.push_back(std::stoi(entry.path().filename().string()));
  }
  std::sort(children.begin(), children.end());
  return children;
}

/// The MPI_COMM_WORLD rank Open MPI gave process `pid` (its OMPI_COMM_WORLD_RANK), or -1.
int world_rank_of(pid_t pid) {
  std::ifstream environ("/proc/" + std::to_string(pid) + "/environ");
  const std::string name = "OMPI_COMM_WORLD_RANK=";
  for (std::string variable; std::getline(environ, variable, '\0');)
    if (variable.rfind(name, 0) == 0) return std::stoi(variable.substr(name.size()));
  return -1;
}

// Open MPI 4.1 has no way for the other ranks to go on after a rank dies (no ULFM; with
// MPI_ERRORS_RETURN and orte_enable_recovery the survivors wait forever in the collective
// call): mpirun ends them, names the dead rank and exits with 128 + its signal, not 2
// (docs/distributed.md, "Failures"). The log is the Ouster scans 10 times at 0.05 m, far
// longer than the second the kill waits.
TEST(MpiMapErrors, KilledRankEndsTheJobWithoutOutput) {
  ScratchDir dir;
  std::vector<std::string> args{"--oversubscribe", "--allow-run-as-root", "-n", "2", OCTORAY_MPI_PATH};
  for (int i = 0; i < 10; ++i) args.push_back(ouster_scans());
  args.insert(args.end(), {"-o", dir / "out.bt", "--resolution", "0.05", "--max-range", "30", "--threads", "1"});
  const std::string err_path = dir / "mpirun.err";
  const pid_t mpirun = spawn_program(OCTORAY_MPIEXEC_PATH, args, err_path);
  std::vector<pid_t> ranks;
  for (int tries = 0; tries < 2000 && ranks.size() < 2; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ranks = children_of(mpirun);
  }
  ASSERT_EQ(ranks.size(), 2u);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const int killed_rank = world_rank_of(ranks[1]);
  ASSERT_GE(killed_rank, 0);
  kill(ranks[1], SIGKILL);
  const int exit_code = wait_exit_within(mpirun, 60);
  const std::string err = read_file_bytes(err_path);
  EXPECT_EQ(exit_code, 128 + SIGKILL) << err;
  const std::regex names_the_rank("(mpirun|mpiexec) noticed that process rank " + std::to_string(killed_rank) +
                                  " with PID [0-9]+ on node .* exited on signal 9");
  EXPECT_TRUE(std::regex_search(err, names_the_rank))
      << err;
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"mpirun.err"}));
}

// The same kill through the launcher: exit 2, a line naming the dead rank and the scan it
// was on, no output, no temporary and no status folder left.
TEST(MpiMapErrors, KilledRankThroughTheLauncherNamesTheRankAndTheFile) {
  ScratchDir dir;
  const TemporaryFolder temporary(dir.path());
  std::vector<std::string> inputs;
  for (int i = 0; i < 10; ++i) inputs.push_back(ouster_scans());
  inputs.insert(inputs.end(), {"-o", dir / "out.bt", "--resolution", "0.05", "--max-range", "30", "--threads", "1"});
  const std::string err_path = dir / "launcher.err";
  const pid_t launcher = spawn_program(OCTORAY_MPI_PATH, launcher_args(2, inputs), err_path);
  std::vector<pid_t> ranks;
  int killed_rank = -1;  // read once the rank runs octoray-mpi (before, it has mpirun's environment)
  for (int tries = 0; tries < 2000 && killed_rank < 0; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const std::vector<pid_t> mpirun = children_of(launcher);
    if (mpirun.size() == 1) ranks = children_of(mpirun[0]);
    if (ranks.size() == 2) killed_rank = world_rank_of(ranks[1]);
  }
  ASSERT_GE(killed_rank, 0);
  // Killed once it traces a scan (before, its line says it starts).
  const auto line_of_killed_rank = [&] {
    for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
      if (entry.path().filename().string().rfind("octoray-mpi-job-", 0) == 0)
        if (std::ifstream line(entry.path() / ("rank-" + std::to_string(killed_rank))); line)
          return std::string(std::istreambuf_iterator<char>(line), std::istreambuf_iterator<char>());
    return std::string();
  };
  for (int tries = 0; tries < 2000 && line_of_killed_rank().rfind("tracing ", 0) != 0; ++tries)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  kill(ranks[1], SIGKILL);
  const int exit_code = wait_exit_within(launcher, 60);
  const std::string err = read_file_bytes(err_path);
  EXPECT_EQ(exit_code, 2) << err;
  // Its last line; mpirun's own lines come before it.
  const std::regex names_rank_and_file(
      "\noctoray: rank " + std::to_string(killed_rank) +
      ": died of signal 9 \\(Killed\\) while (reading|tracing|exchanging the updates of) " + ouster_scans() +
      " scan [0-9]+[^\n]*; no output written\n$");
  EXPECT_TRUE(std::regex_search(err, names_rank_and_file)) << err;
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"launcher.err"}));
}

// --checkpoint-every 2 on 2 ranks: a simulated log of 5 scans, then an .xyz that is corrupt
// (scan 5, rank 1's). The job fails in its third round with checkpoints after 2 and 4 scans;
// with the .xyz mended (same size, so the same parameters), --resume goes on from the last
// one and writes the bytes `octoray map` writes for the mended inputs, then removes them.
TEST(MpiMapCheckpoints, ResumedJobWritesTheSingleProcessBytes) {
  ScratchDir dir;
  ASSERT_EQ(run_octoray({"map", ouster_scans(), "-o", dir / "world.bt", "--resolution", "0.4", "--max-range", "30"})
                .exit_code,
            0);
  ASSERT_EQ(run_octoray({"simulate", "--world", dir / "world.bt", "-o", dir / "log.graph", "--scans", "5", "--beams",
                         "16", "--azimuths", "360", "--max-range", "30", "--seed", "3"})
                .exit_code,
            0);
  std::filesystem::remove(dir / "world.bt");
  write_text(dir / "tail.xyz", "1 2 3\n4 5 6\n7 8 x\n");
  const std::vector<std::string> args{dir / "log.graph", dir / "tail.xyz", "-o",      dir / "m.ot",
                                      "--resolution",    "0.2",            "--threads", "1",
                                      "--checkpoint-every", "2"};
  const CommandResult failed = run_mpi(2, args);
  ASSERT_EQ(failed.exit_code, 2) << failed.err;
  std::set<std::string> checkpointed{"log.graph", "tail.xyz", "m.ot.mpi-shards"};
  for (const std::string rank : {"0", "1"}) {
    for (const std::string set : {"even", "odd"}) {
      const std::string sidecar = "m.ot.rank-" + rank + "." + set + ".checkpoint";
      checkpointed.insert({sidecar, sidecar + "-a.ot"});
    }
  }
  EXPECT_EQ(files_in(dir.path()), checkpointed);

  write_text(dir / "tail.xyz", "1 2 3\n4 5 6\n7 8 9\n");
  std::vector<std::string> resume_args = args;
  resume_args.push_back("--resume");
  const CommandResult resumed = run_mpi(2, resume_args);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("resuming after 4 scans\n"), std::string::npos) << resumed.out;
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"log.graph", "tail.xyz", "m.ot"}));
  ASSERT_EQ(run_octoray({"map", dir / "log.graph", dir / "tail.xyz", "-o", dir / "single.ot", "--resolution", "0.2",
                         "--threads", "1"})
                .exit_code,
            0);
  EXPECT_TRUE(read_file_bytes(dir / "m.ot") == read_file_bytes(dir / "single.ot"));
}

TEST(MpiMapErrors, MlsIsRefused) {
  ScratchDir dir;
  const CommandResult mls = run_mpi(2, {ouster_scans(), "-o", dir / "out.bt", "--mls", dir / "out.mls"});
  EXPECT_EQ(mls.exit_code, 2);
  EXPECT_EQ(mls.err.rfind("octoray: rank 0: --mls: not distributed", 0), 0u) << mls.err;
  for (const char* option : {"--elevation", "--extended"}) {
    const CommandResult surface = run_mpi(2, {ouster_scans(), "-o", dir / "out.bt", option, dir / "out.png"});
    EXPECT_EQ(surface.exit_code, 2);
    EXPECT_EQ(surface.err.rfind("octoray: rank 0: " + std::string(option) + ": not distributed", 0), 0u) << surface.err;
  }
  EXPECT_TRUE(files_in(dir.path()).empty());
}

}  // namespace
}  // namespace octoray::test
