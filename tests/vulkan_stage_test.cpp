// SPDX-License-Identifier: BSD-3-Clause
// The Vulkan stage returns exactly the serial stage's updates and counters, also when
// scans are split into batches, the table grows, or the largest table must be flushed.
#include "core/serial_stage.hpp"
#include "support/octomap_oracle.hpp"
#include "support/vulkan_validation.hpp"
#include "vulkan/vulkan_stage.hpp"

#include <octoray/backend.hpp>

#include <gtest/gtest.h>

#include <random>

namespace octoray::detail {
namespace {

class VulkanStageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!backend_available(Backend::vulkan)) GTEST_SKIP() << backend_unavailable_reason(Backend::vulkan);
    validation_.start();
  }
  void TearDown() override { validation_.expect_no_messages(); }

  static void expect_same_as_serial(const std::vector<Scan>& scans, const TraversalParams& params,
                                    const VulkanStageLimits& limits) {
    auto serial = make_serial_stage(params);
    auto vulkan = make_vulkan_stage(params, -1, limits);
    ScanUpdates expected, actual;
    for (std::size_t i = 0; i < scans.size(); ++i) {
      serial->compute(scans[i], expected);
      vulkan->compute(scans[i], actual);
      EXPECT_EQ(actual.updates, expected.updates) << "scan " << i;
      EXPECT_EQ(actual.counters, expected.counters) << "scan " << i;
    }
  }

  test::VulkanValidation validation_;
};

Scan random_scan(std::size_t points, float extent_m, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coord(-extent_m, extent_m);
  Scan scan;
  scan.origin_world = Eigen::Vector3f(0.01f, -0.02f, 0.3f);
  for (std::size_t i = 0; i < points; ++i) scan.points_world.emplace_back(coord(rng), coord(rng), coord(rng));
  return scan;
}

TEST_F(VulkanStageTest, OusterScansAt10cm) {
  const auto scans = test::load_graph_as_graph2tree(test::test_data_dir() + "/ouster-os1-128/scans.graph");
  expect_same_as_serial(scans, make_traversal_params(0.1, 30.0), {});
}

TEST_F(VulkanStageTest, SmallScanThenLargeGrowsTheTable) {
  // The second scan is sized from the first's few keys: its table must overflow and grow.
  const std::vector<Scan> scans = {random_scan(10, 1.0f, 1), random_scan(20000, 8.0f, 2), random_scan(5, 1.0f, 3)};
  expect_same_as_serial(scans, make_traversal_params(0.05, -1.0), {});
}

TEST_F(VulkanStageTest, SmallBatchesAndFlushedTable) {
  Scan scan = random_scan(3000, 4.0f, 4);
  scan.points_world.emplace_back(std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f);
  scan.points_world.emplace_back(1e30f, 0.0f, 0.0f);
  // 256 points a batch, and a table of at most 4096 slots for ~40k keys: flushed often,
  // batches halved when one alone fills it.
  expect_same_as_serial({scan, scan}, make_traversal_params(0.05, 3.0), VulkanStageLimits{256, 4096});
}

TEST_F(VulkanStageTest, DegenerateRaysAndKeyRange) {
  const float edge = 32768 * 0.5f;  // first coordinate outside the key range at 0.5 m
  Scan scan;
  scan.origin_world = Eigen::Vector3f(0.2f, 0.2f, 0.2f);
  scan.points_world = {{0.3f, 0.3f, 0.3f}, {0.2f, 0.2f, 0.2f}, {edge, 0.0f, 0.0f}, {edge - 0.25f, 0.0f, 0.0f},
                       {-edge, 1.0f, 1.0f}, {-edge - 1.0f, 0.0f, 0.0f}, {1e30f, 0.0f, 0.0f}, {3.0f, -4.0f, 12.0f}};
  for (const double max_range_m : {-1.0, 0.0, 5.0}) {
    SCOPED_TRACE(max_range_m);
    expect_same_as_serial({scan}, make_traversal_params(0.5, max_range_m), {});
  }
}

TEST_F(VulkanStageTest, NonFiniteOrigin) {
  Scan scan = random_scan(100, 1.0f, 5);
  scan.origin_world.x() = std::numeric_limits<float>::infinity();
  expect_same_as_serial({scan, Scan{}}, make_traversal_params(0.1, -1.0), {});
}

}  // namespace
}  // namespace octoray::detail
