// SPDX-License-Identifier: BSD-3-Clause
// One "x y z" text cloud: one point a line, further columns ignored, blank lines and
// '#' comments skipped. The file holds no sensor pose: ScanSourceOptions gives it.
#include "io/input_file.hpp"
#include "io/pose_files.hpp"
#include "io/scan_memory.hpp"
#include "io/scan_readers.hpp"
#include "io/text_numbers.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

namespace octoray::detail {

namespace {

class XyzSource final : public SingleScanSource {
 public:
  XyzSource(const std::filesystem::path& path, const ScanSourceOptions& options)
      : name_(path.string()), in_(open_input_file(path)) {
    pose_ = OptionalPose(options.pose_file, options.origin);
  }

  Scan read_scan() override {
    Scan scan;
    scan.origin_world = pose_.origin_world;
    std::string line;
    std::vector<std::string_view> fields;
    for (std::size_t line_number = 1; std::getline(in_, line); ++line_number) {
      split_fields(std::string_view(line).substr(0, line.find('#')), fields);
      if (fields.empty()) continue;
      const std::string place = text_place(name_, line_number);
      if (fields.size() < 3) throw IoError(place + "expected x y z, found " + std::to_string(fields.size()) + " values");
      Eigen::Vector3f p_sensor;
      for (int axis = 0; axis < 3; ++axis) {
        const auto value = parse_float(fields[axis]);
        if (!value) throw IoError(place + "bad number " + quote_token(fields[axis]));
        p_sensor[axis] = *value;
      }
      // The point count is known only at the end: check each doubling of the buffer.
      if (scan.points_world.size() == scan.points_world.capacity())
        check_scan_fits_memory(2 * scan.points_world.size() + 1, place.substr(0, place.size() - 2));
      scan.points_world.push_back(pose_.to_world(p_sensor));
    }
    if (in_.bad()) throw IoError(name_ + ": read failed: " + std::strerror(errno));
    return scan;
  }

 private:
  std::string name_;
  std::ifstream in_;
  OptionalPose pose_;
};

}  // namespace

std::unique_ptr<ScanSource> open_xyz_source(const std::filesystem::path& path, const ScanSourceOptions& options) {
  return std::make_unique<XyzSource>(path, options);
}

}  // namespace octoray::detail
