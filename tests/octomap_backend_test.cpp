// SPDX-License-Identifier: BSD-3-Clause
// OctomapBackend into an octomap::OcTree against the tree's own insert calls, on every
// backend: the bundled Ouster scans (0.2 m) and hostile rays, with each option.
#include "support/backend_test.hpp"
#include "support/octomap_oracle.hpp"
#include "support/octomap_tree_compare.hpp"

#include <octoray/octomap_backend.hpp>

#include <octomap/OcTree.h>

#include <cmath>
#include <limits>

namespace octoray::test {
namespace {

constexpr double kResolution = 0.2;

const std::vector<Scan>& ouster_scans() {
  static const std::vector<Scan> scans = load_graph_as_graph2tree(test_data_dir() + "/ouster-os1-128/scans.graph");
  return scans;
}

class OctomapBackendTest : public BackendTest {
 protected:
  OctomapBackend accelerator() { return OctomapBackend({GetParam(), 2, -1}); }
};

/// Both trees get the same settings, then the same scans, one through OctoMap.
struct Pair {
  octomap::OcTree expected{kResolution};
  octomap::OcTree actual{kResolution};
  template <class F>
  void both(F&& f) {
    f(expected);
    f(actual);
  }
};

void insert_both(Pair& trees, OctomapBackend& backend, std::size_t stride, double maxrange, bool lazy, bool discretize) {
  for (std::size_t s = 0; s < ouster_scans().size(); ++s) {
    const Scan& scan = ouster_scans()[s];
    const octomap::Pointcloud cloud = to_pointcloud(scan.points_world, stride);
    const octomap::point3d origin = to_point3d(scan.origin_world);
    trees.expected.insertPointCloud(cloud, origin, maxrange, lazy, discretize);
    backend.insert_point_cloud(trees.actual, cloud, origin, maxrange, lazy, discretize);
    expect_same_tree(trees.expected, trees.actual, "after scan " + std::to_string(s));
  }
}

// Every point of the three scans at 30 m: OctoMap takes tens of seconds here (label long).
TEST_P(OctomapBackendTest, LongOusterScansEveryPoint) {
  Pair trees;
  OctomapBackend backend = accelerator();
  insert_both(trees, backend, 1, 30.0, false, false);
  EXPECT_EQ(octomap_bt_bytes(trees.expected), octomap_bt_bytes(trees.actual));
}

TEST_P(OctomapBackendTest, OusterScansDefaults) {
  Pair trees;
  OctomapBackend backend = accelerator();
  insert_both(trees, backend, 8, 30.0, false, false);
  EXPECT_EQ(octomap_bt_bytes(trees.expected), octomap_bt_bytes(trees.actual));
  insert_both(trees, backend, 1, 4.0, false, false);  // every point, short rays
}

TEST_P(OctomapBackendTest, NonDefaultProbabilitiesIntoAnExistingMap) {
  Pair trees;
  trees.both([](octomap::OcTree& t) {
    t.setProbHit(0.9);
    t.setProbMiss(0.2);
    t.setClampingThresMin(0.3);
    t.setClampingThresMax(0.85);
    t.setOccupancyThres(0.6);
    // A map already there: updated by OctoMap in both trees, pruned at the clamp bounds.
    for (int repeat = 0; repeat < 3; ++repeat)
      t.insertPointCloud(to_pointcloud(ouster_scans()[0].points_world, 12), to_point3d(ouster_scans()[0].origin_world),
                         20.0);
  });
  OctomapBackend backend = accelerator();
  insert_both(trees, backend, 16, 20.0, false, false);
  insert_both(trees, backend, 16, -1.0, false, false);
}

TEST_P(OctomapBackendTest, LazyEvalThenUpdateInnerOccupancy) {
  Pair trees;
  OctomapBackend backend = accelerator();
  insert_both(trees, backend, 14, 30.0, true, false);
  trees.both([](octomap::OcTree& t) { t.updateInnerOccupancy(); });
  expect_same_tree(trees.expected, trees.actual, "after updateInnerOccupancy");
  insert_both(trees, backend, 12, 20.0, false, false);
}

TEST_P(OctomapBackendTest, Discretize) {
  Pair trees;
  OctomapBackend backend = accelerator();
  insert_both(trees, backend, 12, 30.0, false, true);
  insert_both(trees, backend, 1, 5.0, false, true);
}

TEST_P(OctomapBackendTest, BoundingBoxLimit) {
  Pair trees;
  trees.both([](octomap::OcTree& t) {
    octomap::point3d min(-18.0f, -12.3f, -2.1f), max(21.7f, 15.0f, 1.5f);
    t.setBBXMin(min);
    t.setBBXMax(max);
    t.useBBXLimit(true);
  });
  OctomapBackend backend = accelerator();
  if (GetParam() == Backend::vulkan) {
    const Scan& scan = ouster_scans()[0];
    EXPECT_THROW(backend.insert_point_cloud(trees.actual, to_pointcloud(scan.points_world, 8),
                                            to_point3d(scan.origin_world)),
                 std::invalid_argument);
    EXPECT_EQ(trees.actual.size(), 0u);
    return;
  }
  insert_both(trees, backend, 8, 30.0, false, false);
  ASSERT_GT(trees.expected.size(), 10000u);
  insert_both(trees, backend, 8, -1.0, false, true);
}

TEST_P(OctomapBackendTest, ChangeDetection) {
  Pair trees;
  trees.both([](octomap::OcTree& t) { t.enableChangeDetection(true); });
  OctomapBackend backend = accelerator();
  insert_both(trees, backend, 16, 20.0, false, false);
  trees.both([](octomap::OcTree& t) { t.resetChangeDetection(); });
  insert_both(trees, backend, 12, 10.0, false, false);
  ASSERT_GT(trees.expected.numChangesDetected(), 0u);
  insert_both(trees, backend, 12, 10.0, true, false);
}

TEST_P(OctomapBackendTest, FrameOriginOverload) {
  Pair trees;
  OctomapBackend backend = accelerator();
  const octomap::pose6d frame(0.5, -1.25, 0.2, 0.1, -0.05, 0.7);
  const octomap::point3d sensor(0.1f, 0.0f, 0.3f);
  for (const Scan& scan : ouster_scans()) {
    const octomap::Pointcloud cloud = to_pointcloud(scan.points_world, 10);
    trees.expected.insertPointCloud(cloud, sensor, frame, 25.0);
    backend.insert_point_cloud(trees.actual, cloud, sensor, frame, 25.0);
  }
  expect_same_tree(trees.expected, trees.actual, "frame overload");
}

TEST_P(OctomapBackendTest, PointCloudRays) {
  Pair trees;
  trees.both([](octomap::OcTree& t) { t.enableChangeDetection(true); });
  OctomapBackend backend = accelerator();
  for (int lazy = 0; lazy < 2; ++lazy) {
    for (const Scan& scan : ouster_scans()) {
      const octomap::Pointcloud cloud = to_pointcloud(scan.points_world, 150);
      trees.expected.insertPointCloudRays(cloud, to_point3d(scan.origin_world), -1.0, lazy == 1);
      backend.insert_point_cloud_rays(trees.actual, cloud, to_point3d(scan.origin_world), -1.0, lazy == 1);
    }
    expect_same_tree(trees.expected, trees.actual, lazy ? "lazy rays" : "rays");
  }
}

/// Rays OctoMap's arithmetic meets at its edges: voxel borders, axes, exact max range,
/// out of the key range, non-finite points; from an origin on a voxel corner.
octomap::Pointcloud hostile_cloud() {
  octomap::Pointcloud cloud;
  const float r = static_cast<float>(kResolution);
  for (int k = -12; k <= 12; ++k) {
    const float t = static_cast<float>(k) * r;
    cloud.push_back(t, 0.0f, 0.0f);
    cloud.push_back(0.0f, t, 0.0f);
    cloud.push_back(0.0f, 0.0f, t);
    cloud.push_back(t, t, t);
    cloud.push_back(t, -t, 0.5f * t);
    cloud.push_back(t, 2.0f * r, -r);
  }
  cloud.push_back(30.0f, 0.0f, 0.0f);  // exactly at max range
  cloud.push_back(0.0f, -30.0f, 0.0f);
  cloud.push_back(std::nextafter(30.0f, 40.0f), 0.0f, 0.0f);
  cloud.push_back(17.3205f, 17.3205f, 17.3205f);  // about 30 m along the diagonal
  cloud.push_back(7000.0f, 1.0f, 1.0f);           // beyond the key range at 0.2 m
  cloud.push_back(-6553.6f, 0.0f, 0.0f);          // the first key
  cloud.push_back(6553.6f, 0.0f, 0.0f);           // one past the last
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  cloud.push_back(nan, 1.0f, 1.0f);
  cloud.push_back(1.0f, inf, 1.0f);
  cloud.push_back(-inf, -inf, -inf);
  cloud.push_back(0.0f, 0.0f, 0.0f);  // the origin itself
  return cloud;
}

TEST_P(OctomapBackendTest, HostileRays) {
  const octomap::Pointcloud cloud = hostile_cloud();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const octomap::point3d origins[] = {{0.0f, 0.0f, 0.0f}, {0.1f, -0.2f, 0.4f}, {nan, 0.0f, 0.0f}};
  for (bool discretize : {false, true}) {
    for (bool lazy : {false, true}) {
      for (double maxrange : {-1.0, 30.0}) {
        Pair trees;
        trees.both([](octomap::OcTree& t) { t.enableChangeDetection(true); });
        OctomapBackend backend = accelerator();
        for (const octomap::point3d& origin : origins) {
          // OctoMap warns once a ray from a NaN origin: only in the first combination.
          if (std::isnan(origin.x()) && (discretize || lazy)) continue;
          trees.expected.insertPointCloud(cloud, origin, maxrange, lazy, discretize);
          backend.insert_point_cloud(trees.actual, cloud, origin, maxrange, lazy, discretize);
          expect_same_tree(trees.expected, trees.actual,
                           "discretize " + std::to_string(discretize) + " lazy " + std::to_string(lazy) +
                               " maxrange " + std::to_string(maxrange) + " origin x " + std::to_string(origin.x()));
        }
      }
    }
  }
  Pair rays;
  OctomapBackend backend = accelerator();
  for (const octomap::point3d& origin : origins) {
    rays.expected.insertPointCloudRays(cloud, origin);
    backend.insert_point_cloud_rays(rays.actual, cloud, origin);
  }
  expect_same_tree(rays.expected, rays.actual, "rays");
}

TEST(OctomapBackendOptions, Validated) {
  EXPECT_THROW(OctomapBackend({Backend::tbb, -1, -1}), InvalidConfig);
  EXPECT_THROW(OctomapBackend({Backend::tbb, 1, -2}), InvalidConfig);
  EXPECT_EQ(OctomapBackend({Backend::serial, 0, -1}).backend(), Backend::serial);
}

INSTANTIATE_TEST_SUITE_P(Backends, OctomapBackendTest, ::testing::ValuesIn(all_backends()), backend_name);

}  // namespace
}  // namespace octoray::test
