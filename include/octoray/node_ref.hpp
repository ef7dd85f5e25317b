// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>

namespace octoray {

/// @brief Handle to one node of an Octree; valid until the tree is next modified.
struct NodeRef {
  uint32_t arena = 0;
  uint32_t index = 0;
  friend bool operator==(const NodeRef&, const NodeRef&) = default;
};

}  // namespace octoray
