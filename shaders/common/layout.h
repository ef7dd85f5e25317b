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
  uint point_count;
  uint table_mask;  // slot count - 1 (a power of two)
  uint max_probes;  // a key finding no free slot within this many probes is an overflow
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
  uint overflow;              // per-table from here on; non-zero: a key found no slot
  uint output_count;          // entries written by compact.comp
};

#ifdef __cplusplus
}  // namespace octoray::gpu
#endif

#endif  // OCTORAY_SHADERS_COMMON_LAYOUT_H
