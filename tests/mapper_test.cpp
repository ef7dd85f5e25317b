// SPDX-License-Identifier: BSD-3-Clause
// The Mapper around the stages: its own task arena (Mappers of different thread counts
// side by side), flush() of a double-buffered backend, going on from an initial tree, and
// the checks of its parameters.
#include "support/octomap_oracle.hpp"
#include "support/backend_test.hpp"

#include "core/backend_table.hpp"

#include <octoray/mapper.hpp>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <latch>
#include <limits>
#include <thread>

namespace octoray {
namespace {

/// The bundled Ouster scans, every fourth point: enough rays to keep several threads busy.
const std::vector<Scan>& ouster_scans() {
  static const auto scans = [] {
    auto thinned = test::load_graph_as_graph2tree(test::test_data_dir() + "/ouster-os1-128/scans.graph");
    for (Scan& scan : thinned) {
      std::vector<Eigen::Vector3f> kept;
      for (std::size_t i = 0; i < scan.points_world.size(); i += 4) kept.push_back(scan.points_world[i]);
      scan.points_world = std::move(kept);
    }
    return thinned;
  }();
  return scans;
}

MapConfig ouster_config() {
  MapConfig config;
  config.resolution_m = 0.2;
  config.max_range_m = 30.0;
  return config;
}

Octree map_alone(const MapperOptions& options) {
  Mapper mapper(ouster_config(), options);
  for (const Scan& scan : ouster_scans()) mapper.insert(scan);
  return mapper.tree();
}

TEST(Mapper, MappersOfDifferentThreadCountsSideBySide) {
  const MapperOptions one{Backend::tbb, 1}, three{Backend::tbb, 3};
  // A Mapper's thread count is its own, not a limit on the whole process.
  const std::size_t allowed = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  {
    const Mapper mapper(ouster_config(), one);
    EXPECT_EQ(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism), allowed);
  }
  const Octree alone_one = map_alone(one);
  const Octree alone_three = map_alone(three);

  std::optional<Octree> side_by_side[2];
  std::latch start(2);
  auto run = [&](int slot, MapperOptions options) {
    Mapper mapper(ouster_config(), options);
    start.arrive_and_wait();  // both insert at the same time
    for (const Scan& scan : ouster_scans()) mapper.insert(scan);
    side_by_side[slot] = mapper.tree();
  };
  std::thread first(run, 0, one), second(run, 1, three);
  first.join();
  second.join();
  EXPECT_TRUE(*side_by_side[0] == alone_one);
  EXPECT_TRUE(*side_by_side[1] == alone_three);
  EXPECT_TRUE(alone_one == alone_three);
}

class MapperBackendTest : public test::BackendTest {
 protected:
  MapperOptions options() const { return MapperOptions{GetParam(), 0, -1}; }
};

TEST_P(MapperBackendTest, FlushFinishesThePendingMerge) {
  Mapper mapper(ouster_config(), options());
  const Mapper& reader = mapper;
  mapper.insert(ouster_scans()[0]);
  if (detail::backend_entry(mapper.backend()).double_buffered) {
    EXPECT_THROW(reader.tree(), std::logic_error);  // the scan waits for the next insert
    EXPECT_EQ(reader.stats().merge_s, 0.0);
  }
  mapper.flush();
  EXPECT_GT(reader.stats().merge_s, 0.0);
  Mapper serial(ouster_config(), MapperOptions{Backend::serial});
  serial.insert(ouster_scans()[0]);
  EXPECT_TRUE(reader.tree() == serial.tree());
}

TEST_P(MapperBackendTest, GoesOnFromAnInitialTree) {
  const auto& scans = ouster_scans();
  Mapper first(ouster_config(), options());
  first.insert(scans[0]);
  first.insert(scans[1]);
  Mapper resumed(ouster_config(), first.tree(), options());
  resumed.insert(scans[2]);
  Mapper whole(ouster_config(), options());
  for (const Scan& scan : scans) whole.insert(scan);
  EXPECT_TRUE(resumed.tree() == whole.tree());
  EXPECT_EQ(resumed.stats().scans, 1u);
}

INSTANTIATE_TEST_SUITE_P(Backends, MapperBackendTest, ::testing::ValuesIn(all_backends()), test::backend_name);

TEST(Mapper, RefusesAnInitialTreeOfOtherParameters) {
  const MapConfig config = ouster_config();
  EXPECT_THROW(Mapper(config, Octree(0.1, to_log_odds(config))), std::invalid_argument);
  MapConfig other = config;
  other.prob_hit = 0.8;
  EXPECT_THROW(Mapper(config, Octree(config.resolution_m, to_log_odds(other))), std::invalid_argument);
  EXPECT_NO_THROW(Mapper(config, Octree(config.resolution_m, to_log_odds(config))));
}

/// The field validate() names for `config`, or "" when it passes.
std::string rejected_field(const MapConfig& config) {
  try {
    validate(config);
  } catch (const InvalidConfig& error) {
    return error.field();
  }
  return "";
}

TEST(Mapper, ValidateNamesTheBadParameter) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  auto with = [](auto change) {
    MapConfig config;
    change(config);
    return rejected_field(config);
  };
  EXPECT_EQ(with([](MapConfig&) {}), "");
  EXPECT_EQ(with([](MapConfig& c) { c.max_range_m = -1.0; }), "");
  EXPECT_EQ(with([](MapConfig& c) { c.clamp_min = 0.0, c.clamp_max = 1.0; }), "");  // graph2tree accepts these
  EXPECT_EQ(with([](MapConfig& c) { c.resolution_m = 0.0; }), "resolution_m");
  EXPECT_EQ(with([&](MapConfig& c) { c.resolution_m = nan; }), "resolution_m");
  EXPECT_EQ(with([&](MapConfig& c) { c.max_range_m = inf; }), "max_range_m");
  EXPECT_EQ(with([&](MapConfig& c) { c.max_range_m = nan; }), "max_range_m");
  EXPECT_EQ(with([](MapConfig& c) { c.clamp_min = 0.9, c.clamp_max = 0.1; }), "clamp_min");
  EXPECT_EQ(with([&](MapConfig& c) { c.clamp_max = nan; }), "clamp_max");
  EXPECT_EQ(with([](MapConfig& c) { c.prob_hit = 1.5; }), "prob_miss");
  EXPECT_EQ(with([](MapConfig& c) { c.prob_miss = -0.1; }), "prob_miss");
  EXPECT_EQ(with([&](MapConfig& c) { c.occupancy_threshold = nan; }), "occupancy_threshold");
  EXPECT_EQ(with([](MapConfig& c) { c.occupancy_threshold = 2.0; }), "occupancy_threshold");

  MapConfig bad;
  bad.resolution_m = nan;
  EXPECT_THROW(Mapper{bad}, InvalidConfig);
  EXPECT_THROW(Mapper(MapConfig{}, MapperOptions{Backend::serial, -1}), InvalidConfig);
  EXPECT_THROW(Mapper(MapConfig{}, MapperOptions{Backend::serial, 0, -2}), InvalidConfig);
}

}  // namespace
}  // namespace octoray
