// SPDX-License-Identifier: BSD-3-Clause
// Long runs through the CLI: checkpoints survive kill -9, --resume reproduces the
// uninterrupted map byte for byte, Ctrl-C writes the map so far, a checkpoint resumes only
// its own parameters; --origin-shift maps coordinates beyond the key range.
#include "support/cli_runner.hpp"
#include "support/octomap_oracle.hpp"

#include <octoray/io.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <sys/wait.h>
#include <thread>

namespace octoray::test {
namespace {

/// 12 scans: the Ouster log four times, long enough to be killed after its 4th scan.
std::vector<std::string> long_run_args(const std::string& output) {
  const std::string graph = test_data_dir() + "/ouster-os1-128/scans.graph";
  return {"map", graph, graph, graph, graph, "-o", output, "--resolution", "0.2", "--max-range", "30",
          "--backend", "tbb"};
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

/// Scans the checkpoint sidecar says are done (0 while there is none).
int checkpoint_scans(const std::string& sidecar) {
  std::ifstream in(sidecar);
  std::string first, key;
  int scans = 0;
  std::getline(in, first);
  in >> key >> scans;
  return key == "scans_done" ? scans : 0;
}

/// Waits until the run has checkpointed at least `scans`; false when it ended first.
bool wait_for_checkpoint(pid_t pid, const std::string& sidecar, int scans) {
  for (int polls = 0; polls < 60000; ++polls) {
    if (checkpoint_scans(sidecar) >= scans) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

int wait_exit_code(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(CliLongRunTest, KillNineKeepsTheLastCheckpointAndResumeGivesTheSameBytes) {
  ScratchDir dir;
  ASSERT_EQ(run_octoray(long_run_args(dir / "whole.ot")).exit_code, 0);
  const std::string output = dir / "killed.ot";
  const auto args = with(long_run_args(output), {"--checkpoint-every", "2"});
  const pid_t pid = spawn_octoray(args);
  ASSERT_TRUE(wait_for_checkpoint(pid, output + ".checkpoint", 4)) << "the run ended before it could be killed";
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_exit_code(pid), 128 + SIGKILL);

  // The sidecar names a complete tree, whatever the kill interrupted.
  const int scans = checkpoint_scans(output + ".checkpoint");
  EXPECT_GE(scans, 4);
  const std::string slot_a = output + ".checkpoint-a.ot", slot_b = output + ".checkpoint-b.ot";
  ASSERT_TRUE(std::filesystem::exists(slot_a) || std::filesystem::exists(slot_b));
  for (const std::string& tree : {slot_a, slot_b})
    if (std::filesystem::exists(tree)) EXPECT_NO_THROW(read_tree(tree, to_log_odds(MapConfig{}))) << tree;
  EXPECT_FALSE(std::filesystem::exists(output));

  const CommandResult resumed = run_octoray(with(args, {"--resume"}));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("resuming after " + std::to_string(scans) + " scans"), std::string::npos);
  EXPECT_EQ(read_file_bytes(output), read_file_bytes(dir / "whole.ot"));
  // A finished run leaves no checkpoint behind, nor the temporary of an interrupted write.
  EXPECT_FALSE(std::filesystem::exists(output + ".checkpoint"));
  EXPECT_FALSE(std::filesystem::exists(slot_a));
  EXPECT_FALSE(std::filesystem::exists(slot_b));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_NE(entry.path().filename().string().rfind(".killed.ot", 0), 0u) << entry.path();
}

/// The file an interrupted run wrote its map so far to: OUT's stem + ".partial-N" + OUT's
/// extension; empty when there is none.
std::filesystem::path partial_map(const ScratchDir& dir, const std::string& stem) {
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    if (entry.path().filename().string().rfind(stem + ".partial-", 0) == 0) return entry.path();
  return {};
}

TEST(CliLongRunTest, SigintWritesTheMapSoFarBesideTheOutputAndResumeFinishesIt) {
  ScratchDir dir;
  ASSERT_EQ(run_octoray(long_run_args(dir / "whole.bt")).exit_code, 0);
  const std::string output = dir / "stopped.bt";
  const auto args = with(long_run_args(output), {"--checkpoint-every", "1"});
  const pid_t pid = spawn_octoray(args);
  ASSERT_TRUE(wait_for_checkpoint(pid, output + ".checkpoint", 1)) << "the run ended before it could be stopped";
  kill(pid, SIGINT);
  EXPECT_EQ(wait_exit_code(pid), 128 + SIGINT);
  // The map so far is beside the output, which an interrupted run never writes.
  EXPECT_FALSE(std::filesystem::exists(output));
  const std::filesystem::path partial = partial_map(dir, "stopped");
  ASSERT_FALSE(partial.empty());
  EXPECT_NO_THROW(read_tree(partial, to_log_odds(MapConfig{})));

  ASSERT_EQ(run_octoray(with(args, {"--resume"})).exit_code, 0);
  EXPECT_EQ(read_file_bytes(output), read_file_bytes(dir / "whole.bt"));
}

TEST(CliLongRunTest, ResumeRefusesOtherParametersAndAMissingCheckpoint) {
  ScratchDir dir;
  const std::string graph = test_data_dir() + "/ouster-os1-128/scans.graph";
  const std::string output = dir / "map.ot";
  // SIGTERM stops a run as Ctrl-C does, leaving its checkpoint.
  const pid_t pid = spawn_octoray(with(long_run_args(output), {"--checkpoint-every", "1"}));
  ASSERT_TRUE(wait_for_checkpoint(pid, output + ".checkpoint", 1));
  kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit_code(pid), 128 + SIGTERM);

  auto other = long_run_args(output);
  other[8] = "0.25";  // --resolution
  const CommandResult refused = run_octoray(with(other, {"--resume"}));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(line_count(refused.err), 1) << refused.err;
  EXPECT_NE(refused.err.find("map.ot.checkpoint: made with 'resolution_m 0.20000000000000001' where this run has "
                             "'resolution_m 0.25': refusing to resume"),
            std::string::npos)
      << refused.err;

  const CommandResult none = run_octoray({"map", graph, "-o", dir / "other.ot", "--resume"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("other.ot.checkpoint: no checkpoint to resume from"), std::string::npos) << none.err;
}

TEST(CliLongRunTest, OriginShiftMapsCoordinatesBeyondTheKeyRange) {
  ScratchDir dir;
  std::ofstream(dir / "utm.xyz") << "500001 5000002 100\n500003 5000001 101\n";
  const std::vector<std::string> args{"map", dir / "utm.xyz", "--origin", "500000", "5000000", "100"};
  const CommandResult dropped = run_octoray(with(args, {"-o", dir / "dropped.bt"}));
  EXPECT_EQ(dropped.exit_code, 0);
  EXPECT_EQ(line_count(dropped.err), 1) << dropped.err;  // once for the scan, not per ray
  EXPECT_NE(dropped.err.find("utm.xyz: scan 0: 2 of 2 rays dropped"), std::string::npos) << dropped.err;

  const CommandResult shifted =
      run_octoray(with(args, {"--origin-shift", "500000", "5000000", "0", "-o", dir / "shifted.bt"}));
  EXPECT_EQ(shifted.exit_code, 0) << shifted.err;
  EXPECT_EQ(shifted.err, "");
  const Octree tree = read_tree(dir / "shifted.bt", to_log_odds(MapConfig{}));
  // The endpoints, in shifted coordinates, are occupied.
  for (const Eigen::Vector3d p : {Eigen::Vector3d(1.05, 2.05, 100.05), Eigen::Vector3d(3.05, 1.05, 101.05)}) {
    const auto hit = tree.search(p);
    ASSERT_TRUE(hit) << p.transpose();
    EXPECT_TRUE(tree.is_occupied(hit->log_odds)) << p.transpose();
  }
}

}  // namespace
}  // namespace octoray::test
