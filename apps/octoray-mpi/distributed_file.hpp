// SPDX-License-Identifier: BSD-3-Clause
// Writes the tree that the ranks hold between them as one .ot or .bt file, byte for byte
// what `octoray map` writes, without gathering it: rank 0 writes the header and the top
// nodes, and each piece's bytes arrive from its owner in pre-order: each rank sends its pieces
// as one stream of 1 MiB blocks, and rank 0 keeps at most one block a rank.
#pragma once

#include <octoray/octree.hpp>

#include <mpi.h>

#include <cstdint>
#include <filesystem>

namespace octoray::mpi {

/// Collective: every rank passes its own tree (its shards only). Returns the tree's node
/// count (as Octree::node_count) on every rank. Rank 0 writes `path` through a temporary renamed into place; when
/// that fails it reports the error and aborts the job (the others may be waiting to send).
uint64_t write_distributed_tree(const Octree& tree, int shard_depth, MPI_Comm comm, const std::filesystem::path& path);

}  // namespace octoray::mpi
