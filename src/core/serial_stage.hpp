// SPDX-License-Identifier: BSD-3-Clause
// The serial backend's stage, the specification of stages 1-2.
#pragma once

#include "core/update_stage.hpp"

namespace octoray::detail {

std::unique_ptr<UpdateStage> make_serial_stage(const TraversalParams& params);

}  // namespace octoray::detail
