// SPDX-License-Identifier: BSD-3-Clause
// shaders/common/layout.h is compiled both as C++ and as GLSL: the member offsets the
// compiler gives in C++ must equal the Offset decorations in the SPIR-V the build made.
#include <common/cast_layout.h>
#include <common/layout.h>
#include <cstdint>  // the generated SPIR-V headers use uint32_t without including it
#include <cast_rays_spv.h>
#include <compact_spv.h>
#include <traverse_spv.h>

#include <gtest/gtest.h>

#include <cstddef>
#include <map>
#include <span>
#include <string>

namespace octoray {
namespace {

constexpr uint32_t kOpName = 5, kOpMemberName = 6, kOpMemberDecorate = 72, kDecorationOffset = 35;

std::string spirv_string(std::span<const uint32_t> words) {
  std::string s;
  for (uint32_t word : words)
    for (int byte = 0; byte < 4; ++byte) {
      const char c = static_cast<char>((word >> (8 * byte)) & 0xFF);
      if (c == '\0') return s;
      s += c;
    }
  return s;
}

/// Struct name -> member name -> byte offset, from a module's debug names and decorations.
std::map<std::string, std::map<std::string, uint32_t>> spirv_offsets(std::span<const uint32_t> module) {
  std::map<uint32_t, std::string> type_names;
  std::map<uint32_t, std::map<uint32_t, std::string>> member_names;
  std::map<uint32_t, std::map<uint32_t, uint32_t>> member_offsets;
  for (std::size_t at = 5; at < module.size();) {
    const uint32_t count = module[at] >> 16, opcode = module[at] & 0xFFFF;
    const auto operands = module.subspan(at + 1, count - 1);
    if (opcode == kOpName) type_names[operands[0]] = spirv_string(operands.subspan(1));
    if (opcode == kOpMemberName) member_names[operands[0]][operands[1]] = spirv_string(operands.subspan(2));
    if (opcode == kOpMemberDecorate && operands[2] == kDecorationOffset)
      member_offsets[operands[0]][operands[1]] = operands[3];
    at += count;
  }
  std::map<std::string, std::map<std::string, uint32_t>> result;
  for (const auto& [id, members] : member_offsets)
    for (const auto& [index, offset] : members) result[type_names[id]][member_names[id][index]] = offset;
  return result;
}

#define HOST_MEMBER(type, member) {#member, static_cast<uint32_t>(offsetof(gpu::type, member))}

const std::map<std::string, std::map<std::string, uint32_t>> kHostOffsets = {
    {"TraversePush",
     {HOST_MEMBER(TraversePush, resolution_m), HOST_MEMBER(TraversePush, inverse_resolution),
      HOST_MEMBER(TraversePush, max_range_m), HOST_MEMBER(TraversePush, origin_x), HOST_MEMBER(TraversePush, origin_y),
      HOST_MEMBER(TraversePush, origin_z), HOST_MEMBER(TraversePush, table_mask), HOST_MEMBER(TraversePush, max_probes),
      HOST_MEMBER(TraversePush, mode), HOST_MEMBER(TraversePush, item_count), HOST_MEMBER(TraversePush, step_budget),
      HOST_MEMBER(TraversePush, states_in), HOST_MEMBER(TraversePush, states_out)}},
    {"RayState", {HOST_MEMBER(RayState, t_max), HOST_MEMBER(RayState, key), HOST_MEMBER(RayState, point_index)}},
    {"CompactPush", {HOST_MEMBER(CompactPush, table_mask), HOST_MEMBER(CompactPush, invocation_count)}},
    {"TraverseCounters",
     {HOST_MEMBER(TraverseCounters, ray_steps), HOST_MEMBER(TraverseCounters, rays),
      HOST_MEMBER(TraverseCounters, dropped_rays), HOST_MEMBER(TraverseCounters, non_finite_points),
      HOST_MEMBER(TraverseCounters, suspended), HOST_MEMBER(TraverseCounters, overflow), HOST_MEMBER(TraverseCounters, output_count)}},
    {"CastPush",
     {HOST_MEMBER(CastPush, resolution_m), HOST_MEMBER(CastPush, inverse_resolution), HOST_MEMBER(CastPush, max_range_m),
      HOST_MEMBER(CastPush, grid_min), HOST_MEMBER(CastPush, grid_size), HOST_MEMBER(CastPush, ignore_unknown),
      HOST_MEMBER(CastPush, mode), HOST_MEMBER(CastPush, item_count), HOST_MEMBER(CastPush, step_budget),
      HOST_MEMBER(CastPush, states_in), HOST_MEMBER(CastPush, states_out)}},
    {"CastState", {HOST_MEMBER(CastState, t_max), HOST_MEMBER(CastState, key), HOST_MEMBER(CastState, ray_index)}},
    {"CastResult", {HOST_MEMBER(CastResult, flags), HOST_MEMBER(CastResult, key)}},
    {"CastCounters", {HOST_MEMBER(CastCounters, suspended)}},
};

void expect_host_layout(std::span<const uint32_t> module, std::initializer_list<const char*> structs) {
  const auto device = spirv_offsets(module);
  for (const char* name : structs) {
    ASSERT_TRUE(device.count(name)) << name << " missing from the SPIR-V";
    EXPECT_EQ(device.at(name), kHostOffsets.at(name)) << name;
  }
}

TEST(VulkanLayout, TraverseShaderMatchesHost) {
  expect_host_layout(traverse_spv, {"TraversePush", "TraverseCounters", "RayState"});
}

TEST(VulkanLayout, CompactShaderMatchesHost) { expect_host_layout(compact_spv, {"CompactPush", "TraverseCounters"}); }

TEST(VulkanLayout, CastShaderMatchesHost) {
  expect_host_layout(cast_rays_spv, {"CastPush", "CastState", "CastResult", "CastCounters"});
}

TEST(VulkanLayout, HostStructsHaveNoTailPadding) {
  // Push-constant ranges are sized with sizeof: it must end where the last member ends.
  EXPECT_EQ(sizeof(gpu::TraversePush), offsetof(gpu::TraversePush, states_out) + sizeof(uint32_t));
  EXPECT_EQ(sizeof(gpu::CompactPush), offsetof(gpu::CompactPush, invocation_count) + sizeof(uint32_t));
  EXPECT_EQ(sizeof(gpu::CastPush), offsetof(gpu::CastPush, states_out) + sizeof(uint32_t));
}

}  // namespace
}  // namespace octoray
