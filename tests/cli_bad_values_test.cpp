// SPDX-License-Identifier: BSD-3-Clause
// Bad numbers through the CLI, each refused with one short line and exit 2 before any scan
// or map is read, and no file written: NaN, Inf, out-of-range values of every command, pose
// files with non-finite numbers, and the messages of unreadable or binary files.
#include "support/cli_expect.hpp"
#include "support/octomap_oracle.hpp"

#include <octoray/mapper.hpp>
#include <octoray/mls.hpp>
#include <octoray/simulate.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace octoray::test {
namespace {

std::vector<std::string> map_args(const ScratchDir& dir, std::vector<std::string> more) {
  std::vector<std::string> args{"map", kSphericalScan, "-o", dir / "r.bt"};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// Row 1: --resolution inf was accepted, and the file written could not be read back.
TEST(CliBadValues, InfiniteResolutionIsRefusedByTheCliAndTheMapper) {
  ScratchDir dir;
  expect_refused(run_octoray(map_args(dir, {"--resolution", "inf"})), 2,
                 "octoray: --resolution: must be a finite number (got 'inf')");
  EXPECT_TRUE(files_in(dir.path()).empty());
  MapConfig config;
  config.resolution_m = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Mapper{config}, InvalidConfig);
}

// Rows 3 and 4: NaN / Inf origins, shifts and ranges gave an empty map and exit 0.
TEST(CliBadValues, NonFiniteOriginShiftAndRangeAreRefused) {
  ScratchDir dir;
  const std::vector<std::vector<std::string>> cases{
      {"--origin", "nan", "0", "0"},     {"--origin", "0", "inf", "0"},     {"--origin-shift", "nan", "0", "0"},
      {"--origin-shift", "0", "0", "inf"}, {"--origin-shift", "1e400", "0", "0"}, {"--max-range", "nan"}};
  for (const auto& bad : cases) {
    expect_refused(run_octoray(map_args(dir, bad)), 2, "octoray: " + bad[0] + ": must be a finite number");
    EXPECT_TRUE(files_in(dir.path()).empty()) << bad[0];
  }
}

// Row 5: a NaN in poses.txt or a --pose file mapped nothing, silently.
TEST(CliBadValues, PoseFilesRefuseNonFiniteNumbersWithFileAndLine) {
  ScratchDir dir;
  write_text(dir / "000000.bin", std::string(16, '\1'));
  write_text(dir / "poses.txt", "1 0 0 0 0 1 0 0 0 0 1 nan\n");
  expect_refused(run_octoray({"map", dir / "000000.bin", "-o", dir / "k.bt"}), 2,
                 "octoray: " + (dir / "poses.txt") + ":1: 'nan': a pose number must be finite");
  write_text(dir / "a.xyz", "1 2 3\n");
  write_text(dir / "pose.txt", "1 0 0 0\n0 1 0 inf\n0 0 1 0\n0 0 0 1\n");
  expect_refused(run_octoray({"map", dir / "a.xyz", "--pose", dir / "pose.txt", "-o", dir / "x.bt"}), 2,
                 "octoray: " + (dir / "pose.txt") + ":2: 'inf': a pose number must be finite");
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"000000.bin", "poses.txt", "a.xyz", "pose.txt"}));
}

// Row 6: MLS parameters that made an .mls the reader then refused.
TEST(CliBadValues, MlsParametersAreRefusedBeforeAnythingIsWritten) {
  ScratchDir dir;
  ASSERT_EQ(run_octoray({"map", kSphericalScan, "-o", dir / "g.bt", "--resolution", "0.5"}).exit_code, 0);
  for (const std::string& value : {"nan", "inf", "-1"}) {
    expect_refused(run_octoray(map_args(dir, {"--mls", dir / "m.mls", "--robot-height", value})), 2,
                   "octoray: --robot-height: must be");
    expect_refused(run_octoray({"mls", "from-octree", dir / "g.bt", "-o", dir / "m.mls", "--gap", value}), 2,
                   "octoray: --gap: must be");
    expect_refused(run_octoray({"mls", "from-octree", dir / "g.bt", "-o", dir / "m.mls", "--robot-height", value}), 2,
                   "octoray: --robot-height: must be");
  }
  EXPECT_EQ(files_in(dir.path()), std::set<std::string>{"g.bt"});
  MlsConfig config;
  config.gap_m = -1.0;
  EXPECT_THROW(MlsMap{config}, InvalidConfig);
  config = MlsConfig{};
  config.robot_height_m = std::nan("");
  EXPECT_THROW(validate(config), InvalidConfig);
}

