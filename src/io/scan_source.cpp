// SPDX-License-Identifier: BSD-3-Clause
// Picks the reader of a scan file by its extension.
#include "io/scan_readers.hpp"

#include <algorithm>
#include <cctype>
#include <string>

namespace octoray {

std::unique_ptr<ScanSource> open_scan_source(const std::filesystem::path& path, const ScanSourceOptions& options) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".ply") return detail::open_ply_source(path, options);
  if (extension == ".xyz") return detail::open_xyz_source(path, options);
  // These formats carry their own poses: a second pose would be silently ignored otherwise.
  if ((extension == ".graph" || extension == ".bin") && options.pose_file)
    throw IoError(path.string() + ": a pose file applies to .ply and .xyz scans only (" +
                  (extension == ".bin" ? "a .bin takes its pose from poses.txt" : "a .graph holds its node poses") +
                  ")");
  if (extension == ".graph") return detail::open_graph_source(path);
  if (extension == ".bin") return detail::open_kitti_source(path);
  throw IoError(path.string() + ": unknown scan format '" + extension + "' (use .graph, .bin, .ply or .xyz)");
}

}  // namespace octoray
