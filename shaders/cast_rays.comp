// SPDX-License-Identifier: BSD-3-Clause
// OcTree::castRay, one invocation per ray, on a ClassGrid (src/core/class_grid.hpp) held
// in device buffers. Reproduces src/core/cast_walk.hpp operation for operation: float
// where castRay uses float, double where it uses double, every intermediate `precise` so
// that nothing is contracted into an FMA, and float division through double (which
// rounds to the correctly rounded float quotient even where float division is
// approximate). A cast longer than step_budget is saved as a CastState and resumed by
// the next dispatch.
#version 450
#extension GL_GOOGLE_include_directive : require

#include "common/cast_layout.h"

layout(local_size_x = OCTORAY_CAST_LOCAL_SIZE_X) in;

layout(push_constant, std430) uniform PushBlock { CastPush push; };
layout(std430, binding = 0) readonly buffer Rays { float rays[]; };  // origin xyz, direction xyz
layout(std430, binding = 1) readonly buffer Table { uint table[]; };
layout(std430, binding = 2) readonly buffer Mixed { uint mixed[]; };  // the grid's 64-bit words as pairs
layout(std430, binding = 3) writeonly buffer Results { CastResult results[]; };
layout(std430, binding = 4) buffer States { CastState states[]; };
layout(std430, binding = 5) buffer Counters { CastCounters counters; };

const int kTreeMaxVal = 32768;
const double kDoubleMax = 1.7976931348623157e308LF;
const uint kUnknown = 0u;
const uint kFree = 1u;
const uint kOccupied = 2u;
const uint kFirstMixed = 3u;         // ClassGrid::kFirstMixed
const uint kWordsPerBrick = 32u;     // ClassGrid::kWordsPerBrick, in 32-bit words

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

