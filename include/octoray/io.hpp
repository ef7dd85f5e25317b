// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/octree.hpp>
#include <octoray/scan.hpp>

#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace octoray {

/// @brief Bad input or a failed write; what() names the file and the place in it.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// @brief Writes `tree` as OctoMap's .ot (full log-odds), byte for byte what
/// OcTree::write gives, through a temporary file renamed into place.
void write_ot(const Octree& tree, const std::filesystem::path& path);
/// @brief Writes the max-likelihood, pruned tree as OctoMap's .bt, byte for byte what
/// OcTree::writeBinary gives (the tree itself is not changed).
void write_bt(const Octree& tree, const std::filesystem::path& path);
/// @brief Writes .bt or .ot by the path's extension.
void write_tree(const Octree& tree, const std::filesystem::path& path);

/// @brief Reads an .ot or .bt file (by its first line); throws IoError on bad input.
/// `params` gives the log-odds a .bt's leaves take (it stores no values).
Octree read_tree(const std::filesystem::path& path, const LogOddsParams& params);

/// @brief A stream of scans read one at a time, so a log larger than memory still maps.
class ScanSource {
 public:
  virtual ~ScanSource() = default;
  /// @brief The next scan, or nothing at the end; throws IoError on bad input.
  virtual std::optional<Scan> next() = 0;
  /// @brief Scans in the input, when known without reading them all.
  virtual std::optional<std::size_t> size_hint() const { return std::nullopt; }
};

/// @brief Options for the readers that cannot tell the sensor pose from the file.
struct ScanSourceOptions {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();  ///< sensor origin of .xyz/.ply scans
  std::optional<std::filesystem::path> pose_file;    ///< 4x4 pose for a .ply scan
};

/// @brief Opens a scan file by extension: OctoMap .graph (posed as graph2tree poses it),
/// KITTI .bin (with poses.txt beside it), .ply (ascii or binary little endian), or .xyz
/// text. Throws IoError naming the file when it cannot be read.
std::unique_ptr<ScanSource> open_scan_source(const std::filesystem::path& path,
                                             const ScanSourceOptions& options = {});

}  // namespace octoray
