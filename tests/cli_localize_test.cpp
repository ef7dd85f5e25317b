// SPDX-License-Identifier: BSD-3-Clause
// `octoray localize` end to end: a simulated geb079 log localized from an off start prints
// its RMS errors and writes a TUM trajectory that is the same on one thread or two; the
// wrong map exits 3 with a `diverged` line; bad input exits 2 with one line and no file.
// The serial and vulkan backends write tbb's trajectory, byte for byte.
#include "support/cli_expect.hpp"

#include <octoray/backend.hpp>
#include <octoray/io.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>

namespace octoray::test {
namespace {

const std::string kGeb079 = "/usr/share/doc/liboctomap-dev/examples/data/geb079.bt";

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// The number on the stdout line "<name> <number> <unit>", or NaN when there is none.
double reported(const std::string& out, const std::string& name, const std::string& unit) {
  std::smatch match;
  if (!std::regex_search(out, match, std::regex("\n" + name + " ([0-9.]+) " + unit + "\n"))) return std::nan("");
  return std::stod(match[1]);
}

/// A 30-scan log through geb079 by `octoray simulate`.
std::string simulate_geb079(const ScratchDir& dir) {
  const std::string graph = dir / "geb.graph";
  const CommandResult sim = run_octoray({"simulate", "--world", kGeb079, "-o", graph, "--scans", "30", "--beams", "16",
                                         "--azimuths", "90", "--fov-deg", "-45", "30", "--max-range", "10",
                                         "--noise-m", "0.02", "--height-m", "1.0"});
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
  return graph;
}

std::vector<std::string> localize_args(const std::string& map, const std::string& graph, const std::string& out,
                                       std::vector<std::string> more) {
  std::vector<std::string> args{"localize", map, graph, "-o", out, "--particles", "200", "--beams", "50",
                                "--max-range", "10"};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

/// A closed room 6 x 6 x 3 m: a map that is not geb079.
std::string write_room(const ScratchDir& dir) {
  Octree room(0.1, to_log_odds(MapConfig{}));
  for (double a = -2.95; a <= 2.95; a += 0.1)
    for (double b = -2.95; b <= 2.95; b += 0.1) {
      room.update_node(Eigen::Vector3d(a, b, -0.05), true);
      room.update_node(Eigen::Vector3d(a, b, 2.95), true);
      if (b <= 2.95 && b >= -0.05) {
        room.update_node(Eigen::Vector3d(a, -2.95, b), true), room.update_node(Eigen::Vector3d(a, 2.95, b), true);
        room.update_node(Eigen::Vector3d(-2.95, a, b), true), room.update_node(Eigen::Vector3d(2.95, a, b), true);
      }
    }
  const std::string path = dir / "room.bt";
  write_bt(room, path);
  return path;
}

TEST(CliLocalize, ConvergesFromAnOffStartAndIsTheSameOnOneOrTwoThreads) {
  if (!std::filesystem::exists(kGeb079)) GTEST_SKIP() << kGeb079 << " is not installed (liboctomap-dev)";
  ScratchDir dir;
  const std::string graph = simulate_geb079(dir);
  const std::vector<std::string> off{"--initial-offset", "0.3", "0.4", "0", "0", "0", "10",
                                     "--perturb-odometry", "0.03", "1", "--seed", "5"};
  std::vector<std::string> one = off, two = off;
  one.insert(one.end(), {"--threads", "1", "--truth-output", dir / "truth.txt"});
  two.insert(two.end(), {"--threads", "2"});
  const CommandResult first = run_octoray(localize_args(kGeb079, graph, dir / "one.txt", one));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_LT(reported(first.out, "position RMS", "m"), 0.10) << first.out;
  EXPECT_LT(reported(first.out, "yaw RMS", "deg"), 2.0) << first.out;
  EXPECT_NE(first.out.find("over scans 10..29 (the first 10 left out for convergence)"), std::string::npos) << first.out;
  EXPECT_NE(first.out.find("\ntracking: "), std::string::npos) << first.out;

  const CommandResult second = run_octoray(localize_args(kGeb079, graph, dir / "two.txt", two));
  ASSERT_EQ(second.exit_code, 0) << second.err;
  const std::string bytes = file_bytes(dir / "one.txt");
  EXPECT_EQ(line_count(bytes), 31);  // the header and one pose a scan
  EXPECT_EQ(bytes, file_bytes(dir / "two.txt"));
  EXPECT_EQ(bytes.find("\n0 "), bytes.find('\n'));  // scan indices from 0
  const std::string truth = file_bytes(dir / "truth.txt");
  EXPECT_EQ(line_count(truth), 31);
  EXPECT_NE(truth, bytes);
}

TEST(CliLocalize, SerialAndVulkanTrajectoriesAreTbbs) {
  if (!std::filesystem::exists(kGeb079)) GTEST_SKIP() << kGeb079 << " is not installed (liboctomap-dev)";
  ScratchDir dir;
  const std::string graph = simulate_geb079(dir);
  const std::vector<std::string> off{"--initial-offset", "0.3", "0.4", "0", "0", "0", "10", "--seed", "7"};
  const auto run = [&](const std::string& backend) {
    std::vector<std::string> more = off;
    more.insert(more.end(), {"--backend", backend});
    return run_octoray(localize_args(kGeb079, graph, dir / (backend + ".txt"), more));
  };
  const CommandResult tbb = run("tbb");
  ASSERT_EQ(tbb.exit_code, 0) << tbb.err;
  const std::string bytes = file_bytes(dir / "tbb.txt");
  EXPECT_EQ(line_count(bytes), 31);
  const CommandResult serial = run("serial");
  ASSERT_EQ(serial.exit_code, 0) << serial.err;
  EXPECT_EQ(file_bytes(dir / "serial.txt"), bytes);

  const CommandResult vulkan = run("vulkan");
  if (!backend_available(Backend::vulkan)) {
    expect_refused(vulkan, 2, "octoray: backend 'vulkan' is not available: ");
    EXPECT_FALSE(std::filesystem::exists(dir / "vulkan.txt"));
    return;
  }
  ASSERT_EQ(vulkan.exit_code, 0) << vulkan.err;
  EXPECT_EQ(file_bytes(dir / "vulkan.txt"), bytes);
}

TEST(CliLocalize, WrongMapIsReportedAsDivergence) {
  if (!std::filesystem::exists(kGeb079)) GTEST_SKIP() << kGeb079 << " is not installed (liboctomap-dev)";
  ScratchDir dir;
  const std::string graph = simulate_geb079(dir);
  const CommandResult wrong =
      run_octoray(localize_args(write_room(dir), graph, dir / "t.txt", {"--initial", "0", "0", "1", "0", "0", "0"}));
  EXPECT_EQ(wrong.exit_code, 3) << wrong.out << wrong.err;
  EXPECT_NE(wrong.out.find("\ndiverged at scan "), std::string::npos) << wrong.out;
}

/// A .graph with one node of one point at `point` (ScanGraph::writeBinary's layout).
std::string one_point_graph(const ScratchDir& dir, double point) {
  std::string bytes;
  const auto put = [&](const void* data, std::size_t size) { bytes.append(static_cast<const char*>(data), size); };
  const std::uint32_t one = 1, id = 0;
  const std::int32_t three = 3, four = 4;
  const double xyz[3] = {point, 0.0, 0.0}, translation[3] = {0, 0, 1}, rotation[4] = {1, 0, 0, 0};
  put(&one, 4), put(&one, 4), put(&three, 4), put(xyz, 24);
  put(&three, 4), put(translation, 24), put(&four, 4), put(rotation, 32), put(&id, 4);
  write_text(dir / "one.graph", bytes);
  return dir / "one.graph";
}

TEST(CliLocalize, BadInputExitsTwoWithOneLineAndNoFile) {
  ScratchDir dir;
  const std::string room = write_room(dir);
  const std::string good_graph = one_point_graph(dir, 2.0);
  const std::string out = dir / "t.txt";
  const std::set<std::string> before = files_in(dir.path());

  write_text(dir / "none.graph", std::string(4, '\0'));
  expect_refused(run_octoray(localize_args(room, dir / "none.graph", out, {})), 2, "octoray: " + (dir / "none.graph") + ": holds no scans");
  expect_refused(run_octoray(localize_args(room, one_point_graph(dir, std::nan("")), out, {})), 2,
                 "octoray: " + (dir / "one.graph") + ": node 0: point 0 is not finite");
  one_point_graph(dir, 2.0);
  Octree empty(0.1, to_log_odds(MapConfig{}));
  write_ot(empty, dir / "empty.ot");
  expect_refused(run_octoray(localize_args(dir / "empty.ot", good_graph, out, {})), 2,
                 "octoray: " + (dir / "empty.ot") + ": the map is empty");
  expect_refused(run_octoray(localize_args(room, good_graph, out, {"--initial", "nan", "0", "0", "0", "0", "0"})), 2,
                 "octoray: --initial: must be a finite number");
  expect_refused(run_octoray(localize_args(room, good_graph, out, {"--particles", "0"})), 2,
                 "octoray: --particles: must be at least 1");
  expect_refused(run_octoray(localize_args(room, good_graph, out, {"--initial-sigma", "0.1", "0.1", "0.1", "1", "-1", "1"})),
                 2, "octoray: --initial-sigma: must be at least 0");
  expect_refused(run_octoray(localize_args(room, good_graph, dir / "t.bt", {})), 2, "octoray: ");
  expect_refused(run_octoray(localize_args(room, dir / "missing.graph", out, {})), 2,
                 "octoray: " + (dir / "missing.graph"));
  std::set<std::string> after = before;
  after.insert({"none.graph", "empty.ot"});
  EXPECT_EQ(files_in(dir.path()), after);  // no trajectory written
}

}  // namespace
}  // namespace octoray::test
