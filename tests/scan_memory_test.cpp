// SPDX-License-Identifier: BSD-3-Clause
// A scan file whose points could not fit in memory is refused with an IoError before the
// reader allocates (with overcommit a huge reserve() would "succeed" and the process be
// killed later). The files are sparse: 4 TiB of size, no disk blocks.
#include "support/scratch_dir.hpp"

#include <octoray/io.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace octoray {
namespace {

constexpr std::uintmax_t kSparseBytes = std::uintmax_t{1} << 42;  // 4 TiB, 275 G points

std::string open_and_read_error(const std::filesystem::path& path) {
  try {
    auto source = open_scan_source(path);
    while (source->next()) {
    }
  } catch (const IoError& error) {
    return error.what();
  }
  return "";
}

TEST(ScanMemory, KittiScanLargerThanMemoryIsRefusedBeforeReading) {
  test::ScratchDir dir;
  dir.write("poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n");
  const auto bin = dir.write("000000.bin", "");
  std::filesystem::resize_file(bin, kSparseBytes);
  const std::string text = open_and_read_error(bin);
  EXPECT_NE(text.find("000000.bin: a scan of 274877906944 points needs 3072.0 GiB, more than the"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("of memory of this machine"), std::string::npos) << text;
}

TEST(ScanMemory, PlyVertexCountLargerThanMemoryNamesTheElementLine) {
  test::ScratchDir dir;
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 274877906944\n"
      "property float x\nproperty float y\nproperty float z\nproperty float w\nend_header\n";
  const auto ply = dir.write("huge.ply", header);
  std::filesystem::resize_file(ply, header.size() + kSparseBytes);
  const std::string text = open_and_read_error(ply);
  EXPECT_NE(text.find("huge.ply:3: element vertex: a scan of 274877906944 points"), std::string::npos) << text;
}

}  // namespace
}  // namespace octoray
