// SPDX-License-Identifier: BSD-3-Clause
// Bad input through the CLI: one line "octoray: ..." naming the file, exit code 2, and no
// output file created or changed.
#include "support/cli_runner.hpp"
#include "support/octomap_oracle.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace octoray::test {
namespace {

const char* const kSphericalScan = "/usr/share/doc/liboctomap-dev/examples/data/spherical_scan.graph";

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

/// The failure every bad input must give: exit 2 and one stderr line naming `file`.
void expect_one_line_error(const CommandResult& result, const std::string& file) {
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(line_count(result.err), 1) << result.err;
  EXPECT_EQ(result.err.rfind("octoray: ", 0), 0u) << result.err;
  EXPECT_NE(result.err.find(file), std::string::npos) << "message does not name " << file << ": " << result.err;
}

TEST(CliErrorsTest, UnwritableOutputFolder) {
  ScratchDir dir;
  const std::string output = dir / "no_such_folder/out.bt";
  expect_one_line_error(run_octoray({"map", kSphericalScan, "-o", output}), output);
  EXPECT_FALSE(std::filesystem::exists(output));
}

TEST(CliErrorsTest, OutputThatIsAFolderIsLeftAlone) {
  ScratchDir dir;
  const std::string output = dir / "taken.bt";
  std::filesystem::create_directory(output);
  expect_one_line_error(run_octoray({"map", kSphericalScan, "-o", output, "--resolution", "0.2"}), output);
  EXPECT_TRUE(std::filesystem::is_directory(output));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1) << "a temporary was left behind";
}

TEST(CliErrorsTest, UnknownOutputExtension) {
  ScratchDir dir;
  const std::string output = dir / "out.txt";
  expect_one_line_error(run_octoray({"map", kSphericalScan, "-o", output}), output);
  EXPECT_FALSE(std::filesystem::exists(output));
}

TEST(CliErrorsTest, MissingInput) {
  ScratchDir dir;
  const std::string input = dir / "missing.graph";
  expect_one_line_error(run_octoray({"map", input, "-o", dir / "out.bt"}), input);
  EXPECT_FALSE(std::filesystem::exists(dir / "out.bt"));
}

TEST(CliErrorsTest, TruncatedGraphLeavesTheOldOutputUntouched) {
  ScratchDir dir;
  const std::string graph = read_file_bytes(kSphericalScan);
  const std::string input = dir / "truncated.graph";
  write_bytes(input, graph.substr(0, graph.size() / 2));
  const std::string output = dir / "out.bt";
  write_bytes(output, "an older map");
  expect_one_line_error(run_octoray({"map", input, "-o", output}), input);
  EXPECT_EQ(read_file_bytes(output), "an older map");
}

TEST(CliErrorsTest, CorruptTreeForInfoAndCompare) {
  ScratchDir dir;
  const std::string good = dir / "good.ot";
  ASSERT_EQ(run_octoray({"map", kSphericalScan, "-o", good, "--resolution", "0.2"}).exit_code, 0);
  const std::string bytes = read_file_bytes(good);
  const std::string truncated = dir / "truncated.ot";
  write_bytes(truncated, bytes.substr(0, bytes.size() - 7));
  const std::string garbage = dir / "garbage.bt";
  write_bytes(garbage, "not an octree\n");

  expect_one_line_error(run_octoray({"info", truncated}), truncated);
  expect_one_line_error(run_octoray({"info", garbage}), garbage);
  expect_one_line_error(run_octoray({"compare", good, truncated}), truncated);
  expect_one_line_error(run_octoray({"compare", garbage, good}), garbage);
}

TEST(CliErrorsTest, ParametersGraph2treeRejects) {
  ScratchDir dir;
  const std::string output = dir / "out.bt";
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--clamping", "0.9", "0.1"},
                                               {"--sensor", "0.7", "0.4"},
                                               {"--resolution", "0"},
                                               {"--backend", "gpu"}}) {
    std::vector<std::string> args{"map", kSphericalScan, "-o", output};
    args.insert(args.end(), bad.begin(), bad.end());
    const CommandResult result = run_octoray(args);
    EXPECT_EQ(result.exit_code, 2) << bad[0];
    EXPECT_EQ(line_count(result.err), 1) << result.err;
    EXPECT_NE(result.err.find(bad[0]), std::string::npos) << result.err;
    EXPECT_FALSE(std::filesystem::exists(output));
  }
}

}  // namespace
}  // namespace octoray::test
