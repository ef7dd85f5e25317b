// SPDX-License-Identifier: BSD-3-Clause
// Stage 1 + 2 on the device: one invocation per point. Reproduces src/core/ray_keys.hpp
// (OctoMap's computeUpdate / computeRayKeys) operation for operation: float where it
// uses float, double where it uses double. Every intermediate is `precise` so that no
// multiply-add is contracted into an FMA; float division goes through double, which
// rounds to the correctly rounded float quotient even where float division is
// approximate. Keys go into an open-addressing table of 64-bit slots. A ray longer than
// step_budget is saved as a RayState and resumed by the next dispatch.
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
layout(std430, binding = 3) buffer States { RayState states[]; };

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

// computeUpdate's end point: the point itself, whose voxel is then occupied, or for a
// point beyond max range the point at max range along the ray, whose voxel is not updated.
vec3 ray_end(vec3 origin, vec3 point, out bool occupied_end) {
  precise vec3 offset = point - origin;
  occupied_end = push.max_range_m < 0.0LF || octomap_norm(offset) <= push.max_range_m;
  if (occupied_end) return point;
  // Vector3::normalized(), then origin + direction * (float)maxrange.
  precise vec3 direction = offset;
  const double norm = octomap_norm(offset);
  if (norm > 0.0LF) direction = float_div(offset, float(norm));
  precise vec3 new_end = origin + direction * float(push.max_range_m);
  return new_end;
}

const uint kRayDropped = 0u;  // origin or end outside the key range: no free keys
const uint kRayEmpty = 1u;    // origin voxel == end voxel
const uint kRayWalks = 2u;

// computeRayKeys up to its loop: keys, direction, the first tMax and tDelta.
uint ray_setup(vec3 origin, vec3 end, out uint current[3], out uint target[3], out int step[3],
               out double t_max[3], out double t_delta[3], out float length) {
  for (int i = 0; i < 3; ++i) {
    step[i] = 0;
    t_max[i] = kDoubleMax;
    t_delta[i] = kDoubleMax;
  }
  length = 0.0;
  if (!point_to_key(origin, current) || !point_to_key(end, target)) return kRayDropped;
  if (current[0] == target[0] && current[1] == target[1] && current[2] == target[2]) return kRayEmpty;

  precise vec3 direction = end - origin;
  precise float norm = float(octomap_norm(direction));
  length = norm;
  direction = float_div(direction, norm);
  for (int i = 0; i < 3; ++i) {
    step[i] = direction[i] > 0.0 ? 1 : (direction[i] < 0.0 ? -1 : 0);
    if (step[i] != 0) {
      precise double voxel_border = (double(int(current[i]) - kTreeMaxVal) + 0.5LF) * push.resolution_m;
      precise float half_voxel = float(double(step[i]) * push.resolution_m * 0.5LF);
      voxel_border += double(half_voxel);
      precise double first = (voxel_border - double(origin[i])) / double(direction[i]);
      precise double delta = push.resolution_m / double(abs(direction[i]));
      t_max[i] = first;
      t_delta[i] = delta;
    }
  }
  return kRayWalks;
}

// computeRayKeys' loop for at most step_budget steps; true when the ray ended.
bool walk(inout uint current[3], uint target[3], int step[3], inout double t_max[3], double t_delta[3],
          float length, inout uint steps) {
  for (uint n = 0u; n < push.step_budget; ++n) {
    int dim;
    if (t_max[0] < t_max[1]) dim = t_max[0] < t_max[2] ? 0 : 2;
    else dim = t_max[1] < t_max[2] ? 1 : 2;
    current[dim] = (current[dim] + uint(step[dim])) & 0xFFFFu;
    precise double advanced = t_max[dim] + t_delta[dim];
    t_max[dim] = advanced;
    if (current[0] == target[0] && current[1] == target[1] && current[2] == target[2]) return true;
    // Rounding can carry the walk past the end voxel: stop once beyond the ray's length.
    if (min(min(t_max[0], t_max[1]), t_max[2]) > double(length)) return true;
    insert_key(current[0], current[1], current[2], false);
    ++steps;
  }
  return false;
}

void main() {
  const uint item = gl_GlobalInvocationID.x;
  // A batch that already overflowed is rerun; stop spending time on it.
  if (item >= push.item_count || counters.overflow != 0u) return;
  const bool resume = push.mode == OCTORAY_TRAVERSE_RESUME;
  const uint index = resume ? states[push.states_in + item].point_index : item;
  const vec3 origin = vec3(push.origin_x, push.origin_y, push.origin_z);
  const vec3 point = vec3(points[3u * index], points[3u * index + 1u], points[3u * index + 2u]);
  if (any(isnan(point)) || any(isinf(point))) {
    atomicAdd(counters.non_finite_points, 1u);
    return;
  }

  bool occupied_end;
  const vec3 end = ray_end(origin, point, occupied_end);
  uint current[3], target[3];
  int step[3];
  double t_max[3], t_delta[3];
  float length;
  // Recomputed on resume too: the same arithmetic gives the same target, steps and deltas.
  const uint setup = ray_setup(origin, end, current, target, step, t_max, t_delta, length);
  uint steps = 0u;
  if (resume) {
    current = states[push.states_in + item].key;
    t_max = states[push.states_in + item].t_max;
  } else {
    atomicAdd(counters.rays, 1u);
    if (setup == kRayDropped) atomicAdd(counters.dropped_rays, 1u);
    if (setup == kRayWalks) {
      insert_key(current[0], current[1], current[2], false);  // the origin voxel comes first
      ++steps;
    }
  }

  const bool ended = setup != kRayWalks || walk(current, target, step, t_max, t_delta, length, steps);
  if (!ended) {
    const uint slot = push.states_out + atomicAdd(counters.suspended, 1u);
    states[slot].t_max = t_max;
    states[slot].key = current;
    states[slot].point_index = index;
  } else if (occupied_end) {
    uint key[3];
    if (point_to_key(point, key)) insert_key(key[0], key[1], key[2], true);
  }
  if (steps != 0u) atomicAdd(counters.ray_steps, uint64_t(steps));
}
