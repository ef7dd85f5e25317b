// SPDX-License-Identifier: BSD-3-Clause
// Picks the reader of a scan file by its extension.
#include "io/input_file.hpp"
#include "io/scan_readers.hpp"
#include "io/text_numbers.hpp"

#include <algorithm>
#include <cctype>
#include <string>

namespace octoray {

namespace {

/// Every reader, with an allocation failure reported under the file's name.
class NamedSource final : public ScanSource {
 public:
  NamedSource(std::filesystem::path path, std::unique_ptr<ScanSource> source)
      : path_(std::move(path)), source_(std::move(source)) {}
  std::optional<Scan> next() override { return detail::naming_out_of_memory(path_, [&] { return source_->next(); }); }
  std::optional<std::size_t> size_hint() const override { return source_->size_hint(); }

 private:
  std::filesystem::path path_;
  std::unique_ptr<ScanSource> source_;
};

std::unique_ptr<ScanSource> open_by_extension(const std::filesystem::path& path, const ScanSourceOptions& options) {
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
  throw IoError(path.string() + ": unknown scan format " + detail::quote_token(extension) +
                " (use .graph, .bin, .ply or .xyz)");
}

}  // namespace

std::unique_ptr<ScanSource> open_scan_source(const std::filesystem::path& path, const ScanSourceOptions& options) {
  return std::make_unique<NamedSource>(
      path, detail::naming_out_of_memory(path, [&] { return open_by_extension(path, options); }));
}

}  // namespace octoray
