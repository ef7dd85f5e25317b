// SPDX-License-Identifier: BSD-3-Clause
// The backends of stages 1-2, one row each. Everything that depends on the backend (the
// public backend functions, the Mapper, the CLI's choices, the tests' list) reads this
// table. The rows are listed in src/backend_table.cpp, the one file that names every
// backend's folder; adding a backend is a folder that makes its stage and one row there.
#pragma once

#include "core/grid_caster.hpp"
#include "core/update_stage.hpp"

#include <octoray/backend.hpp>

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace octoray::detail {

/// What `--backend auto` learns from a row: whether it would take this backend here, and
/// what it says about it ("on <device>" when taken, why not when refused).
struct AutoOffer {
  bool taken = false;
  std::string note;
};

struct BackendEntry {
  Backend backend;
  std::string_view name;  ///< as --backend takes it and to_string() gives it
  std::string_view help;  ///< what it runs on, for --help
  /// Why it cannot run in this build or on this machine; empty when it can.
  std::string (*unavailable_reason)();
  /// Stages 1-2 for a scan; called only when available.
  std::unique_ptr<UpdateStage> (*make_stage)(const StageOptions& options);
  /// Stages 1-2 of a scan overlap the merge of the previous one (the device computes
  /// while the CPU merges; on the CPU backends they would only compete for cores).
  bool double_buffered;
  /// Stage 3 updates the root's subtrees in parallel (the serial backend is the
  /// specification: nothing of it runs in parallel).
  bool parallel_merge;
  /// Stages 1-2 apply OctoMap's bounding-box limit (TraversalParams::bbx).
  bool bounding_box_limit;
  /// `auto` takes the available row of the highest rank whose offer is taken; 0: never.
  int auto_rank;
  AutoOffer (*auto_offer)();  ///< null when auto_rank is 0
  /// Compute devices it can run on, as `octoray devices` lists them; null: none to choose.
  std::vector<ComputeDevice> (*devices)();
  /// RayCaster's casts on device `device_index` (-1: the best usable); null: RayCaster
  /// casts on the CPU's threads (one for serial).
  std::unique_ptr<GridCaster> (*make_grid_caster)(int device_index);
};

/// Every backend of this build, in the order lists show them.
std::span<const BackendEntry> backend_table();

/// The row of a backend other than `automatic`. @throws std::invalid_argument for
/// `automatic` or a value without a row.
const BackendEntry& backend_entry(Backend backend);

/// Stages 1-2 of a resolved backend: what the Mapper and any other caller in src/ run.
/// @throws std::runtime_error when the backend cannot run here, saying why.
std::unique_ptr<UpdateStage> make_update_stage(Backend backend, const TraversalParams& traversal, int threads,
                                               int device_index);

/// RayCaster's device casts for a resolved backend; null for a backend that casts on the
/// CPU. @throws std::runtime_error when the backend cannot run here, saying why.
std::unique_ptr<GridCaster> make_grid_caster(Backend backend, int device_index);

}  // namespace octoray::detail
