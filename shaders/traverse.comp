// SPDX-License-Identifier: BSD-3-Clause
// Stage 1 + 2 on the device: one invocation per point. Reproduces src/core/ray_keys.hpp
// (OctoMap's computeUpdate / computeRayKeys) operation for operation: float where it
// uses float, double where it uses double. Every intermediate is `precise` so that no
// multiply-add is contracted into an FMA; float division goes through double, which
// rounds to the correctly rounded float quotient even where float division is
// approximate. Keys go into an open-addressing table of 64-bit slots.
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_int64 : require
#extension GL_EXT_shader_atomic_int64 : require

#include "common/layout.h"
#include "common/hash_table.glsl"

layout(local_size_x = OCTORAY_LOCAL_SIZE_X) in;

layout(push_constant, std430) uniform PushBlock { TraversePush push; };
layout(std430, binding = 0) readonly buffer Points { float points[]; };
layout(std430, binding = 1) buffer Table { uint64_t slots[]; };
layout(std430, binding = 2) buffer Counters { TraverseCounters counters; };

const int kTreeMaxVal = 32768;
const double kDoubleMax = 1.7976931348623157e308LF;

// Stores one key; a key that finds no slot within max_probes flags an overflow, and the
// host reruns the batch with a bigger table: no key is ever dropped silently.
void insert_key(uint x, uint y, uint z, bool occupied) {
  const uint64_t code = morton_code(x, y, z);
  const uint64_t stored = (code + 1ul) | (occupied ? kSlotOccupied : 0ul);
  uint slot = slot_of(code, push.table_mask);
  for (uint probe = 0u; probe < push.max_probes; ++probe) {
    const uint64_t old = atomicCompSwap(slots[slot], 0ul, stored);
    if (old == 0ul) return;
    if ((old & ~kSlotOccupied) == code + 1ul) {
      if (occupied && (old & kSlotOccupied) == 0ul) atomicOr(slots[slot], kSlotOccupied);
      return;
    }
    slot = (slot + 1u) & push.table_mask;
  }
  atomicOr(counters.overflow, 1u);
}

// coord_to_key: floor(coordinate * (1.0 / resolution)) + 32768, in double.
bool coord_to_key(float coordinate_m, out uint key) {
  precise double scaled = push.inverse_resolution * double(coordinate_m);
  key = 0u;
  if (!(scaled >= -32768.0LF && scaled < 32768.0LF)) return false;
  key = uint(int(floor(scaled)) + kTreeMaxVal);
  return true;
}

bool point_to_key(vec3 p, out uint key[3]) {
  bool inside = coord_to_key(p.x, key[0]);
  inside = coord_to_key(p.y, key[1]) && inside;
  inside = coord_to_key(p.z, key[2]) && inside;
  return inside;
}

// octomath::Vector3::norm(): the squares summed in float, the root taken in double.
double octomap_norm(vec3 v) {
  precise float squared = v.x * v.x + v.y * v.y + v.z * v.z;
  return sqrt(double(squared));
}

float float_div(float a, float b) {
  precise double quotient = double(a) / double(b);
  return float(quotient);
}

vec3 float_div(vec3 v, float s) { return vec3(float_div(v.x, s), float_div(v.y, s), float_div(v.z, s)); }

// computeRayKeys: emits the free keys of the ray, origin voxel first; false when the
// origin or the end lies outside the key range (the whole ray is then dropped).
bool compute_ray_keys(vec3 origin, vec3 end, inout uint steps) {
  uint current[3];
  uint target[3];
  if (!point_to_key(origin, current) || !point_to_key(end, target)) return false;
  if (current[0] == target[0] && current[1] == target[1] && current[2] == target[2]) return true;
  insert_key(current[0], current[1], current[2], false);
  ++steps;

  precise vec3 direction = end - origin;
  precise float length = float(octomap_norm(direction));
  direction = float_div(direction, length);

  int step[3];
  precise double t_max[3];
  precise double t_delta[3];
  for (int i = 0; i < 3; ++i) {
    step[i] = direction[i] > 0.0 ? 1 : (direction[i] < 0.0 ? -1 : 0);
    if (step[i] != 0) {
      precise double voxel_border = (double(int(current[i]) - kTreeMaxVal) + 0.5LF) * push.resolution_m;
      precise float half_voxel = float(double(step[i]) * push.resolution_m * 0.5LF);
      voxel_border += double(half_voxel);
      t_max[i] = (voxel_border - double(origin[i])) / double(direction[i]);
      t_delta[i] = push.resolution_m / double(abs(direction[i]));
    } else {
      t_max[i] = kDoubleMax;
      t_delta[i] = kDoubleMax;
    }
  }

  while (true) {
    int dim;
    if (t_max[0] < t_max[1]) dim = t_max[0] < t_max[2] ? 0 : 2;
    else dim = t_max[1] < t_max[2] ? 1 : 2;
    current[dim] = (current[dim] + uint(step[dim])) & 0xFFFFu;
    t_max[dim] += t_delta[dim];
    if (current[0] == target[0] && current[1] == target[1] && current[2] == target[2]) return true;
    // Rounding can carry the walk past the end voxel: stop once beyond the ray's length.
    if (min(min(t_max[0], t_max[1]), t_max[2]) > double(length)) return true;
    insert_key(current[0], current[1], current[2], false);
    ++steps;
  }
  return true;
}

void main() {
  const uint index = gl_GlobalInvocationID.x;
  // A batch that already overflowed is rerun; stop spending time on it.
  if (index >= push.point_count || counters.overflow != 0u) return;
  const vec3 origin = vec3(push.origin_x, push.origin_y, push.origin_z);
  const vec3 point = vec3(points[3u * index], points[3u * index + 1u], points[3u * index + 2u]);
  if (any(isnan(point)) || any(isinf(point))) {
    atomicAdd(counters.non_finite_points, 1u);
    return;
  }

  uint steps = 0u;
  bool traced;
  precise vec3 offset = point - origin;
  if (push.max_range_m < 0.0LF || octomap_norm(offset) <= push.max_range_m) {
    traced = compute_ray_keys(origin, point, steps);
    uint key[3];
    if (point_to_key(point, key)) insert_key(key[0], key[1], key[2], true);
  } else {
    // Vector3::normalized(), then the end point cut at max range; its voxel is not updated.
    precise vec3 direction = offset;
    const double norm = octomap_norm(offset);
    if (norm > 0.0LF) direction = float_div(offset, float(norm));
    precise vec3 new_end = origin + direction * float(push.max_range_m);
    traced = compute_ray_keys(origin, new_end, steps);
  }
  atomicAdd(counters.rays, 1u);
  if (!traced) atomicAdd(counters.dropped_rays, 1u);
  if (steps != 0u) atomicAdd(counters.ray_steps, uint64_t(steps));
}
