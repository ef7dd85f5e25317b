// SPDX-License-Identifier: BSD-3-Clause
// Checkpoints of a long `octoray map` run. The map's whole state is its tree, so a
// checkpoint is the tree as a lossless .ot plus a small text sidecar: the scans done, the
// parameters of the run, and checksums. Files beside the output OUT, at fixed names:
//   OUT.checkpoint           the sidecar: which slot holds the tree, its size and CRC-32,
//                            and a CRC-32 of the sidecar's own text
//   OUT.checkpoint-a.ot      the tree, in slot a or b: a new checkpoint is written to the
//   OUT.checkpoint-b.ot      slot the sidecar does not name, and the sidecar is replaced
//                            only after that tree is on disk
// so a kill at any moment leaves a sidecar and a tree that agree. The sidecar names no
// path: an edited sidecar, or a tree that is not the one it describes, is refused, and only
// the files of the checkpoint are ever removed.
#pragma once

#include <octoray/octree.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

namespace octoray::cli {

/// A run resumed from its last checkpoint.
struct Resumed {
  Octree tree;
  std::uint64_t scans_done = 0;
};

class Checkpoints {
 public:
  /// `parameters`: one "name value" a line, everything that decides the map (see
  /// map_parameters); a checkpoint resumes only a run with the same text.
  Checkpoints(const std::filesystem::path& output, std::string parameters);

  /// Writes the tree after `scans_done` scans to the free slot, then the sidecar, then
  /// removes the tree of the previous checkpoint. Throws IoError.
  void write(const Octree& tree, std::uint64_t scans_done);

  /// Reads the last checkpoint; throws IoError when there is none, when the sidecar or the
  /// tree fails its checksum, or when it was made with other parameters (naming the first
  /// that differs).
  Resumed resume(double resolution_m, const LogOddsParams& params);

  /// Removes the sidecar and the trees of this checkpoint (the run wrote its output).
  void remove();

  const std::filesystem::path& sidecar() const { return sidecar_; }

 private:
  std::filesystem::path slot_path(char slot) const;

  std::filesystem::path output_;
  std::filesystem::path sidecar_;
  std::string parameters_;
  char current_slot_ = 0;  ///< the slot the sidecar on disk names and checks; 0: none
};

}  // namespace octoray::cli
