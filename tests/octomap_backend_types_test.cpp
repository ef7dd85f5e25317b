// SPDX-License-Identifier: BSD-3-Clause
// OctomapBackend into ColorOcTree and OcTreeStamped, whose node operations carry more
// than log-odds: colour averaging when a ColorOcTree prunes, timestamps of OcTreeStamped.
#include "support/backend_test.hpp"
#include "support/octomap_oracle.hpp"
#include "support/octomap_tree_compare.hpp"

#include <octoray/octomap_backend.hpp>

#include <octomap/ColorOcTree.h>
#include <octomap/OcTreeStamped.h>

#include <ctime>
#include <functional>

namespace octoray::test {
namespace {

constexpr double kResolution = 0.2;

const std::vector<Scan>& ouster_scans() {
  static const std::vector<Scan> scans = load_graph_as_graph2tree(test_data_dir() + "/ouster-os1-128/scans.graph");
  return scans;
}

octomap::Pointcloud cloud_of(std::size_t scan, std::size_t stride) {
  return to_pointcloud(ouster_scans()[scan].points_world, stride);
}
octomap::point3d origin_of(std::size_t scan) { return to_point3d(ouster_scans()[scan].origin_world); }

class OctomapBackendTypesTest : public BackendTest {
 protected:
  OctomapBackend accelerator() { return OctomapBackend({GetParam(), 2, -1}); }
};

/// A map of one scan, then colours on every fifth node, inner nodes included (a pruned
/// ColorOcTree node takes its children's average colour only when its own is set).
void prepare_coloured(octomap::ColorOcTree& tree) {
  tree.insertPointCloud(cloud_of(0, 10), origin_of(0), 20.0);
  unsigned i = 0;
  for (auto it = tree.begin_tree(); it != tree.end_tree(); ++it, ++i)
    if (i % 5 == 0) it->setColor(static_cast<uint8_t>(i % 251), static_cast<uint8_t>((3 * i) % 256), 7);
}

TEST_P(OctomapBackendTypesTest, ColorOcTreeLazyKeepsColours) {
  octomap::ColorOcTree expected(kResolution), actual(kResolution);
  prepare_coloured(expected);
  prepare_coloured(actual);
  expected.enableChangeDetection(true);
  actual.enableChangeDetection(true);
  OctomapBackend backend = accelerator();
  for (std::size_t s = 0; s < ouster_scans().size(); ++s) {
    expected.insertPointCloud(cloud_of(s, 12), origin_of(s), 30.0, true);
    backend.insert_point_cloud(actual, cloud_of(s, 12), origin_of(s), 30.0, true);
    expect_same_tree(expected, actual, "lazy, scan " + std::to_string(s));
  }
  expected.updateInnerOccupancy();
  actual.updateInnerOccupancy();
  expect_same_tree(expected, actual, "after updateInnerOccupancy");
  expected.prune();
  actual.prune();
  expect_same_tree(expected, actual, "after prune");
}

TEST_P(OctomapBackendTypesTest, ColorOcTreeWithoutLazyEvalIsRefused) {
  octomap::ColorOcTree tree(kResolution);
  prepare_coloured(tree);
  const std::string before = ot_bytes(tree);
  OctomapBackend backend = accelerator();
  EXPECT_THROW(backend.insert_point_cloud(tree, cloud_of(1, 50), origin_of(1)), std::invalid_argument);
  EXPECT_THROW(backend.insert_point_cloud_rays(tree, cloud_of(1, 50), origin_of(1)), std::invalid_argument);
  EXPECT_TRUE(ot_bytes(tree) == before);
}

void set_all_timestamps(octomap::OcTreeStamped& tree, unsigned from, unsigned to) {
  for (auto it = tree.begin_tree(); it != tree.end_tree(); ++it)
    if (it->getTimestamp() == from) it->setTimestamp(to);
}

using StampedStep = std::function<void(octomap::OcTreeStamped&, bool accelerated)>;

/// OcTreeStamped stamps each updated node with time(NULL): the trees can only be equal
/// when each run stays within one second. The accelerated run's second is renamed to the
/// reference run's; a sequence in which a run crossed a second is started again, so the
/// steps are kept small enough to fit in a second on a loaded machine. (The trees are
/// rebuilt, not copied: OctoMap's tree copy slices derived nodes.)
void expect_same_stamped(const std::vector<StampedStep>& steps) {
  for (int attempt = 0; attempt < 10; ++attempt) {
    octomap::OcTreeStamped expected(kResolution), actual(kResolution);
    for (octomap::OcTreeStamped* tree : {&expected, &actual}) {
      tree->insertPointCloud(cloud_of(0, 30), origin_of(0), 15.0);
      // As if mapped long ago: no node shares a second with the runs below.
      for (auto it = tree->begin_tree(); it != tree->end_tree(); ++it) it->setTimestamp(1000);
      tree->enableChangeDetection(true);
    }
    // A second crossed while one of them was mapped can leave them pruned differently.
    bool ticked = !(expected == actual);
    for (std::size_t i = 0; i < steps.size() && !ticked; ++i) {
      const std::time_t e0 = std::time(nullptr);
      steps[i](expected, false);
      const std::time_t e1 = std::time(nullptr), a0 = std::time(nullptr);
      steps[i](actual, true);
      const std::time_t a1 = std::time(nullptr);
      ticked = e0 != e1 || a0 != a1;
      if (ticked) break;
      set_all_timestamps(actual, static_cast<unsigned>(a0), static_cast<unsigned>(e0));
      expect_same_tree(expected, actual, "step " + std::to_string(i));
    }
    if (!ticked) return;
  }
  FAIL() << "every attempt had a run that crossed a second";
}

TEST_P(OctomapBackendTypesTest, OcTreeStampedTimestamps) {
  OctomapBackend backend = accelerator();
  octomap::OcTreeStamped scratch(kResolution);  // the stage is made here, not in a timed run
  backend.insert_point_cloud(scratch, cloud_of(1, 1000), origin_of(1), 10.0);
  for (bool lazy : {false, true}) {
    expect_same_stamped({[&](octomap::OcTreeStamped& t, bool accelerated) {
      if (accelerated)
        backend.insert_point_cloud(t, cloud_of(1, 400), origin_of(1), 10.0, lazy);
      else
        t.insertPointCloud(cloud_of(1, 400), origin_of(1), 10.0, lazy);
    }});
  }
  expect_same_stamped({[&](octomap::OcTreeStamped& t, bool accelerated) {
    if (accelerated)
      backend.insert_point_cloud_rays(t, cloud_of(2, 4000), origin_of(2));
    else
      t.insertPointCloudRays(cloud_of(2, 4000), origin_of(2));
  }});
}

INSTANTIATE_TEST_SUITE_P(Backends, OctomapBackendTypesTest, ::testing::ValuesIn(all_backends()), backend_name);

}  // namespace
}  // namespace octoray::test
