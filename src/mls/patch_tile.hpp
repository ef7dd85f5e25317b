// SPDX-License-Identifier: BSD-3-Clause
// Storage of the patches of one tile of cells, packed so that the paper's map size holds:
// most cells have one patch, so a cell is 12 bytes holding that patch inline, and only
// cells with several patches spend more, as a run in the tile's pool.
#pragma once

#include "mls/tile_grid.hpp"

#include <array>
#include <span>

namespace octoray::detail {

/// A cell is one Patch. variance > 0 (true of every real patch): that patch, inline;
/// variance == 0: empty; variance == -n: n patches from the pool at the offset whose bits
/// the mean holds (only ever copied, never computed with).
using PackedCell = Patch;
static_assert(sizeof(PackedCell) == 12);

class PatchTile {
 public:
  std::span<const Patch> get(uint32_t local) const;
  /// Replaces the cell's patches; reuses its pool run when the new ones fit.
  void set(uint32_t local, std::span<const Patch> patches);
  std::size_t used_cells() const { return used_cells_; }
  std::size_t memory_bytes() const { return sizeof(*this) + pool_.capacity() * sizeof(Patch); }

 private:
  void release_run(uint32_t count);
  void compact();

  std::array<PackedCell, kTileCells> cells_{};
  std::vector<Patch> pool_;
  std::size_t pool_unused_ = 0;  ///< pool slots no cell refers to
  uint32_t used_cells_ = 0;
};

}  // namespace octoray::detail
