// SPDX-License-Identifier: BSD-3-Clause
// One KITTI-layout scan: NNNNNN.bin holds little-endian float32 records x y z w in the
// sensor frame (w, intensity or range, is not needed); its pose is line NNNNNN (0-based)
// of poses.txt in the same folder, 12 numbers, the row-major 3x4 [R|t] sensor -> world.
#include "io/binary_file.hpp"
#include "io/pose_files.hpp"
#include "io/scan_memory.hpp"
#include "io/scan_readers.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <vector>

namespace octoray::detail {

namespace {

static_assert(std::endian::native == std::endian::little, ".bin scans are read as little endian");

constexpr std::uint64_t kRecordBytes = 4 * sizeof(float);
constexpr std::uint64_t kRecordsPerChunk = 1 << 16;

/// The scan index is the number the file name ends with (000003.bin -> 3).
std::size_t scan_index(const std::filesystem::path& path) {
  const std::string stem = path.stem().string();
  std::size_t digits_begin = stem.size();
  while (digits_begin > 0 && stem[digits_begin - 1] >= '0' && stem[digits_begin - 1] <= '9') --digits_begin;
  std::size_t index = 0;
  const char* end = stem.data() + stem.size();
  if (digits_begin == stem.size() || std::from_chars(stem.data() + digits_begin, end, index).ec != std::errc())
    throw IoError(path.string() +
                  ": the file name must end in the scan number (as 000003.bin), which picks its line of poses.txt");
  return index;
}

class KittiSource final : public SingleScanSource {
 public:
  explicit KittiSource(const std::filesystem::path& path) : file_(path) {
    if (file_.size() % kRecordBytes != 0)
      file_.fail_at(file_.size() - file_.size() % kRecordBytes,
                    "truncated record: the size " + std::to_string(file_.size()) + " is not a multiple of 16 (x y z w float32)");
    check_scan_fits_memory(file_.size() / kRecordBytes, file_.name());
    T_world_sensor_ = read_kitti_pose(path.parent_path() / "poses.txt", scan_index(path), path.filename().string());
  }

  Scan read_scan() override {
    Scan scan;
    scan.origin_world = Eigen::Vector3f(T_world_sensor_.translation_m[0], T_world_sensor_.translation_m[1],
                                        T_world_sensor_.translation_m[2]);
    const std::uint64_t record_count = file_.size() / kRecordBytes;
    scan.points_world.reserve(record_count);
    std::vector<float> chunk;
    for (std::uint64_t first = 0; first < record_count; first += kRecordsPerChunk) {
      const std::uint64_t count = std::min(kRecordsPerChunk, record_count - first);
      chunk.resize(count * 4);
      file_.read(chunk.data(), count * kRecordBytes, "points");
      for (std::uint64_t i = 0; i < count; ++i) {
        const Eigen::Vector3f p_sensor(chunk[4 * i], chunk[4 * i + 1], chunk[4 * i + 2]);
        // (0, 0, 0) is how these files mark a beam with no return.
        if (p_sensor.x() == 0.0f && p_sensor.y() == 0.0f && p_sensor.z() == 0.0f) continue;
        scan.points_world.push_back(T_world_sensor_.apply(p_sensor));
      }
    }
    return scan;
  }

 private:
  BinaryFile file_;
  PoseF T_world_sensor_;
};

}  // namespace

std::unique_ptr<ScanSource> open_kitti_source(const std::filesystem::path& path) {
  return std::make_unique<KittiSource>(path);
}

}  // namespace octoray::detail
