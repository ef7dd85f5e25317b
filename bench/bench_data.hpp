// SPDX-License-Identifier: BSD-3-Clause
// Scans and measurements shared by the benchmarks.
#pragma once

#include <octoray/config.hpp>
#include <octoray/octree.hpp>
#include <octoray/scan.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace octoray::bench {

/// The bundled Ouster scans, posed as graph2tree poses them (the library's .graph reader).
const std::vector<Scan>& ouster_scans();

/// Bytes currently allocated through malloc (mallinfo2), to measure a map's heap.
std::size_t heap_bytes_in_use();

MapConfig config_at(double resolution_m, double max_range_m);

/// The Ouster scans mapped once per process (tbb, all cores) at 0.1 m with 30 m max range:
/// the map the conversion and ray-casting benchmarks work on.
const Octree& ouster_map_10cm();

}  // namespace octoray::bench
