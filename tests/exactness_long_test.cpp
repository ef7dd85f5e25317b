// SPDX-License-Identifier: BSD-3-Clause
// The bundled Ouster scans at 0.1 m and 0.05 m, byte for byte against
// liboctomap. Minutes and gigabytes in OctoMap: labelled `long`, outside the default run.
#include "support/octomap_oracle.hpp"

#include <octoray/io.hpp>
#include <octoray/mapper.hpp>

#include <gtest/gtest.h>

#include <filesystem>

namespace octoray {
namespace {

struct LongCase {
  double resolution_m;
  double max_range_m;
};

class OusterExactnessLong : public ::testing::TestWithParam<LongCase> {};

TEST_P(OusterExactnessLong, SerialAndTbbWriteOctoMapsBytes) {
  MapConfig config;
  config.resolution_m = GetParam().resolution_m;
  config.max_range_m = GetParam().max_range_m;
  const auto scans = test::load_graph_as_graph2tree(test::test_data_dir() + "/ouster-os1-128/scans.graph");
  std::string expected_ot, expected_bt;
  {
    const auto reference = test::octomap_map(scans, config);
    expected_ot = test::octomap_ot_bytes(*reference);
    expected_bt = test::octomap_bt_bytes(*reference);
  }  // free OctoMap's tree before building ours: at 5 cm it takes gigabytes
  const auto dir = std::filesystem::temp_directory_path();
  for (Backend backend : {Backend::serial, Backend::tbb}) {
    Mapper mapper(config, MapperOptions{backend, 0});
    for (const Scan& scan : scans) mapper.insert(scan);
    const auto ot = dir / "octoray_long.ot", bt = dir / "octoray_long.bt";
    write_ot(mapper.tree(), ot);
    write_bt(mapper.tree(), bt);
    EXPECT_TRUE(test::read_file_bytes(ot.string()) == expected_ot) << to_string(backend) << " .ot differs";
    EXPECT_TRUE(test::read_file_bytes(bt.string()) == expected_bt) << to_string(backend) << " .bt differs";
    std::filesystem::remove(ot);
    std::filesystem::remove(bt);
  }
}

INSTANTIATE_TEST_SUITE_P(Ouster, OusterExactnessLong,
                         ::testing::Values(LongCase{0.1, 30.0}, LongCase{0.1, -1.0}, LongCase{0.05, 30.0},
                                           LongCase{0.05, -1.0}),
                         [](const auto& info) {
                           const LongCase& c = info.param;
                           return "res" + std::to_string(int(c.resolution_m * 100 + 0.5)) + "cm_" +
                                  (c.max_range_m < 0 ? std::string("unlimited") : "range" + std::to_string(int(c.max_range_m)) + "m");
                         });

}  // namespace
}  // namespace octoray
