// SPDX-License-Identifier: BSD-3-Clause
// Files through the CLI: no command writes over one of its inputs, every input is checked
// before the first scan, FIFOs and devices are refused at once, a checkpoint that was
// edited is refused and nothing it names is deleted, an interrupted run keeps the output,
// temporaries of killed runs are cleaned up, symlinked outputs are written through.
#include "support/cli_expect.hpp"
#include "support/octomap_oracle.hpp"

#include <octoray/io.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace octoray::test {
namespace {

std::string ouster_graph() { return test_data_dir() + "/ouster-os1-128/scans.graph"; }

/// `map` and the Ouster log `times` over: a run as long as a test needs it to be.
std::vector<std::string> map_ouster_log(int times) {
  std::vector<std::string> args{"map"};
  for (int i = 0; i < times; ++i) args.push_back(ouster_graph());
  return args;
}

/// A small .bt and .mls in `dir` to feed the mls subcommands.
void make_maps(const ScratchDir& dir) {
  ASSERT_EQ(run_octoray({"map", kSphericalScan, "-o", dir / "g.bt", "--resolution", "0.5", "--mls", dir / "v.mls"})
                .exit_code,
            0);
}

// Row 2: render / export / from-octree wrote over their input; render -o out.ply wrote a PNG.
TEST(CliFiles, NoCommandWritesOverItsInputAndExtensionsAreChecked) {
  ScratchDir dir;
  make_maps(dir);
  const std::string mls = read_file_bytes(dir / "v.mls"), bt = read_file_bytes(dir / "g.bt");
  expect_refused(run_octoray({"mls", "render", dir / "v.mls", "-o", dir / "v.mls"}), 2,
                 "octoray: " + (dir / "v.mls") + ": unknown output extension '.mls' (use .png)");
  expect_refused(run_octoray({"mls", "export", dir / "v.mls", "-o", dir / "v.mls"}), 2,
                 "octoray: " + (dir / "v.mls") + ": unknown output extension '.mls' (use .ply)");
  expect_refused(run_octoray({"mls", "from-octree", dir / "g.bt", "-o", dir / "g.bt"}), 2,
                 "octoray: " + (dir / "g.bt") + ": unknown output extension '.bt' (use .mls)");
  expect_refused(run_octoray({"mls", "render", dir / "v.mls", "-o", dir / "out.ply"}), 2,
                 "octoray: " + (dir / "out.ply") + ": unknown output extension '.ply' (use .png)");
  // The same file under an allowed name, through a link: refused by device and inode.
  std::filesystem::create_symlink("v.mls", dir / "v.png");
  expect_refused(run_octoray({"mls", "render", dir / "v.mls", "-o", dir / "v.png"}), 2,
                 "octoray: " + (dir / "v.png") + ": is also an input");
  std::filesystem::create_symlink(kSphericalScan, dir / "scan.bt");
  expect_refused(run_octoray({"map", kSphericalScan, "-o", dir / "scan.bt"}), 2,
                 "octoray: " + (dir / "scan.bt") + ": is also an input");
  EXPECT_EQ(read_file_bytes(dir / "v.mls"), mls);
  EXPECT_EQ(read_file_bytes(dir / "g.bt"), bt);
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"g.bt", "v.mls", "v.png", "scan.bt"}));
}

/// Starts a checkpointed map of the Ouster log ten times over (30 scans, 0.2 s; the log
/// alone, 30 ms, could end before the signal came) and stops it with SIGTERM after its first
/// checkpoint; leaves only the checkpoint (sidecar and tree) in `dir`. Returns the arguments.
std::vector<std::string> checkpointed_run(const ScratchDir& dir) {
  std::vector<std::string> args = map_ouster_log(10);
  args.insert(args.end(), {"-o", dir / "m.ot", "--resolution", "0.4", "--max-range", "20", "--checkpoint-every", "1"});
  const pid_t pid = spawn_octoray(args);
  for (int polls = 0; polls < 4000 && !std::filesystem::exists(dir / "m.ot.checkpoint"); ++polls)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit_within(pid, 20), 128 + SIGTERM);
  for (const std::string& name : files_in(dir.path()))  // the map so far, beside the output
    if (name.rfind("m.partial-", 0) == 0) std::filesystem::remove(dir / name);
  return args;
}

