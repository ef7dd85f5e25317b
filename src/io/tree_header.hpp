// SPDX-License-Identifier: BSD-3-Clause
// The text header of OctoMap's .ot and .bt files, as OcTree::write and writeBinary give it
// (also written by octoray-mpi, which streams the node data after it).
#pragma once

#include <cstddef>
#include <iosfwd>

namespace octoray::detail {

void write_tree_header(std::ostream& out, bool binary, std::size_t node_count, double resolution_m);

}  // namespace octoray::detail
