// SPDX-License-Identifier: BSD-3-Clause
// The slot encoding shared by traverse.comp and compact.comp: a slot holds
// (Morton code + 1) | occupied bit, 0 when empty. The host reads none of it directly.
#ifndef OCTORAY_SHADERS_COMMON_HASH_TABLE_GLSL
#define OCTORAY_SHADERS_COMMON_HASH_TABLE_GLSL

const uint64_t kSlotOccupied = 1ul << OCTORAY_SLOT_OCCUPIED_BIT;

uint64_t spread_bits(uint v) {
  uint64_t x = uint64_t(v & 0xFFFFu);
  x = (x | (x << 16)) & 0x0000FF0000FFul;
  x = (x | (x << 8)) & 0x00F00F00F00Ful;
  x = (x | (x << 4)) & 0x0C30C30C30C3ul;
  x = (x | (x << 2)) & 0x249249249249ul;
  return x;
}

// Same interleaving as octoray::morton_code (bit 0 = x, 1 = y, 2 = z).
uint64_t morton_code(uint x, uint y, uint z) {
  return spread_bits(x) | (spread_bits(y) << 1) | (spread_bits(z) << 2);
}

// Fibonacci hashing: neighbouring voxels of a ray land far apart.
uint slot_of(uint64_t code, uint table_mask) {
  return uint((code * 0x9E3779B97F4A7C15ul) >> 32) & table_mask;
}

#endif  // OCTORAY_SHADERS_COMMON_HASH_TABLE_GLSL