// Row 7: an edited sidecar loaded another file, gave a wrong map, and deleted that file.
TEST(CliFiles, EditedOrMismatchedCheckpointsAreRefusedAndNothingIsDeleted) {
  ScratchDir dir;
  std::vector<std::string> args = checkpointed_run(dir);
  ASSERT_TRUE(std::filesystem::exists(dir / "m.ot.checkpoint"));
  args.push_back("--resume");
  const std::string sidecar = read_file_bytes(dir / "m.ot.checkpoint");

  // scans_done edited: the sidecar's own checksum fails.
  std::string edited = sidecar;
  char& digit = edited[edited.find("scans_done ") + 11];
  digit = digit == '9' ? '8' : '9';
  write_text(dir / "m.ot.checkpoint", edited);
  expect_refused(run_octoray(args), 2, "octoray: " + (dir / "m.ot.checkpoint") + ": checksum mismatch");

  // Another tree (of another resolution) at the slot's name: its checksum fails.
  write_text(dir / "m.ot.checkpoint", sidecar);
  const char slot = sidecar[sidecar.find("\ntree ") + 6];
  const std::string slot_name = std::string("m.ot.checkpoint-") + slot + ".ot";
  ASSERT_EQ(run_octoray({"map", kSphericalScan, "-o", dir / "other.ot", "--resolution", "0.2"}).exit_code, 0);
  std::filesystem::rename(dir / slot_name, dir / "saved.ot");
  std::filesystem::copy_file(dir / "other.ot", dir / slot_name);
  expect_refused(run_octoray(args), 2, "octoray: " + (dir / slot_name) + ": not the tree its checkpoint");
  EXPECT_EQ(read_file_bytes(dir / slot_name), read_file_bytes(dir / "other.ot"));  // refused, not deleted
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"m.ot.checkpoint", slot_name, "saved.ot", "other.ot"}));

  // The true tree back: the run resumes and cleans up only its own files.
  std::filesystem::rename(dir / "saved.ot", dir / slot_name);
  const CommandResult resumed = run_octoray(args);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"m.ot", "other.ot"}));
}

// Rows 8 and 9: a FIFO blocked open() past SIGTERM; /dev/zero filled memory.
TEST(CliFiles, FifosAndDevicesAreRefusedAtOnce) {
  ScratchDir dir;
  ASSERT_EQ(mkfifo((dir / "f.graph").c_str(), 0644), 0);
  ASSERT_EQ(mkfifo((dir / "f.bt").c_str(), 0644), 0);
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"map", dir / "f.graph", "-o", dir / "d.bt"}, dir / "f.graph" + ": cannot open: it is a FIFO"},
      {{"info", dir / "f.bt"}, dir / "f.bt" + ": cannot open: it is a FIFO"},
      {{"mls", "query", dir / "f.bt", "1", "1"}, dir / "f.bt" + ": cannot open: it is a FIFO"},
      {{"simulate", "--world", dir / "f.bt", "-o", dir / "s.graph"}, dir / "f.bt" + ": cannot open: it is a FIFO"},
      {{"info", "/dev/zero"}, "/dev/zero: cannot open: it is a character device"},
      {{"mls", "query", "/dev/zero", "1", "1"}, "/dev/zero: cannot open: it is a character device"},
      {{"mls", "from-octree", "/dev/zero", "-o", dir / "z.mls"}, "/dev/zero: cannot open: it is a character device"}};
  for (const auto& [args, message] : cases) {
    const pid_t pid = spawn_octoray(args, dir / "err");
    EXPECT_EQ(wait_exit_within(pid, 2.0), 2) << args[0] << " did not end within 2 s";
    expect_refused(CommandResult{2, "", read_file_bytes(dir / "err")}, 2, "octoray: " + message);
  }
  std::filesystem::remove(dir / "err");
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"f.graph", "f.bt"}));
}

// Row 9's cousin: a .bt of two data bytes whose pruned leaves cover 2^48 voxels.
TEST(CliFiles, ATreeOfHugePrunedLeavesIsRefusedBeforeExpandingThem) {
  ScratchDir dir;
  write_text(dir / "huge.bt", "# Octomap OcTree binary file\nid OcTree\nsize 9\nres 0.1\ndata\n\xaa\xaa");
  const pid_t pid = spawn_octoray({"mls", "from-octree", dir / "huge.bt", "-o", dir / "h.mls"}, dir / "err");
  EXPECT_EQ(wait_exit_within(pid, 5.0), 2);
  expect_refused(CommandResult{2, "", read_file_bytes(dir / "err")}, 2,
                 "octoray: " + (dir / "huge.bt") + ": its occupied leaves cover 281474976710656 voxels");
  std::filesystem::remove(dir / "err");
  EXPECT_EQ(files_in(dir.path()), std::set<std::string>{"huge.bt"});
}

// Row 10: every scan was mapped before a missing input was noticed.
TEST(CliFiles, AMissingInputIsReportedBeforeAnyScanIsMapped) {
  ScratchDir dir;
  const auto start = std::chrono::steady_clock::now();
  const CommandResult result = run_octoray({"map", ouster_graph(), ouster_graph(), ouster_graph(),
                                            dir / "missing.graph", "-o", dir / "f.bt", "--resolution", "0.05"});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  expect_refused(result, 2, "octoray: " + (dir / "missing.graph") + ": cannot open: No such file or directory");
  EXPECT_EQ(result.out, "");  // no backend line, no summary: nothing was mapped
  EXPECT_LT(seconds, 3.0);    // mapping 9 scans at 5 cm takes far longer
  EXPECT_TRUE(files_in(dir.path()).empty());
}

