// SPDX-License-Identifier: BSD-3-Clause
// The TBB backend's stage: the serial stage's sibling on `threads` worker threads.
#pragma once

#include "core/update_stage.hpp"

namespace octoray::detail {

/// `threads`: the size of the stage's own task arena; 0: all cores.
std::unique_ptr<UpdateStage> make_tbb_stage(const TraversalParams& params, int threads);

}  // namespace octoray::detail
