// SPDX-License-Identifier: BSD-3-Clause
// An OctoMap program as users have them: maps a .graph into an OcTree and writes it as .ot.
// Built twice: as is, and with OCTORAY_ACCELERATED, where the insert call is octoray's;
// nothing else differs, and the two .ot files must be the same bytes.
#include <octomap/OcTree.h>
#include <octomap/ScanGraph.h>

#ifdef OCTORAY_ACCELERATED
#include <octoray/octomap_backend.hpp>
#endif

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: octomap_program SCANS.graph OUT.ot\n";
    return 2;
  }
  octomap::ScanGraph graph;
  if (!graph.readBinary(argv[1])) return 1;
  octomap::OcTree tree(0.2);
  tree.setClampingThresMax(0.9);
#ifdef OCTORAY_ACCELERATED
  octoray::OctomapBackend accelerator({octoray::Backend::tbb, 2});
#endif
  for (octomap::ScanNode* node : graph) {
    const octomap::point3d sensor_origin(0.0f, 0.0f, 0.0f);
#ifdef OCTORAY_ACCELERATED
    accelerator.insert_point_cloud(tree, *node->scan, sensor_origin, node->pose, 15.0);
#else
    tree.insertPointCloud(*node->scan, sensor_origin, node->pose, 15.0);
#endif
  }
  std::cout << "octomap_program: " << tree.size() << " nodes\n";
  return tree.write(argv[2]) ? 0 : 1;
}