// Row 13: Ctrl-C without --checkpoint-every replaced a complete map by the partial one.
TEST(CliFiles, InterruptKeepsTheOutputAndWritesTheMapSoFarBesideIt) {
  ScratchDir dir;
  write_text(dir / "k.bt", "a complete map of an earlier run");
  // 600 scans: about 7 s on a quiet 2-core machine (60 took 0.75 s, done before a signal at
  // 1.5 s), so the run is still mapping when the signal comes.
  std::vector<std::string> args = map_ouster_log(200);
  args.insert(args.end(), {"-o", dir / "k.bt", "--resolution", "0.2", "--max-range", "30"});
  const pid_t pid =
      spawn_octoray(args, (dir.path().parent_path() / (dir.path().filename().string() + ".err")).string());
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  const auto signalled = std::chrono::steady_clock::now();
  kill(pid, SIGINT);
  EXPECT_EQ(wait_exit_within(pid, 20), 130);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count(), 3.0);
  const std::string err = read_file_bytes(dir.path().string() + ".err");
  std::filesystem::remove(dir.path().string() + ".err");
  EXPECT_EQ(read_file_bytes(dir / "k.bt"), "a complete map of an earlier run");
  const std::set<std::string> files = files_in(dir.path());
  if (err.find("nothing was written") != std::string::npos) {
    EXPECT_EQ(files, std::set<std::string>{"k.bt"}) << err;  // stopped before its first scan
  } else {
    ASSERT_EQ(files.size(), 2u) << err;
    const std::string partial = *std::next(files.begin(), files.begin()->rfind("k.bt", 0) == 0 ? 1 : 0);
    EXPECT_EQ(partial.rfind("k.partial-", 0), 0u) << partial;
    EXPECT_EQ(err.rfind("octoray: stopped by signal 2 after ", 0), 0u) << err;
    EXPECT_NE(err.find("the map so far is in " + (dir / partial) + "; " + (dir / "k.bt") + " was left as it was"),
              std::string::npos)
        << err;
    EXPECT_NO_THROW(read_tree(dir / partial, to_log_odds(MapConfig{})));
  }
}

// Row 14: a kill -9 during the write left .k.ot.tmpPID behind for good.
TEST(CliFiles, TemporariesOfKilledRunsAreRemovedByTheNextRun) {
  ScratchDir dir;
  const pid_t gone = fork();  // a process id that no longer runs
  if (gone == 0) _exit(0);
  waitpid(gone, nullptr, 0);
  const std::string stale = ".k.ot.tmp" + std::to_string(gone), live = ".k.ot.tmp" + std::to_string(getpid());
  write_text(dir / stale, "half a tree");
  write_text(dir / live, "a write in progress");
  write_text(dir / ".other.ot.tmp1", "not ours");
  ASSERT_EQ(run_octoray({"map", kSphericalScan, "-o", dir / "k.ot", "--resolution", "0.5"}).exit_code, 0);
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"k.ot", live, ".other.ot.tmp1"}));
}

// Row 15: -o through a symlink replaced the link by a regular file.
TEST(CliFiles, SymlinkedOutputsAreWrittenThroughTheLink) {
  ScratchDir dir;
  std::filesystem::create_directory(dir / "maps");
  write_text(dir / "maps/full.bt", "old");
  std::filesystem::create_symlink("maps/full.bt", dir / "full.bt");
  ASSERT_EQ(run_octoray({"map", kSphericalScan, "-o", dir / "full.bt", "--resolution", "0.5"}).exit_code, 0);
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "full.bt"));
  EXPECT_NO_THROW(read_tree(dir / "maps/full.bt", to_log_odds(MapConfig{})));
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"full.bt", "maps"}));
  EXPECT_EQ(files_in(dir / "maps"), std::set<std::string>{"full.bt"});
}

// SIGTERM before the first scan is mapped: nothing to save, the process ends at once.
TEST(CliFiles, SigtermBeforeTheFirstScanEndsTheRunAtOnce) {
  ScratchDir dir;
  const pid_t pid = spawn_octoray({"map", ouster_graph(), "-o", dir / "t.bt", "--resolution", "0.02"}, dir / "err");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // inside its first scan at 2 cm
  kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit_within(pid, 2.0), 128 + SIGTERM);
  const std::string err = read_file_bytes(dir / "err");
  EXPECT_TRUE(err.empty() || err == "octoray: stopped by signal 15; nothing was written\n") << err;
  std::filesystem::remove(dir / "err");
  EXPECT_TRUE(files_in(dir.path()).empty());
}

}  // namespace
}  // namespace octoray::test
