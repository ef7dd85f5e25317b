// SPDX-License-Identifier: BSD-3-Clause
// `octoray map X.graph -o out.bt|out.ot` writes the bytes graph2tree writes (X.bt, X.bt.ot),
// on every CPU backend. Cases named Long/... carry the ctest label `long`.
#include "support/cli_runner.hpp"
#include "support/octomap_oracle.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace octoray::test {
namespace {

struct MapCase {
  std::string name;
  std::string graph;
  std::string resolution_m;  // text, so both tools parse the same characters
  std::string max_range_m;   // empty: unlimited (both tools' default)
};

// Names the case in ctest's listing instead of dumping its bytes.
void PrintTo(const MapCase& c, std::ostream* out) { *out << c.name; }

std::string spherical_scan() { return "/usr/share/doc/liboctomap-dev/examples/data/spherical_scan.graph"; }
std::string ouster_scans() { return test_data_dir() + "/ouster-os1-128/scans.graph"; }

class CliExactnessTest : public ::testing::TestWithParam<MapCase> {};

TEST_P(CliExactnessTest, MatchesGraph2tree) {
  if (graph2tree_path().empty()) GTEST_SKIP() << "graph2tree (octomap-tools) not installed";
  const MapCase& c = GetParam();
  ScratchDir dir;
  std::vector<std::string> reference_args{"-i", c.graph, "-o", dir / "reference.bt", "-res", c.resolution_m};
  if (!c.max_range_m.empty()) reference_args.insert(reference_args.end(), {"-m", c.max_range_m});
  const CommandResult reference = run_program(graph2tree_path(), reference_args);
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const std::string expected_bt = read_file_bytes(dir / "reference.bt");
  const std::string expected_ot = read_file_bytes(dir / "reference.bt.ot");

  for (const std::string backend : {"serial", "tbb"}) {
    for (const std::string extension : {".bt", ".ot"}) {
      const std::string output = dir / ("octoray_" + backend + extension);
      std::vector<std::string> args{"map", c.graph, "-o", output, "--resolution", c.resolution_m, "--backend", backend};
      if (!c.max_range_m.empty()) args.insert(args.end(), {"--max-range", c.max_range_m});
      const CommandResult mapped = run_octoray(args);
      ASSERT_EQ(mapped.exit_code, 0) << mapped.err;
      EXPECT_TRUE(read_file_bytes(output) == (extension == ".bt" ? expected_bt : expected_ot))
          << backend << extension << " differs from graph2tree's";
    }
  }
}

std::string case_name(const ::testing::TestParamInfo<MapCase>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(Cli, CliExactnessTest,
                         ::testing::Values(MapCase{"spherical_20cm", spherical_scan(), "0.2", ""},
                                           MapCase{"spherical_5cm_2m", spherical_scan(), "0.05", "2"},
                                           MapCase{"ouster_20cm_30m", ouster_scans(), "0.2", "30"},
                                           MapCase{"ouster_20cm", ouster_scans(), "0.2", ""}),
                         case_name);

INSTANTIATE_TEST_SUITE_P(Long, CliExactnessTest,
                         ::testing::Values(MapCase{"ouster_10cm_30m", ouster_scans(), "0.1", "30"},
                                           MapCase{"ouster_10cm", ouster_scans(), "0.1", ""},
                                           MapCase{"ouster_5cm_30m", ouster_scans(), "0.05", "30"},
                                           MapCase{"ouster_5cm", ouster_scans(), "0.05", ""}),
                         case_name);

// The thread count changes how work is split, never the result.
TEST(CliThreadsTest, ThreadCountDoesNotChangeTheFile) {
  ScratchDir dir;
  std::string first_bytes;
  for (const std::string threads : {"1", "2", "8"}) {
    const std::string output = dir / ("threads_" + threads + ".ot");
    const CommandResult mapped = run_octoray({"map", ouster_scans(), "-o", output, "--resolution", "0.2",
                                              "--max-range", "30", "--backend", "tbb", "--threads", threads});
    ASSERT_EQ(mapped.exit_code, 0) << mapped.err;
    const std::string bytes = read_file_bytes(output);
    if (first_bytes.empty()) first_bytes = bytes;
    EXPECT_TRUE(bytes == first_bytes) << "--threads " << threads << " gives a different tree";
  }
}

}  // namespace
}  // namespace octoray::test
