// SPDX-License-Identifier: BSD-3-Clause
#include "distributed_file.hpp"

#include "rank_agreement.hpp"
#include "top_tree.hpp"

#include "io/atomic_file.hpp"
#include "io/tree_header.hpp"

#include <algorithm>
#include <exception>
#include <iostream>
#include <ostream>
#include <vector>

namespace octoray::mpi {

namespace {

constexpr int kPieceTag = 14;
constexpr int kBlockBytes = 1 << 20;  ///< as BlockWriter sends them (shard_pieces.cpp)

/// Every rank's pieces on every rank, in pre-order.
std::vector<Piece> gather_pieces(MPI_Comm comm, int shard_depth, const std::vector<LocalPiece>& local) {
  int ranks = 1;
  MPI_Comm_size(comm, &ranks);
  std::vector<Piece> mine;
  mine.reserve(local.size());
  for (const LocalPiece& p : local) mine.push_back(p.piece);
  int my_bytes = static_cast<int>(mine.size() * sizeof(Piece));
  std::vector<int> bytes(static_cast<std::size_t>(ranks)), offsets(static_cast<std::size_t>(ranks), 0);
  check_mpi(MPI_Allgather(&my_bytes, 1, MPI_INT, bytes.data(), 1, MPI_INT, comm), "MPI_Allgather");
  for (int r = 1; r < ranks; ++r) offsets[r] = offsets[r - 1] + bytes[r - 1];
  std::vector<Piece> all(static_cast<std::size_t>(offsets.back() + bytes.back()) / sizeof(Piece));
  check_mpi(MPI_Allgatherv(mine.data(), my_bytes, MPI_BYTE, all.data(), bytes.data(), offsets.data(), MPI_BYTE, comm),
            "MPI_Allgatherv");
  std::sort(all.begin(), all.end(), [&](const Piece& a, const Piece& b) {
    return a.aligned_prefix(shard_depth) < b.aligned_prefix(shard_depth);
  });
  return all;
}

/// OctoMap's prune() stops at the deepest depth (15 ... 1) where nothing collapses.
int prune_stop_depth(const CollapseCounts& collapses) {
  for (int depth = kTreeDepth - 1; depth > 0; --depth)
    if (collapses[depth] == 0) return depth;
  return 0;
}

/// The next local piece that is `wanted`: pieces are emitted in the order they were found.
const LocalPiece& next_local(const std::vector<LocalPiece>& local, std::size_t& cursor, const Piece& wanted) {
  while (local[cursor].piece.prefix != wanted.prefix || local[cursor].piece.depth != wanted.depth) ++cursor;
  return local[cursor];
}

}  // namespace

uint64_t write_distributed_tree(const Octree& tree, int shard_depth, MPI_Comm comm, const std::filesystem::path& path) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const bool binary = path.extension() == ".bt";
  CollapseCounts collapses{};
  std::vector<LocalPiece> local = find_pieces(tree, shard_depth, rank, collapses);
  std::vector<Piece> all = gather_pieces(comm, shard_depth, local);
  int stop_depth = 0;
  if (binary) {
    check_mpi(MPI_Allreduce(MPI_IN_PLACE, collapses.data(), static_cast<int>(collapses.size()), MPI_UINT64_T, MPI_SUM,
                            comm),
              "MPI_Allreduce");
    TopTree(std::move(all), shard_depth, tree.params()).count_collapses(collapses);
    stop_depth = prune_stop_depth(collapses);
    for (LocalPiece& piece : local) describe_binary(tree, stop_depth, piece);
    all = gather_pieces(comm, shard_depth, local);
  }
  TopTree top(std::move(all), shard_depth, tree.params());
  if (binary) top.describe_binary(stop_depth);
  const uint64_t node_count = top.node_count(binary);

  std::size_t cursor = 0;
  const auto stream_local = [&](const Piece& piece, const ByteSink& sink) {
    const LocalPiece& mine = next_local(local, cursor, piece);
    if (binary) stream_bt(tree, stop_depth, mine, sink);
    else stream_ot(tree, mine, sink);
  };
  if (rank != 0) {
    const ByteSink to_writer = [&](std::span<const char> bytes) {
      check_mpi(MPI_Ssend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kPieceTag, comm), "MPI_Ssend");
    };
    top.emit(binary, [](std::span<const char>) {}, [&](const Piece& piece) {
      if (piece.owner == rank) stream_local(piece, to_writer);
    });
    return node_count;
  }

  try {
    detail::write_atomically(path, [&](std::ostream& out) {
      detail::write_tree_header(out, binary, node_count, tree.resolution_m());
      const ByteSink to_file = [&](std::span<const char> bytes) {
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      };
      std::vector<char> block(kBlockBytes);
      top.emit(binary, to_file, [&](const Piece& piece) {
        if (piece.owner == 0) return stream_local(piece, to_file);
        for (uint64_t left = binary ? piece.bt_bytes : 5 * piece.nodes; left > 0;) {
          MPI_Status status;
          check_mpi(MPI_Recv(block.data(), kBlockBytes, MPI_BYTE, piece.owner, kPieceTag, comm, &status), "MPI_Recv");
          int received = 0;
          MPI_Get_count(&status, MPI_BYTE, &received);
          out.write(block.data(), received);
          left -= std::min<uint64_t>(left, static_cast<uint64_t>(received));
        }
      });
    });
  } catch (const std::exception& error) {
    std::cout.flush();
    std::cerr << "octoray: rank 0: " << error.what() << std::endl;
    MPI_Abort(comm, 2);
  }
  return node_count;
}

}  // namespace octoray::mpi
