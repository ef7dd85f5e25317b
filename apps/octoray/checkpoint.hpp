// SPDX-License-Identifier: BSD-3-Clause
// Checkpoints of a long `octoray map` run. The map's whole state is its tree, so a
// checkpoint is the tree as a lossless .ot plus a small text sidecar: the scans done and
// the parameters of the run. Files beside the output OUT:
//   OUT.checkpoint           the sidecar, naming the tree it goes with
//   OUT.checkpoint-N.ot      the tree after N scans
// A new tree gets a new name and the sidecar is replaced only after the tree is on disk,
// so a kill at any moment leaves a sidecar and a tree that agree.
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

  /// Writes the tree after `scans_done` scans, then the sidecar, then removes the tree of
  /// the previous checkpoint. Throws IoError.
  void write(const Octree& tree, std::uint64_t scans_done);

  /// Reads the last checkpoint; throws IoError when there is none, when it is damaged or
  /// when it was made with other parameters (naming the first that differs). Removes the
  /// temporaries of checkpoint writes a kill interrupted.
  Resumed resume(double resolution_m, const LogOddsParams& params);

  /// Removes the sidecar and its tree (the run finished and wrote its output).
  void remove();

  const std::filesystem::path& sidecar() const { return sidecar_; }

 private:
  std::filesystem::path tree_path(std::uint64_t scans_done) const;
  void remove_interrupted_writes() const;

  std::filesystem::path output_;
  std::filesystem::path sidecar_;
  std::string parameters_;
  std::filesystem::path current_tree_;  ///< the tree the sidecar on disk names, if any
};

}  // namespace octoray::cli
