// SPDX-License-Identifier: BSD-3-Clause
// Compacts the occupied slots of the hash table into a list of VoxelUpdate values,
// (Morton code << 1) | occupied, in no particular order (the host sorts them). One
// atomic per subgroup hands out the output positions.
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_int64 : require
#extension GL_KHR_shader_subgroup_ballot : require

#include "common/layout.h"
#include "common/hash_table.glsl"

layout(local_size_x = OCTORAY_LOCAL_SIZE_X) in;

layout(push_constant, std430) uniform PushBlock { CompactPush push; };
layout(std430, binding = 0) readonly buffer Table { uint64_t slots[]; };
layout(std430, binding = 1) buffer Counters { TraverseCounters counters; };
layout(std430, binding = 2) writeonly buffer Updates { uint64_t updates[]; };

void main() {
  for (uint slot = gl_GlobalInvocationID.x; slot <= push.table_mask; slot += push.invocation_count) {
    const uint64_t stored = slots[slot];
    const bool used = stored != 0ul;
    const uvec4 ballot = subgroupBallot(used);
    uint base = 0u;
    if (subgroupElect()) base = atomicAdd(counters.output_count, subgroupBallotBitCount(ballot));
    base = subgroupBroadcastFirst(base);
    if (used) {
      const uint64_t code = (stored & ~kSlotOccupied) - 1ul;
      updates[base + subgroupBallotExclusiveBitCount(ballot)] = (code << 1) | (stored >> OCTORAY_SLOT_OCCUPIED_BIT);
    }
  }
}
