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

/// @brief Options for the readers that cannot tell the sensor pose from the file
/// (.ply, .xyz); a .graph or .bin carries its poses, and a pose_file given for one is an error.
struct ScanSourceOptions {
  /// Sensor origin in the scan's frame (the world frame when there is no pose_file).
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  /// Text file of a 4x4 row-major T_world_sensor (last row 0 0 0 1), as small_gicp's
  /// T_target_source.txt, applied in float like a .bin's pose to the points and to `origin`.
  std::optional<std::filesystem::path> pose_file;
};

/// @brief Opens a scan file by extension (case-insensitive), reading one scan at a time:
/// - .graph: OctoMap's binary ScanGraph, node by node, posed exactly as graph2tree poses it
///   (octomath's float Pose6D; the edges are ignored).
/// - .bin: one KITTI-layout scan (float32 x y z w records, sensor frame); its pose is the
///   line of poses.txt in the same folder picked by the number the file name ends with
///   (000003.bin: line 3, counting from 0), 12 numbers of the row-major 3x4 [R|t]
///   sensor -> world; the origin is t. Points are posed in float as
///   world_i = ((R_i0 x + R_i1 y) + R_i2 z) + t_i, each step rounded.
/// - .ply: ascii or binary little endian, float or double x y z of the vertex element.
/// - .xyz: text, "x y z" a line, further columns ignored, '#' comments and blank lines skipped.
/// Points at exactly (0, 0, 0) in a .bin or .ply are no-returns and are dropped; NaN and
/// Inf points are passed on (the Mapper skips and counts them). Throws IoError naming the
/// file and the line or byte offset when the file cannot be opened or is malformed.
std::unique_ptr<ScanSource> open_scan_source(const std::filesystem::path& path,
                                             const ScanSourceOptions& options = {});

/// @brief `source` read one scan ahead on a thread of its own, so that reading the next
/// scan overlaps mapping this one. The scans and errors come out as `source` gives them,
/// an error only once the scans before it were taken; `source` is used by that thread only.
/// With glibc, a program that frees the scans as it maps them may want to keep freed memory
/// (`mallopt(M_TRIM_THRESHOLD, ...)` with `M_MMAP_THRESHOLD`, as the octoray CLI does): else
/// the reader's heap is given back and faulted in again for every scan.
std::unique_ptr<ScanSource> read_ahead(std::unique_ptr<ScanSource> source);

}  // namespace octoray