double key_to_coord(uint key) {
  precise double coordinate = (double(int(key) - kTreeMaxVal) + 0.5LF) * push.resolution_m;
  return coordinate;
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

// ClassGrid::at: the brick's one class, or its voxel's 2 bits; unknown outside the grid.
// A step stays in its brick 7 times in 8 along an axis, so the table is read only when the
// brick changes (`brick` and `entry` carry the last one).
uint voxel_class(uvec3 key, inout uvec3 brick, inout uint entry) {
  const uvec3 grid_min = uvec3(push.grid_min[0], push.grid_min[1], push.grid_min[2]);
  const uvec3 grid_size = uvec3(push.grid_size[0], push.grid_size[1], push.grid_size[2]);
  const uvec3 key_brick = (key >> 3u) - grid_min;  // below the corner wraps to a large value
  if (key_brick != brick) {
    brick = key_brick;
    entry = any(greaterThanEqual(brick, grid_size))
                ? kUnknown
                : table[(brick.z * grid_size.y + brick.y) * grid_size.x + brick.x];
  }
  if (entry < kFirstMixed) return entry;
  const uvec3 in_brick = key & 7u;
  const uint bit = (in_brick.x | (in_brick.y << 3) | (in_brick.z << 6)) * 2u;
  return (mixed[(entry - kFirstMixed) * kWordsPerBrick + (bit >> 5)] >> (bit & 31u)) & 3u;
}

void finish(uint ray, bool hit, uvec3 key) {
  results[ray].flags = OCTORAY_CAST_HAS_END | (hit ? OCTORAY_CAST_HIT : 0u);
  results[ray].key = uint[3](key.x, key.y, key.z);
}

void no_end(uint ray) {
  results[ray].flags = 0u;
  results[ray].key = uint[3](0u, 0u, 0u);
}

void main() {
  const uint item = gl_GlobalInvocationID.x;
  if (item >= push.item_count) return;
  const bool resume = push.mode == OCTORAY_CAST_RESUME;
  const uint ray = resume ? states[push.states_in + item].ray_index : item;
  const vec3 origin = vec3(rays[6u * ray], rays[6u * ray + 1u], rays[6u * ray + 2u]);
  const vec3 direction_in = vec3(rays[6u * ray + 3u], rays[6u * ray + 4u], rays[6u * ray + 5u]);
  const bool ignore_unknown = push.ignore_unknown != 0u;

  uint origin_key[3];
  if (!point_to_key(origin, origin_key)) {  // castRay sets no end
    no_end(ray);
    return;
  }
  uvec3 key = uvec3(origin_key[0], origin_key[1], origin_key[2]);
  uvec3 brick = uvec3(0xFFFFFFFFu);  // no brick read yet
  uint entry = kUnknown;
  if (!resume) {
    const uint origin_class = voxel_class(key, brick, entry);
    if (origin_class == kOccupied || (origin_class == kUnknown && !ignore_unknown)) {
      finish(ray, origin_class == kOccupied, key);
      return;
    }
  }

  // CastWalk::aim: Vector3::normalized(), then castRay's DDA (the half-voxel offset in double).
  vec3 direction = direction_in;
  const double length = octomap_norm(direction_in);
  if (length > 0.0LF)
    for (int i = 0; i < 3; ++i) direction[i] = float_div(direction_in[i], float(length));
  int step[3];
  double t_max[3], t_delta[3];
  int last_key[3];  // the key range's edge in step's direction (-1: none)
  for (int i = 0; i < 3; ++i) {
    step[i] = direction[i] > 0.0 ? 1 : (direction[i] < 0.0 ? -1 : 0);
    t_max[i] = kDoubleMax;
    t_delta[i] = kDoubleMax;
    if (step[i] != 0) {
      precise double half_voxel = double(step[i]) * push.resolution_m * 0.5LF;
      precise double voxel_border = key_to_coord(origin_key[i]) + half_voxel;
      precise double first = (voxel_border - double(origin[i])) / double(direction[i]);
      precise double delta = push.resolution_m / double(abs(direction[i]));
      t_max[i] = first;
      t_delta[i] = delta;
    }
    last_key[i] = step[i] > 0 ? 2 * kTreeMaxVal - 1 : (step[i] < 0 ? 0 : -1);
  }
  if (step[0] == 0 && step[1] == 0 && step[2] == 0) {  // castRay sets no end
    no_end(ray);
    return;
  }
  precise double max_range_sq = push.max_range_m * push.max_range_m;
  double surely_in_range_t = kDoubleMax;
  if (push.max_range_m > 0.0LF) {
    // CastWalk::aim's bound up to which a voxel is surely within max range.
    const float largest = max(max(abs(origin.x), abs(origin.y)), abs(origin.z));
    precise double coordinates_m = double(largest) + push.max_range_m;
    precise double margin_m = 0.05LF * push.resolution_m + 1e-5LF * coordinates_m;
    precise double bound = (push.max_range_m - 0.8661LF * push.resolution_m - margin_m) / (1.0LF + 1e-5LF);
    surely_in_range_t = bound;
  }
  // The walk in vectors with constant component indices: a local array indexed by the
  // stepping axis lives in memory on some drivers (lavapipe among them).
  dvec3 t = dvec3(t_max[0], t_max[1], t_max[2]);
  if (resume) {
    const CastState state = states[push.states_in + item];
    key = uvec3(state.key[0], state.key[1], state.key[2]);
    t = dvec3(state.t_max[0], state.t_max[1], state.t_max[2]);
  }
  const dvec3 t_step = dvec3(t_delta[0], t_delta[1], t_delta[2]);
  const ivec3 key_step = ivec3(step[0], step[1], step[2]);
  const ivec3 edge = ivec3(last_key[0], last_key[1], last_key[2]);

  // CastWalk::advance and visit, at most step_budget times. The axis with the smallest
  // tMax steps; ties go to the higher axis.
  for (uint n = 0u; n < push.step_budget; ++n) {
    bool at_edge;
    double entered_t;
    if (t.x < t.y && t.x < t.z) {
      at_edge = int(key.x) == edge.x;
      entered_t = t.x;
      if (!at_edge) {
        key.x = uint(int(key.x) + key_step.x);
        precise double next = t.x + t_step.x;
        t.x = next;
      }
    } else if (t.y < t.z) {
      at_edge = int(key.y) == edge.y;
      entered_t = t.y;
      if (!at_edge) {
        key.y = uint(int(key.y) + key_step.y);
        precise double next = t.y + t_step.y;
        t.y = next;
      }
    } else {
      at_edge = int(key.z) == edge.z;
      entered_t = t.z;
      if (!at_edge) {
        key.z = uint(int(key.z) + key_step.z);
        precise double next = t.z + t_step.z;
        t.z = next;
      }
    }
    if (at_edge) {  // the edge of the key range
      finish(ray, false, key);
      return;
    }
    if (entered_t > surely_in_range_t) {
      // castRay's test: float differences and squares of the voxel's float centre and
      // the origin, summed in double.
      precise dvec3 centre = (dvec3(ivec3(key) - kTreeMaxVal) + 0.5LF) * push.resolution_m;
      precise vec3 d = vec3(centre) - origin;
      precise vec3 squared = d * d;
      precise double distance_sq = double(squared.x) + double(squared.y) + double(squared.z);
      if (distance_sq > max_range_sq) {
        finish(ray, false, key);
        return;
      }
    }
    const uint voxel = voxel_class(key, brick, entry);
    if (voxel == kOccupied || (voxel == kUnknown && !ignore_unknown)) {
      finish(ray, voxel == kOccupied, key);
      return;
    }
  }
  const uint slot = push.states_out + atomicAdd(counters.suspended, 1u);
  states[slot].t_max = double[3](t.x, t.y, t.z);
  states[slot].key = uint[3](key.x, key.y, key.z);
  states[slot].ray_index = ray;
}
