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
constexpr int kBlockBytes = 1 << 20;  ///< of a message and of a file write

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

/// The writer's end of one rank's stream: a block holds the end of one piece and the start
/// of the rank's next ones, kept until the file reaches them.
class Inbox {
 public:
  void take(uint64_t bytes, int owner, MPI_Comm comm, BlockWriter& out) {
    while (bytes > 0) {
      if (used_ == block_.size()) {
        block_.resize(kBlockBytes);
        MPI_Status status;
        check_mpi(MPI_Recv(block_.data(), kBlockBytes, MPI_BYTE, owner, kPieceTag, comm, &status), "MPI_Recv");
        int received = 0;
        MPI_Get_count(&status, MPI_BYTE, &received);
        block_.resize(static_cast<std::size_t>(received));
        used_ = 0;
      }
      const std::size_t n = static_cast<std::size_t>(std::min<uint64_t>(bytes, block_.size() - used_));
      out.write(std::span<const char>(block_.data() + used_, n));
      used_ += n;
      bytes -= n;
    }
  }

 private:
  std::vector<char> block_;
  std::size_t used_ = 0;
};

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
  const uint64_t node_count = top.node_count(binary);  // the header's
  const uint64_t tree_nodes = top.node_count(false);

  std::size_t cursor = 0;
  const auto stream_local = [&](const Piece& piece, BlockWriter& out) {
    const LocalPiece& mine = next_local(local, cursor, piece);
    if (binary) stream_bt(tree, stop_depth, mine, out);
    else stream_ot(tree, mine, out);
  };
  if (rank != 0) {
    // This rank's pieces, in the file's order, as one stream of blocks to the writer.
    BlockWriter to_writer(kBlockBytes, [&](std::span<const char> bytes) {
      check_mpi(MPI_Ssend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kPieceTag, comm), "MPI_Ssend");
    });
    top.emit(binary, [](std::span<const char>) {}, [&](const Piece& piece) {
      if (piece.owner == rank) stream_local(piece, to_writer);
    });
    to_writer.finish();
    return tree_nodes;
  }

  try {
    detail::write_atomically(path, [&](std::ostream& out) {
      detail::write_tree_header(out, binary, node_count, tree.resolution_m());
      BlockWriter to_file(kBlockBytes, [&](std::span<const char> bytes) {
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      });
      int ranks = 1;
      MPI_Comm_size(comm, &ranks);
      std::vector<Inbox> inboxes(static_cast<std::size_t>(ranks));
      top.emit(binary, [&](std::span<const char> bytes) { to_file.write(bytes); }, [&](const Piece& piece) {
        if (piece.owner == 0) return stream_local(piece, to_file);
        inboxes[static_cast<std::size_t>(piece.owner)].take(binary ? piece.bt_bytes : 5 * piece.nodes, piece.owner,
                                                           comm, to_file);
      });
      to_file.finish();
    });
  } catch (const std::exception& error) {
    std::cout.flush();
    std::cerr << "octoray: rank 0: " << error.what() << std::endl;
    MPI_Abort(comm, 2);
  }
  return tree_nodes;
}

}  // namespace octoray::mpi
