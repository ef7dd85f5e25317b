// SPDX-License-Identifier: BSD-3-Clause
// RayCaster on every backend equals Octree::cast_ray (itself checked against liboctomap's
// castRay in ray_cast_test) on the Ouster map at 0.2 m, for ordinary and hostile rays:
// the vulkan backend on its device (lavapipe here) under the validation layer, with
// batches and suspended casts forced by small limits. A build or machine without Vulkan
// refuses the vulkan backend with a reason.
#include "support/query_scene.hpp"
#include "support/vulkan_validation.hpp"

#ifdef OCTORAY_HAVE_VULKAN
#include "core/class_grid.hpp"
#include "core/octree_storage.hpp"
#include "vulkan/vulkan_ray_caster.hpp"
#endif

#include <octoray/backend.hpp>
#include <octoray/config.hpp>

#include <gtest/gtest.h>

namespace octoray {
namespace {

void expect_each_as_cast_ray(const Octree& tree, const std::vector<Ray>& rays, const std::vector<RayHit>& hits,
                             bool ignore_unknown, double max_range_m) {
  ASSERT_EQ(hits.size(), rays.size());
  std::size_t hit_count = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const RayHit expected = tree.cast_ray(rays[i].origin_m, rays[i].direction, ignore_unknown, max_range_m);
    ASSERT_TRUE(test::same_hit(hits[i], expected))
        << "ray " << i << " ignore_unknown " << ignore_unknown << " max_range " << max_range_m;
    hit_count += expected.hit;
  }
  EXPECT_GT(hit_count, 0u);  // both answers occur, or the comparison proves little
  EXPECT_LT(hit_count, rays.size());
}

class VulkanRayCastTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!backend_available(Backend::vulkan)) GTEST_SKIP() << backend_unavailable_reason(Backend::vulkan);
    validation_.start();
  }
  void TearDown() override { validation_.expect_no_messages(); }

  test::VulkanValidation validation_;
};

TEST_F(VulkanRayCastTest, HostileRaysOnTheOusterMapAsCastRay) {
  const Octree& tree = test::ouster_tree();
  const auto rays = test::hostile_rays(0.2, 3000);
  RayCaster caster(RayCasterOptions{Backend::vulkan, 0, -1});
  EXPECT_EQ(caster.backend(), Backend::vulkan);
  caster.assume_unchanged(tree);
  std::vector<RayHit> hits;
  // Unlimited range through unknown space is SmallBatchesAndStepBudgetsResumeExactly's.
  for (const auto& [ignore_unknown, max_range_m] :
       std::vector<std::pair<bool, double>>{{false, -1.0}, {false, 0.0}, {false, 5.0}, {false, 30.0}, {true, 7.3},
                                            {true, 30.0}}) {
    caster.cast(tree, rays, ignore_unknown, max_range_m, hits);
    expect_each_as_cast_ray(tree, rays, hits, ignore_unknown, max_range_m);
  }
}

TEST_F(VulkanRayCastTest, TreeNotPromisedUnchangedIsUploadedEachBatch) {
  // Two trees through one caster: each batch casts on the grid of its own tree.
  const Octree& tree = test::ouster_tree();
  Octree changed = tree;
  changed.update_node(test::ouster_scans()[0].origin_world.cast<double>() + Eigen::Vector3d(1.0, 0.0, 0.0), true);
  const auto rays = test::hostile_rays(0.2, 500);
  RayCaster caster(RayCasterOptions{Backend::vulkan, 0, -1});
  caster.assume_unchanged(tree);
  std::vector<RayHit> hits;
  for (const Octree* t : std::vector<const Octree*>{&tree, &changed, &tree, &changed}) {
    caster.cast(*t, rays, false, 30.0, hits);
    expect_each_as_cast_ray(*t, rays, hits, false, 30.0);
  }
  // An empty tree: every origin is unknown.
  const Octree empty(0.2, tree.params());
  caster.cast(empty, rays, false, -1.0, hits);
  for (std::size_t i = 0; i < rays.size(); ++i)
    ASSERT_TRUE(test::same_hit(hits[i], empty.cast_ray(rays[i].origin_m, rays[i].direction, false, -1.0))) << i;
}

#ifdef OCTORAY_HAVE_VULKAN
TEST_F(VulkanRayCastTest, SmallBatchesAndStepBudgetsResumeExactly) {
  // Batches of 257 rays, casts suspended every few steps (each resume must go on bit for
  // bit), and casts through unknown space to the key range's edge (tens of thousands of
  // steps, resumed every 4096).
  const Octree& tree = test::ouster_tree();
  const auto grid = detail::ClassGrid::build(detail::OctreeAccess::storage(tree), tree.params().occupied,
                                             std::size_t{1} << 26);
  ASSERT_TRUE(grid);
  const auto rays = test::hostile_rays(0.2, 300);
  std::vector<RayHit> hits;
  for (const uint32_t budget : {1u, 5u}) {
    auto caster = detail::make_vulkan_ray_caster(-1, detail::VulkanCastLimits{257, budget});
    caster->load(*grid);
    caster->cast(tree.resolution_m(), rays, false, 12.0, hits);
    expect_each_as_cast_ray(tree, rays, hits, false, 12.0);
  }
  const auto to_the_edge = test::hostile_rays(0.2, 0);
  auto caster = detail::make_vulkan_ray_caster(-1, detail::VulkanCastLimits{257, 4096});
  caster->load(*grid);
  caster->cast(tree.resolution_m(), to_the_edge, true, -1.0, hits);
  expect_each_as_cast_ray(tree, to_the_edge, hits, true, -1.0);
}
#endif

TEST_F(VulkanRayCastTest, NoSuchDeviceIsRefusedByNumber) {
  try {
    RayCaster caster(RayCasterOptions{Backend::vulkan, 0, 99});
    FAIL() << "device 99 accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("no Vulkan device 99"), std::string::npos) << error.what();
  }
}

TEST(RayCasterBackends, SerialAndTbbAsCastRayAndVulkanRefusedWhereUnavailable) {
  const Octree& tree = test::ouster_tree();
  const auto rays = test::hostile_rays(0.2, 300);
  for (const Backend backend : {Backend::serial, Backend::tbb}) {
    RayCaster caster(RayCasterOptions{backend, 2, -1});
    EXPECT_EQ(caster.backend(), backend);
    EXPECT_EQ(caster.threads(), backend == Backend::serial ? 1 : 2);
    std::vector<RayHit> hits;
    caster.cast(tree, rays, true, 30.0, hits);
    expect_each_as_cast_ray(tree, rays, hits, true, 30.0);
  }
  EXPECT_THROW(RayCaster(RayCasterOptions{Backend::tbb, -1, -1}), InvalidConfig);
  EXPECT_THROW(RayCaster(RayCasterOptions{Backend::vulkan, 0, -2}), InvalidConfig);
  if (backend_available(Backend::vulkan)) return;
  try {
    RayCaster caster(RayCasterOptions{Backend::vulkan, 0, -1});
    FAIL() << "vulkan accepted where it is unavailable";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("backend 'vulkan' is not available: "), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace octoray
