// SPDX-License-Identifier: BSD-3-Clause
// Structures of cast_rays.comp shared with the host (src/vulkan/vulkan_ray_caster.cpp),
// compiled as C++ and as GLSL 450 (std430) like layout.h: largest members first, no vec3.
#ifndef OCTORAY_SHADERS_COMMON_CAST_LAYOUT_H
#define OCTORAY_SHADERS_COMMON_CAST_LAYOUT_H

#ifdef __cplusplus
#include <cstdint>
namespace octoray::gpu {
using uint = std::uint32_t;
#endif

#define OCTORAY_CAST_LOCAL_SIZE_X 64
// cast_rays.comp: rays first cast in this dispatch, or casts resumed from saved states.
#define OCTORAY_CAST_START 0u
#define OCTORAY_CAST_RESUME 1u
// CastResult::flags
#define OCTORAY_CAST_HIT 1u
#define OCTORAY_CAST_HAS_END 2u

/// Push constants of cast_rays.comp: one batch of rays against the uploaded ClassGrid.
struct CastPush {
  double resolution_m;
  double inverse_resolution;  // 1.0 / resolution_m, as OctoMap multiplies by it
  double max_range_m;         // <= 0: unlimited
  uint grid_min[3];           // the grid's corner in bricks (key >> 3)
  uint grid_size[3];          // bricks along each axis
  uint ignore_unknown;        // 1: unknown voxels are walked through
  uint mode;                  // OCTORAY_CAST_START: item i is ray i; RESUME: state i
  uint item_count;            // rays or states of this dispatch
  uint step_budget;           // voxel steps per invocation before the cast is saved
  uint states_in;             // first CastState read (RESUME)
  uint states_out;            // first CastState written for casts that ran out of budget
};

/// A cast suspended after `step_budget` steps: where castRay's loop stands. Resuming it
/// bit for bit gives what one long loop gives (lavapipe ends a shader after 65535 loop
/// iterations, and a cast through unknown space to the key range's edge takes more).
struct CastState {
  double t_max[3];
  uint key[3];
  uint ray_index;  // within the batch
};

/// castRay's answer for one ray: OCTORAY_CAST_* flags and the end voxel's key.
struct CastResult {
  uint flags;
  uint key[3];
};

/// Written by the shader: casts saved to CastStates by the last dispatch.
struct CastCounters {
  uint suspended;
};

#ifdef __cplusplus
}  // namespace octoray::gpu
#endif

#endif  // OCTORAY_SHADERS_COMMON_CAST_LAYOUT_H
