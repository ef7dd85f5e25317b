// SPDX-License-Identifier: BSD-3-Clause
#include "bench_data.hpp"

#include <octoray/io.hpp>
#include <octoray/mapper.hpp>

#include <malloc.h>

namespace octoray::bench {

const std::vector<Scan>& ouster_scans() {
  static const std::vector<Scan> scans = [] {
    std::vector<Scan> result;
    const auto source = open_scan_source(std::string(OCTORAY_BENCH_DATA_DIR) + "/ouster-os1-128/scans.graph");
    while (auto scan = source->next()) result.push_back(std::move(*scan));
    return result;
  }();
  return scans;
}

std::size_t heap_bytes_in_use() {
  const struct mallinfo2 info = mallinfo2();
  return info.uordblks + info.hblkhd;  // small chunks plus blocks malloc maps directly
}

MapConfig config_at(double resolution_m, double max_range_m) {
  MapConfig config;
  config.resolution_m = resolution_m;
  config.max_range_m = max_range_m;
  return config;
}

const Octree& ouster_map_10cm() {
  static const Octree tree = [] {
    Mapper mapper(config_at(0.1, 30.0), MapperOptions{Backend::tbb, 0});
    for (const Scan& scan : ouster_scans()) mapper.insert(scan);
    return mapper.tree();
  }();
  return tree;
}

}  // namespace octoray::bench
