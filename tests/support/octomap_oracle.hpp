// SPDX-License-Identifier: BSD-3-Clause
// The reference: what the installed liboctomap builds and writes for the same scans.
#pragma once

#include <octoray/config.hpp>
#include <octoray/scan.hpp>

#include <octomap/OcTree.h>

#include <memory>
#include <string>
#include <vector>

namespace octoray::test {

/// An OcTree with graph2tree's parameters taken from `config`.
std::unique_ptr<octomap::OcTree> make_octomap_tree(const MapConfig& config);

/// octomap's insertPointCloud(cloud, origin, max_range, lazy_eval=false, discretize=false).
void octomap_insert(octomap::OcTree& tree, const Scan& scan, double max_range_m);

/// Builds the reference tree for `scans`.
std::unique_ptr<octomap::OcTree> octomap_map(const std::vector<Scan>& scans, const MapConfig& config);

/// The bytes OcTree::write (.ot) and writeBinary (.bt, on a copy) produce.
std::string octomap_ot_bytes(const octomap::OcTree& tree);
std::string octomap_bt_bytes(const octomap::OcTree& tree);

std::string read_file_bytes(const std::string& path);

}  // namespace octoray::test

namespace octoray::test {

/// Scans of an OctoMap .graph, posed exactly as graph2tree poses them.
std::vector<Scan> load_graph_as_graph2tree(const std::string& path);

/// Folder of the bundled test data (tests/data).
std::string test_data_dir();

}  // namespace octoray::test