// Row 11: integer options answered with 309 digits of double's maximum.
TEST(CliBadValues, IntegerOptionsOutOfRangeGiveOneShortLine) {
  ScratchDir dir;
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {map_args(dir, {"--threads", "-1"}), "octoray: --threads: must be at least 0 (got '-1')"},
      {map_args(dir, {"--device", "-1"}), "octoray: --device: must be at least 0 (got '-1')"},
      {map_args(dir, {"--checkpoint-every", "0"}), "octoray: --checkpoint-every: must be at least 1 (got '0')"},
      {{"simulate", "--world", dir / "w.bt", "-o", dir / "s.graph", "--scans", "0"},
       "octoray: --scans: must be at least 1 (got '0')"},
      {{"bench", kSphericalScan, "--repeat", "0"}, "octoray: --repeat: must be at least 1 (got '0')"}};
  for (const auto& [args, first_words] : cases) {
    const CommandResult result = run_octoray(args);
    expect_refused(result, 2, first_words);
    EXPECT_LT(result.err.size(), 120u) << result.err;
  }
  EXPECT_TRUE(files_in(dir.path()).empty());
}

// Row 12: a NaN sensor height printed thousands of liboctomap lines; huge scans ran out of memory.
TEST(CliBadValues, SimulatorParametersAreRefusedBeforeTheWorldIsRead) {
  ScratchDir dir;
  write_text(dir / "w.bt", "not read: the parameters fail first\n");
  const std::vector<std::string> base{"simulate", "--world", dir / "w.bt", "-o", dir / "s.graph"};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> args = base;
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  expect_refused(run_octoray(with({"--height-m", "nan"})), 2, "octoray: --height-m: must be a finite number");
  expect_refused(run_octoray(with({"--beams", "100000", "--azimuths", "100000"})), 2,
                 "octoray: --beams: beams x azimuths must be at most 16777216 (got 100000 x 100000)");
  expect_refused(run_octoray(with({"--fov-deg", "10", "-10"})), 2, "octoray: --fov-deg LO HI: fov_max_deg must lie in");
  EXPECT_EQ(files_in(dir.path()), std::set<std::string>{"w.bt"});
  LidarModel model;
  model.max_range_m = std::numeric_limits<double>::infinity();
  EXPECT_THROW(validate(model), InvalidConfig);
  TrajectoryOptions path;
  path.sensor_height_m = std::nan("");
  EXPECT_THROW(validate(path), InvalidConfig);
}

// Row 16: no reason for a failed open, an empty "first line" for a folder, raw bytes, -1 as 2^64 - 1.
TEST(CliBadValues, UnreadableAndBinaryFilesAreNamedWithAReason) {
  ScratchDir dir;
  expect_refused(run_octoray({"info", dir / "missing.bt"}), 2,
                 "octoray: " + (dir / "missing.bt") + ": cannot open: No such file or directory");
  expect_refused(run_octoray({"info", dir.path().string()}), 2,
                 "octoray: " + dir.path().string() + ": cannot open: it is a folder, not a regular file");
  write_text(dir / "binary.bt", std::string("\x7f" "ELF\x02\x01\x01\x00\n", 9));
  const CommandResult binary = run_octoray({"info", dir / "binary.bt"});
  expect_refused(binary, 2, "octoray: " + (dir / "binary.bt") + ":1: not an OctoMap file (first line '\\x7fELF\\x02");
  for (const char c : binary.err) EXPECT_TRUE(c == '\n' || (c >= 0x20 && c < 0x7f)) << int(c);
  write_text(dir / "negative.ot", "# Octomap OcTree file\nid OcTree\nsize -1\nres 0.1\ndata\n");
  expect_refused(run_octoray({"info", dir / "negative.ot"}), 2,
                 "octoray: " + (dir / "negative.ot") + ":3: bad value in 'size -1'");
}

TEST(CliBadValues, VersionAndHelpStateExitCodesAndInputRules) {
  const CommandResult version = run_octoray({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("octoray ", 0), 0u) << version.out;
  for (const std::vector<std::string>& help : {std::vector<std::string>{"--help"}, {"map", "--help"},
                                               {"info", "--help"}, {"compare", "--help"}, {"mls", "render", "--help"},
                                               {"simulate", "--help"}, {"bench", "--help"}}) {
    const CommandResult result = run_octoray(help);
    EXPECT_EQ(result.exit_code, 0) << help[0];
    for (const char* words : {"Exit codes: 0", "2 bad", "130", "poses.txt", "--origin and --pose apply to .ply"})
      EXPECT_NE(result.out.find(words), std::string::npos) << help[0] << " lacks '" << words << "'";
  }
}

}  // namespace
}  // namespace octoray::test
