// SPDX-License-Identifier: BSD-3-Clause
// `octoray bench`'s runner and report: one row per configuration, every octoray map equal to
// OctoMap's, and a map that differs fails the run (exit 1) and shows in the table.
#include "bench_report.hpp"
#include "bench_runner.hpp"
#include "commands.hpp"

#include <octoray/io.hpp>

#include <gtest/gtest.h>

#include <sstream>

namespace octoray::cli {
namespace {

/// Every 16th point of the bundled Ouster scans: the real geometry, a fraction of the time.
const BenchWorkload& workload() {
  static const BenchWorkload loaded = [] {
    const std::string path = std::string(OCTORAY_TEST_DATA_DIR) + "/ouster-os1-128/scans.graph";
    const auto source = open_scan_source(path);
    std::vector<Scan> scans;
    while (auto scan = source->next()) {
      Scan thinned{scan->origin_world, {}};
      for (std::size_t i = 0; i < scan->points_world.size(); i += 16) thinned.points_world.push_back(scan->points_world[i]);
      scans.push_back(std::move(thinned));
    }
    return make_workload({path}, std::move(scans));
  }();
  return loaded;
}

BenchPlan small_plan() {
  BenchPlan plan;
  plan.resolutions_m = {0.4, 0.2};
  plan.max_range_m = 30.0;
  plan.backends = {Backend::serial, Backend::tbb};
  plan.thread_counts = {1, 2};
  plan.repeats = 2;
  return plan;
}

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST(BenchRunner, EveryConfigurationHasARowAndEqualsOctoMap) {
  const BenchResults results = run_bench(workload(), small_plan());
  // Per resolution: OctoMap, serial, tbb x1, tbb x2.
  ASSERT_EQ(results.rows.size(), 8u);
  for (const BenchRow& row : results.rows) {
    EXPECT_TRUE(row.identical) << row.backend << " x" << row.threads << " at " << row.resolution_m;
    EXPECT_EQ(row.wall_samples_s.size(), 2u);
    EXPECT_EQ(row.points, workload().points);
    EXPECT_GT(row.voxel_updates, 0u);
    EXPECT_GT(row.map_bytes, 0u);
  }
  EXPECT_EQ(results.rows[0].engine, "octomap");
  EXPECT_EQ(results.rows[0].speedup, 1.0);
  EXPECT_LT(results.rows[0].traverse_s, 0.0) << "OctoMap's stages are not split";
  EXPECT_GE(results.rows[1].traverse_s, 0.0);
  EXPECT_EQ(results.rows[3].threads, 2);
  EXPECT_EQ(results.rows[0].nodes, results.rows[1].nodes);
  EXPECT_EQ(bench_exit_code(results), kExitOk);

  std::ostringstream table, json;
  print_bench_table(table, results);
  write_bench_json(json, results);
  EXPECT_EQ(count(table.str(), " reference"), 2u) << table.str();
  EXPECT_EQ(count(table.str(), " yes"), 6u) << table.str();
  EXPECT_NE(table.str().find("without OpenMP"), std::string::npos) << table.str();
  EXPECT_EQ(count(json.str(), "\"engine\": \"octomap\""), 2u) << json.str();
  EXPECT_EQ(count(json.str(), "\"engine\": \"octoray\""), 6u);
  EXPECT_EQ(count(json.str(), "\"identical\": true"), 8u);
  EXPECT_EQ(count(json.str(), "\"traverse_s\": null"), 2u);
}

TEST(BenchRunner, AMapThatDiffersFailsTheRun) {
  BenchPlan plan = small_plan();
  plan.resolutions_m = {0.4};
  plan.repeats = 1;
  // One leaf nudged by the smallest float step: the check must see it.
  plan.alter_map_for_test = [](Octree& tree) {
    NodeRef node = *tree.root();
    while (tree.has_children(node)) {
      int child = 0;
      while (!tree.child_exists(node, child)) ++child;
      node = tree.child(node, child);
    }
    tree.set_log_odds(node, std::nextafter(tree.log_odds(node), 100.0f));
  };
  const BenchResults results = run_bench(workload(), plan);
  ASSERT_EQ(results.rows.size(), 4u);
  EXPECT_TRUE(results.rows[0].identical);
  for (std::size_t i = 1; i < results.rows.size(); ++i) EXPECT_FALSE(results.rows[i].identical);
  EXPECT_EQ(bench_exit_code(results), kExitDiffers);

  std::ostringstream table, json;
  print_bench_table(table, results);
  write_bench_json(json, results);
  EXPECT_EQ(count(table.str(), " NO\n"), 3u) << table.str();
  EXPECT_EQ(count(table.str(), "FAIL: octoray "), 3u) << table.str();
  EXPECT_EQ(count(json.str(), "\"identical\": false"), 3u);
}

}  // namespace
}  // namespace octoray::cli
