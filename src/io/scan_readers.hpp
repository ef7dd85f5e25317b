// SPDX-License-Identifier: BSD-3-Clause
// One reader per scan format; open_scan_source picks one by the file's extension.
#pragma once

#include <octoray/io.hpp>

#include <filesystem>
#include <memory>

namespace octoray::detail {

/// A file that holds one scan: the first next() reads it, the second reports the end.
class SingleScanSource : public ScanSource {
 public:
  std::optional<Scan> next() final {
    if (done_) return std::nullopt;
    done_ = true;
    return read_scan();
  }
  std::optional<std::size_t> size_hint() const final { return 1; }

 protected:
  virtual Scan read_scan() = 0;

 private:
  bool done_ = false;
};

/// OctoMap's binary ScanGraph, node by node, posed as graph2tree poses it.
std::unique_ptr<ScanSource> open_graph_source(const std::filesystem::path& path);
/// One KITTI-layout .bin scan, posed by its line of poses.txt in the same folder.
std::unique_ptr<ScanSource> open_kitti_source(const std::filesystem::path& path);
/// One PLY cloud (ascii or binary little endian), posed by options.pose_file if given.
std::unique_ptr<ScanSource> open_ply_source(const std::filesystem::path& path, const ScanSourceOptions& options);
/// One "x y z" text cloud, posed by options.pose_file if given.
std::unique_ptr<ScanSource> open_xyz_source(const std::filesystem::path& path, const ScanSourceOptions& options);

}  // namespace octoray::detail
