// SPDX-License-Identifier: BSD-3-Clause
// `octoray info` and `octoray compare` on trees octoray and graph2tree wrote.
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <regex>

namespace octoray::test {
namespace {

const char* const kSphericalScan = "/usr/share/doc/liboctomap-dev/examples/data/spherical_scan.graph";

std::string map_spherical(const ScratchDir& dir, const std::string& name, const std::string& max_range_m) {
  const std::string output = dir / name;
  const CommandResult mapped =
      run_octoray({"map", kSphericalScan, "-o", output, "--resolution", "0.2", "--max-range", max_range_m});
  EXPECT_EQ(mapped.exit_code, 0) << mapped.err;
  return output;
}

TEST(CliInspectTest, InfoAgreesWithOctomap) {
  ScratchDir dir;
  const std::string tree_file = map_spherical(dir, "map.ot", "-1");
  const CommandResult info = run_octoray({"info", tree_file});
  ASSERT_EQ(info.exit_code, 0) << info.err;

  std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(tree_file));
  auto* reference = dynamic_cast<octomap::OcTree*>(read.get());
  ASSERT_NE(reference, nullptr);
  std::size_t occupied = 0, free = 0;
  for (auto it = reference->begin_leafs(); it != reference->end_leafs(); ++it)
    ++(reference->isNodeOccupied(*it) ? occupied : free);
  EXPECT_NE(info.out.find("nodes          " + std::to_string(reference->size()) + "\n"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("leaves         " + std::to_string(reference->getNumLeafNodes()) + " (" +
                          std::to_string(occupied) + " occupied, " + std::to_string(free) + " free)"),
            std::string::npos)
      << info.out;
  EXPECT_NE(info.out.find("bounds         min ("), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("memory         "), std::string::npos) << info.out;
}

TEST(CliInspectTest, CompareIdenticalTrees) {
  ScratchDir dir;
  const std::string a = map_spherical(dir, "a.bt", "-1");
  const std::string b = map_spherical(dir, "b.bt", "-1");
  const CommandResult compared = run_octoray({"compare", a, b});
  EXPECT_EQ(compared.exit_code, 0) << compared.out << compared.err;
}

TEST(CliInspectTest, CompareNamesTheFirstDifference) {
  ScratchDir dir;
  const std::string a = map_spherical(dir, "a.ot", "-1");
  const std::string b = map_spherical(dir, "b.ot", "2");  // shorter rays: fewer nodes
  const CommandResult compared = run_octoray({"compare", a, b});
  EXPECT_EQ(compared.exit_code, 1) << compared.err;
  EXPECT_TRUE(std::regex_search(compared.out, std::regex("first difference at depth [0-9]+, key \\([0-9]+, [0-9]+, "
                                                         "[0-9]+\\), centre \\(.*\\) m\n    A: .*\n    B: .*\n")))
      << compared.out;
  EXPECT_NE(compared.out.find("differing nodes: "), std::string::npos) << compared.out;
}

}  // namespace
}  // namespace octoray::test
