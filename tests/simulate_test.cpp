// SPDX-License-Identifier: BSD-3-Clause
// The LiDAR simulator: deterministic bytes for a seed, poses in free space, points on the
// world's surfaces, and a .graph that OctoMap's ScanGraph and graph2tree read.
#include "support/scratch_dir.hpp"

#include <octoray/io.hpp>
#include <octoray/mapper.hpp>
#include <octoray/simulate.hpp>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <octomap/ScanGraph.h>
#include <tbb/global_control.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

namespace octoray {
namespace {

constexpr double kRoomResolution_m = 0.1;

/// A room 8 x 4 m with walls and a floor but no ceiling, mapped from inside by OctoMap so its
/// interior is known free: beams upward leave it and miss.
Octree open_room() {
  octomap::OcTree room(kRoomResolution_m);
  octomap::Pointcloud cloud;
  for (double a = -4.0; a <= 4.0; a += 0.05)
    for (double z = 0.0; z <= 2.5; z += 0.05) {
      cloud.push_back(a, -2.0, z), cloud.push_back(a, 2.0, z);
      if (std::abs(a) <= 2.0) cloud.push_back(-4.0, a, z), cloud.push_back(4.0, a, z);
    }
  for (double x = -4.0; x <= 4.0; x += 0.05)
    for (double y = -2.0; y <= 2.0; y += 0.05) cloud.push_back(x, y, -0.05);
  for (double x : {-2.0, 0.0, 2.0}) room.insertPointCloud(cloud, octomap::point3d(x, 0.0, 1.2));
  return Octree::from_octomap(room);
}

LidarModel small_lidar() {
  LidarModel model;
  model.beams = 16;
  model.azimuths = 180;
  model.fov_min_deg = -30.0;
  model.fov_max_deg = 30.0;
  model.max_range_m = 12.0;
  model.range_noise_m = 0.02;
  return model;
}

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string simulate_bytes(const Octree& world, const LidarModel& model, uint64_t seed,
                           const std::filesystem::path& output) {
  LidarSimulator simulator(world, model, seed);
  TrajectoryOptions path;
  path.scans = 4;
  path.grid_step_m = 0.25;
  path.clearance_m = 0.3;
  simulate_to_graph(simulator, simulator.plan_trajectory(path), output);
  return file_bytes(output);
}

TEST(Simulate, SameSeedSameBytesOnAnyThreadCount) {
  const Octree world = open_room();
  test::ScratchDir dir;
  const std::string first = simulate_bytes(world, small_lidar(), 7, dir / "a.graph");
  std::string single_thread;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    single_thread = simulate_bytes(world, small_lidar(), 7, dir / "b.graph");
  }
  const std::string other_seed = simulate_bytes(world, small_lidar(), 8, dir / "c.graph");
  ASSERT_GT(first.size(), 1000u);
  EXPECT_EQ(first, single_thread);
  EXPECT_NE(first, other_seed);  // the noise differs
}

TEST(Simulate, PosesAreFreeAndPointsLieOnTheRoom) {
  const Octree world = open_room();
  LidarModel model = small_lidar();
  model.range_noise_m = 0.0;
  LidarSimulator simulator(world, model, 1);
  TrajectoryOptions path;
  path.scans = 5;
  path.grid_step_m = 0.25;
  path.clearance_m = 0.3;
  const std::vector<SensorPose> poses = simulator.plan_trajectory(path);
  ASSERT_EQ(poses.size(), 5u);
  EXPECT_GT((poses.front().position_m - poses.back().position_m).norm(), 4.0) << "the path should span the room";
  for (const SensorPose& pose : poses) {
    EXPECT_TRUE(simulator.is_free(pose.position_m, 0.0));
    const SimulatedScan scan = simulator.scan(pose);
    EXPECT_GT(scan.misses, 0u);  // beams above the walls leave the open room
    EXPECT_EQ(scan.points_sensor.size() + scan.misses, scan.beams_cast);
    const octomath::Pose6D T(pose.position_m.x(), pose.position_m.y(), pose.position_m.z(), pose.roll_rad,
                             pose.pitch_rad, pose.yaw_rad);
    for (const Eigen::Vector3f& p : scan.points_sensor) {
      const octomap::point3d w = T.transform(octomap::point3d(p.x(), p.y(), p.z()));
      // On a wall face or the floor's top face, one voxel of slack.
      const bool on_wall = std::abs(w.x()) > 3.8 || std::abs(w.y()) > 1.8;
      const bool on_floor = w.z() < 0.1;
      EXPECT_TRUE(on_wall || on_floor) << w;
    }
  }
}

TEST(Simulate, MissesCanBePlacedJustPastMaxRange) {
  const Octree world = open_room();
  LidarModel model = small_lidar();
  model.misses = MissPolicy::beyond_max_range;
  LidarSimulator simulator(world, model, 1);
  const SimulatedScan scan = simulator.scan(SensorPose{Eigen::Vector3d(0.0, 0.0, 1.2)});
  ASSERT_GT(scan.misses, 0u);
  EXPECT_EQ(scan.points_sensor.size(), scan.beams_cast);
  std::size_t far = 0;
  for (const Eigen::Vector3f& p : scan.points_sensor)
    if (std::abs(p.norm() - (model.max_range_m + kMissBeyondMaxRange_m)) < 1e-4) ++far;
  EXPECT_EQ(far, scan.misses);
}

TEST(Simulate, GraphIsReadByScanGraphAndGraph2treeAsByOctoray) {
  const Octree world = open_room();
  test::ScratchDir dir;
  const auto graph = dir / "room.graph";
  simulate_bytes(world, small_lidar(), 3, graph);

  octomap::ScanGraph scan_graph;
  ASSERT_TRUE(scan_graph.readBinary(graph.string()));
  EXPECT_EQ(scan_graph.size(), 4u);
  EXPECT_EQ(scan_graph.edges_end() - scan_graph.edges_begin(), 3);

  if (std::string(OCTORAY_GRAPH2TREE).empty()) GTEST_SKIP() << "graph2tree not found";
  const auto expected = dir / "graph2tree.bt";
  const std::string command = std::string(OCTORAY_GRAPH2TREE) + " -i " + graph.string() + " -o " +
                              expected.string() + " -res 0.1 > " + (dir / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << file_bytes(dir / "log.txt");

  MapConfig config;
  config.resolution_m = 0.1;
  Mapper mapper(config, MapperOptions{Backend::serial});
  const auto source = open_scan_source(graph);
  while (auto scan = source->next()) mapper.insert(*scan);
  write_bt(mapper.tree(), dir / "octoray.bt");
  EXPECT_EQ(file_bytes(dir / "octoray.bt"), file_bytes(expected));
}

TEST(Simulate, TrajectoryFileErrorsNameTheLine) {
  test::ScratchDir dir;
  const auto good = dir.write("good.txt", "# x y z roll pitch yaw\n1 2 1.2 0 0 0.5\n\n-1 0 1.2 0 0 0\n");
  const std::vector<SensorPose> poses = read_trajectory(good);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].position_m, Eigen::Vector3d(1, 2, 1.2));
  EXPECT_EQ(poses[0].yaw_rad, 0.5);

  const auto bad = dir.write("bad.txt", "1 2 1.2 0 0 0\n1 2 x 0 0 0\n");
  try {
    read_trajectory(bad);
    FAIL() << "expected an IoError";
  } catch (const IoError& error) {
    EXPECT_NE(std::string(error.what()).find("bad.txt:2:"), std::string::npos) << error.what();
  }
  EXPECT_THROW(read_trajectory(dir.write("short.txt", "1 2 3\n")), IoError);
  EXPECT_THROW(read_trajectory(dir.write("empty.txt", "# nothing\n")), IoError);
}

}  // namespace
}  // namespace octoray
