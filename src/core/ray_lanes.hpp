// SPDX-License-Identifier: BSD-3-Clause
// Stage 1 with four rays walked side by side in AVX2 lanes. Each lane does the serial
// specification's arithmetic (start_ray, then walk_ray's steps in the same double
// operations), so every ray gives the same keys; only the order in which keys of different
// rays reach the collector changes, and the collector's sets do not depend on it.
#pragma once

#include "core/key_collector.hpp"
#include "core/update_stage.hpp"

#include <span>

namespace octoray::detail {

/// Whether this CPU runs the AVX2 walk (otherwise trace_points_in_lanes runs trace_points).
bool ray_lanes_available();

/// The lanes' instruction sets: AVX2 (four rays a step) and AVX-512 F/DQ/BW (eight).
enum class LaneIsa { avx2, avx512 };

/// Whether this CPU runs the lanes of `isa`.
bool lane_isa_available(LaneIsa isa);

/// trace_points_in_lanes with the lanes of `isa` (the CPU must have it) and no bounding
/// box: for tests that check each instruction set's lanes on one machine.
void trace_points_with_isa(LaneIsa isa, const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points,
                           const TraversalParams& params, KeyCollector& collector, RayCounters& counters);

/// trace_points, the same keys and counters, with the rays' walks in AVX-512 or AVX2 lanes,
/// whichever the CPU has.
void trace_points_in_lanes(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points,
                           const TraversalParams& params, KeyCollector& collector, RayCounters& counters);

}  // namespace octoray::detail
