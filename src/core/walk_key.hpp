// SPDX-License-Identifier: BSD-3-Clause
// The key of a ray walk as one integer: OctoMap's `current_key[dim] += step[dim]` becomes
// one add, its `current_key == key_end` one compare, and the collector finds a key's brick
// and bit with shifts and masks, without packing three coordinates at every step.
#pragma once

#include <octoray/key.hpp>

#include <cstdint>

namespace octoray::detail {

/// x, y, z in fields of 21 bits, each the key plus 2^18. A walk moves an axis at most about
/// 2^16 + 2 voxels from its origin (its tMax stays within the ray's length), so a field
/// stays inside its 21 bits: no step carries into the next field. The bias is a multiple
/// of 2^16, so a field's low 16 bits are the key as OctoMap's uint16_t arithmetic has it,
/// wrapped where it wraps; and a field equals another only when their keys are equal,
/// as a field moves less than 2^16 past a key on its way.
struct WalkKey {
  static constexpr int kFieldBits = 21;
  static constexpr uint64_t kBias = uint64_t{1} << 18;
  static constexpr uint64_t kFieldMask = (uint64_t{1} << kFieldBits) - 1;

  uint64_t fields;

  static WalkKey of(const uint16_t key[3]) {
    return {(key[0] + kBias) | ((key[1] + kBias) << kFieldBits) | ((key[2] + kBias) << (2 * kFieldBits))};
  }
  /// What one step of `step` (+1, -1 or 0) along `axis` adds to `fields`, modulo 2^64.
  static uint64_t step_of(int axis, int step) {
    return static_cast<uint64_t>(static_cast<int64_t>(step)) << (kFieldBits * axis);
  }
  /// The field of `axis`, the key plus 2^18 unwrapped.
  int64_t field(int axis) const { return static_cast<int64_t>((fields >> (kFieldBits * axis)) & kFieldMask); }
  uint16_t coordinate(int axis) const { return static_cast<uint16_t>(fields >> (kFieldBits * axis)); }
  Key key() const { return Key{coordinate(0), coordinate(1), coordinate(2)}; }
  bool operator==(const WalkKey&) const = default;
};

}  // namespace octoray::detail
