// SPDX-License-Identifier: BSD-3-Clause
#include "mls/patch_tile.hpp"

#include <bit>
#include <cassert>

namespace octoray::detail {

namespace {

uint32_t run_count(const PackedCell& cell) { return static_cast<uint32_t>(-cell.variance_m2); }
uint32_t run_offset(const PackedCell& cell) { return std::bit_cast<uint32_t>(cell.mean_m); }
/// Runs are sized in powers of two so that a growing cell moves O(log n) times.
uint32_t run_capacity(uint32_t count) { return std::bit_ceil(count); }

}  // namespace

std::span<const Patch> PatchTile::get(uint32_t local) const {
  const PackedCell& cell = cells_[local];
  if (cell.variance_m2 > 0.0f) return {&cell, 1};
  if (cell.variance_m2 == 0.0f) return {};
  return {pool_.data() + run_offset(cell), run_count(cell)};
}

void PatchTile::release_run(uint32_t count) { pool_unused_ += run_capacity(count); }

void PatchTile::set(uint32_t local, std::span<const Patch> patches) {
  PackedCell& cell = cells_[local];
  const uint32_t old_count = cell.variance_m2 > 0.0f ? 1 : (cell.variance_m2 == 0.0f ? 0 : run_count(cell));
  const auto new_count = static_cast<uint32_t>(patches.size());
  if (old_count == 0 && new_count > 0) ++used_cells_;
  if (old_count > 0 && new_count == 0) --used_cells_;
  if (new_count <= 1) {
    if (old_count > 1) release_run(old_count);
    cell = new_count == 1 ? patches[0] : Patch{};
    assert(new_count == 0 || cell.variance_m2 > 0.0f);
    return;
  }
  uint32_t offset;
  if (old_count > 1 && run_capacity(new_count) <= run_capacity(old_count)) {
    offset = run_offset(cell);
    pool_unused_ += run_capacity(old_count) - run_capacity(new_count);
  } else {
    if (old_count > 1) release_run(old_count);
    offset = static_cast<uint32_t>(pool_.size());
    pool_.resize(pool_.size() + run_capacity(new_count));
  }
  std::copy(patches.begin(), patches.end(), pool_.begin() + offset);
  cell = Patch{std::bit_cast<float>(offset), -static_cast<float>(new_count), 0.0f};
  if (pool_unused_ > 256 && 2 * pool_unused_ > pool_.size()) compact();
}

void PatchTile::compact() {
  std::vector<Patch> pool;
  pool.reserve(pool_.size() - pool_unused_);
  for (PackedCell& cell : cells_) {
    if (!(cell.variance_m2 < 0.0f)) continue;
    const uint32_t count = run_count(cell);
    const auto first = pool_.begin() + run_offset(cell);
    cell.mean_m = std::bit_cast<float>(static_cast<uint32_t>(pool.size()));
    pool.insert(pool.end(), first, first + count);
    pool.resize(pool.size() + run_capacity(count) - count);
  }
  pool_ = std::move(pool);
  pool_unused_ = 0;
}

}  // namespace octoray::detail
