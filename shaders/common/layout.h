// SPDX-License-Identifier: BSD-3-Clause
// Structures shared by the C++ host and the GLSL compute shaders. The same text is
// compiled as C++ and as GLSL 450 (std430), so members are ordered largest first and
// use no vec3: natural C++ alignment then equals std430's. tests/vulkan_layout_test.cpp
// checks the offsets against the SPIR-V the shaders were compiled to.
#ifndef OCTORAY_SHADERS_COMMON_LAYOUT_H
#define OCTORAY_SHADERS_COMMON_LAYOUT_H

#ifdef __cplusplus
#include <cstdint>
namespace octoray::gpu {
using uint = std::uint32_t;
using uint64_t = std::uint64_t;
#endif

#define OCTORAY_LOCAL_SIZE_X 64
// traverse.comp: points first traced in this dispatch, or rays resumed from saved states.
#define OCTORAY_TRAVERSE_START 0u
#define OCTORAY_TRAVERSE_RESUME 1u
// Bit 63 of a hash-table slot: the voxel was an end point (occupied wins over free).
#define OCTORAY_SLOT_OCCUPIED_BIT 63

/// Push constants of traverse.comp: one batch of points of one scan.
struct TraversePush {
  double resolution_m;
  double inverse_resolution;  // 1.0 / resolution_m, as OctoMap multiplies by it
  double max_range_m;         // negative: unlimited
  float origin_x;
  float origin_y;
  float origin_z;
  uint table_mask;  // slot count - 1 (a power of two)
  uint max_probes;  // a key finding no free slot within this many probes is an overflow
  uint mode;        // OCTORAY_TRAVERSE_START: item i is point i; RESUME: state i
  uint item_count;  // points or states of this dispatch
  uint step_budget;  // voxel steps per invocation before the ray's walk is saved
  uint states_in;   // first RayState read (RESUME), in RayState units
  uint states_out;  // first RayState written for rays that ran out of budget
};

/// A ray whose walk is suspended after `step_budget` steps: where OctoMap's loop stands.
/// Saving it bit for bit and going on later gives the same keys as one long loop (and
/// keeps software drivers that cap loop iterations, like lavapipe, exact).
struct RayState {
  double t_max[3];
  uint key[3];
  uint point_index;  // within the batch
};

/// Push constants of compact.comp.
struct CompactPush {
  uint table_mask;
  uint invocation_count;  // grid-stride: each invocation visits slots i, i + count, ...
};

/// Counters written by the shaders. The per-batch part (ray statistics) is cleared
/// before every batch, the per-table part when the table is cleared.
struct TraverseCounters {
  uint64_t ray_steps;         // free keys emitted, duplicates included
  uint rays;                  // finite points traced
  uint dropped_rays;          // origin or end outside the key range
  uint non_finite_points;     // NaN/Inf points, skipped
  uint suspended;             // per dispatch: rays saved to RayStates by this dispatch
  uint overflow;              // per-table from here on; non-zero: a key found no slot
  uint output_count;          // entries written by compact.comp
};

#ifdef __cplusplus
}  // namespace octoray::gpu
#endif

#endif  // OCTORAY_SHADERS_COMMON_LAYOUT_H
