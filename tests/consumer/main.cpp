// SPDX-License-Identifier: BSD-3-Clause
// Maps one synthetic scan through the installed octoray and writes it as .bt.
#include <octoray/io.hpp>
#include <octoray/mapper.hpp>

#include <cmath>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: octoray_consumer OUT.bt\n";
    return 2;
  }
  // A ring of wall points 3 m around a sensor 1 m above the ground.
  octoray::Scan scan;
  scan.origin_world = Eigen::Vector3f(0.0f, 0.0f, 1.0f);
  for (int i = 0; i < 360; ++i) {
    const float angle_rad = static_cast<float>(i) * 3.14159265f / 180.0f;
    scan.points_world.emplace_back(3.0f * std::cos(angle_rad), 3.0f * std::sin(angle_rad), 1.2f);
  }

  octoray::MapConfig config;
  config.resolution_m = 0.1;
  octoray::Mapper mapper(config, {octoray::Backend::tbb, 2});
  mapper.insert(scan);
  octoray::write_bt(mapper.tree(), argv[1]);

  const auto& stats = mapper.stats();
  std::cout << "consumer: " << stats.rays << " rays, " << stats.voxel_updates << " voxel updates, "
            << mapper.tree().node_count() << " nodes\n";
  return stats.rays == 360 && mapper.tree().node_count() > 0 ? 0 : 1;
}
