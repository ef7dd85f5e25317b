// SPDX-License-Identifier: BSD-3-Clause
// The AVX-512 lanes, for ray_lanes.cpp's dispatch.
#pragma once

#include "core/key_collector.hpp"
#include "core/update_stage.hpp"

#include <span>

namespace octoray::detail {

/// trace_points without a bounding box, eight rays a step in 512-bit AVX-512 F/DQ/BW
/// registers; the CPU must have them.
void trace_avx512(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points,
                  const TraversalParams& params, KeyCollector& collector, RayCounters& counters);

}  // namespace octoray::detail
