// SPDX-License-Identifier: BSD-3-Clause
// Truncated, corrupt or absurd scan files each give one IoError naming the file and the
// place (line or byte offset); none gives bad_alloc or a silently short scan.
#include "support/octomap_oracle.hpp"
#include "support/scratch_dir.hpp"

#include <octoray/io.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

namespace octoray {
namespace {

const std::string kSphericalScan = "/usr/share/doc/liboctomap-dev/examples/data/spherical_scan.graph";

std::string ouster(const std::string& name) { return test::test_data_dir() + "/ouster-os1-128/" + name; }
std::string small_gicp(const std::string& name) { return test::test_data_dir() + "/small-gicp/" + name; }

/// The message of the IoError that opening `path` and reading all its scans throws, or ""
/// when none is thrown (any other exception fails the test).
std::string io_error_of(const std::filesystem::path& path, const ScanSourceOptions& options = {}) {
  try {
    auto source = open_scan_source(path, options);
    while (source->next()) {
    }
  } catch (const IoError& error) {
    return error.what();
  }
  return "";
}

#define EXPECT_IO_ERROR(message, file, place)                                         \
  do {                                                                                \
    const std::string text = (message);                                               \
    EXPECT_NE(text.find(file), std::string::npos) << "no file name in: " << text;     \
    EXPECT_NE(text.find(place), std::string::npos) << "no '" << (place) << "' in: " << text; \
    EXPECT_EQ(text.find('\n'), std::string::npos) << "not one line: " << text;        \
  } while (false)

std::string with_uint32(std::string bytes, std::size_t offset, std::uint32_t value) {
  std::memcpy(bytes.data() + offset, &value, sizeof value);
  return bytes;
}

TEST(GraphReaderErrors, TruncatedFileNamesTheNodeOffset) {
  test::ScratchDir dir;
  const std::string graph = test::read_file_bytes(kSphericalScan);
  EXPECT_IO_ERROR(io_error_of(dir.write("empty.graph", "")), "empty.graph", "byte 0: truncated node count");
  EXPECT_IO_ERROR(io_error_of(dir.write("header.graph", graph.substr(0, 6))), "header.graph", "byte 0: claims 1 scan nodes");
  // In the points, in the pose and in the id: node 0's claim no longer fits the file.
  for (const std::size_t size : {std::size_t{4 + 4 + 28 * 100 + 5}, graph.size() - 4 - 40, graph.size() - 4 - 2}) {
    SCOPED_TRACE(size);
    EXPECT_IO_ERROR(io_error_of(dir.write("cut.graph", graph.substr(0, size))), "cut.graph",
                    "byte 4: node 0 claims 10201 points");
  }
}

TEST(GraphReaderErrors, MissingLaterNodeIsAnErrorNotAShortLog) {
  test::ScratchDir dir;
  const std::string graph = test::read_file_bytes(ouster("scans.graph"));
  const std::size_t node2_offset = 6020260;  // 4 + two nodes of 4 + 28 n + 68 bytes
  auto source = open_scan_source(dir.write("two.graph", graph.substr(0, node2_offset)));
  EXPECT_TRUE(source->next());
  EXPECT_TRUE(source->next());
  try {
    source->next();
    ADD_FAILURE() << "no error for the missing node 2";
  } catch (const IoError& error) {
    EXPECT_IO_ERROR(error.what(), "two.graph", "byte 6020260: truncated point count of node 2");
  }
  EXPECT_IO_ERROR(io_error_of(dir.write("cut.graph", graph.substr(0, node2_offset + 1000))), "cut.graph",
                  "byte 6020260: node 2 claims 107532 points");
  // The edges after the nodes are not needed: a lost edge count is no error.
  EXPECT_EQ(io_error_of(dir.write("no_edges.graph", graph.substr(0, graph.size() - 4))), "");
}

TEST(GraphReaderErrors, AbsurdCountsAreRejectedBeforeAllocating) {
  test::ScratchDir dir;
  const std::string graph = test::read_file_bytes(kSphericalScan);
  EXPECT_IO_ERROR(io_error_of(dir.write("nodes.graph", with_uint32(graph, 0, 0xFFFFFFFFu))), "nodes.graph",
                  "byte 0: claims 4294967295 scan nodes");
  EXPECT_IO_ERROR(io_error_of(dir.write("points.graph", with_uint32(graph, 4, 0xFFFFFFFFu))), "points.graph",
                  "byte 4: node 0 claims 4294967295 points");
}

TEST(GraphReaderErrors, FlippedBytesInRecordTagsAreCorruption) {
  test::ScratchDir dir;
  std::string graph = test::read_file_bytes(kSphericalScan);
  const std::size_t point5_tag = 4 + 4 + 28 * 5;
  graph[point5_tag] = static_cast<char>(graph[point5_tag] ^ 0x40);
  EXPECT_IO_ERROR(io_error_of(dir.write("point.graph", graph)), "point.graph",
                  "byte " + std::to_string(point5_tag) + ": node 0 point 5 starts with 67");
  graph = test::read_file_bytes(kSphericalScan);
  const std::size_t rotation_tag = graph.size() - 4 - 4 - 36;  // edge count, id, then the rotation
  graph[rotation_tag] = static_cast<char>(0xFF);
  EXPECT_IO_ERROR(io_error_of(dir.write("pose.graph", graph)), "pose.graph",
                  "byte " + std::to_string(rotation_tag) + ": rotation of node 0");
}

TEST(KittiReaderErrors, PartialRecordNamesItsByteOffset) {
  test::ScratchDir dir;
  const std::string bin = test::read_file_bytes(ouster("000000.bin"));
  dir.write("poses.txt", test::read_file_bytes(ouster("poses.txt")));
  const auto path = dir.write("000000.bin", bin.substr(0, bin.size() - 5));
  EXPECT_IO_ERROR(io_error_of(path), "000000.bin", "byte " + std::to_string(bin.size() - 16) + ": truncated record");
}

TEST(KittiReaderErrors, MissingPosesFileOrLineNamesPosesTxt) {
  test::ScratchDir dir;
  const float xyzw[4] = {1, 2, 3, 0};
  const std::string record(reinterpret_cast<const char*>(xyzw), sizeof xyzw);
  const auto bin = dir.write("000002.bin", record);
  EXPECT_IO_ERROR(io_error_of(bin), "poses.txt", "cannot open");

  dir.write("poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 0\n");
  EXPECT_IO_ERROR(io_error_of(bin), "poses.txt:3:", "no pose for 000002.bin (the file has 2 lines)");

  dir.write("poses.txt", "\n\n1 0 0 0 0 1 0 0 0 0 1\n");
  EXPECT_IO_ERROR(io_error_of(bin), "poses.txt:3:", "expected 12 numbers");

  dir.write("poses.txt", "\n\n1 0 0 0 0 1 0 0 0 0 1 0.5.5\n");
  EXPECT_IO_ERROR(io_error_of(bin), "poses.txt:3:", "bad number '0.5.5'");

  dir.write("poses.txt", "\n\n1 0 0 0 0 1 0 0 0 0 1 0\n");
  EXPECT_EQ(io_error_of(bin), "");
  EXPECT_IO_ERROR(io_error_of(dir.write("scan.bin", record)), "scan.bin", "must end in the scan number");
}

TEST(PlyReaderErrors, TruncatedOrAbsurdVertexCountNamesTheDataOffset) {
  test::ScratchDir dir;
  const std::string ply = test::read_file_bytes(small_gicp("source.ply"));
  const std::size_t data_offset = ply.find("end_header\n") + 11;
  EXPECT_IO_ERROR(io_error_of(dir.write("cut.ply", ply.substr(0, 600000))), "cut.ply",
                  "byte " + std::to_string(data_offset) + ": element vertex claims 69792 vertices");

  std::string absurd = ply;
  absurd.replace(absurd.find("vertex 69792"), 12, "vertex 99999999999999");
  EXPECT_IO_ERROR(io_error_of(dir.write("absurd.ply", absurd)), "absurd.ply", "claims 99999999999999 vertices");
  EXPECT_IO_ERROR(io_error_of(dir.write("header.ply", ply.substr(0, data_offset - 11))), "header.ply",
                  "no end_header");
}

TEST(PlyReaderErrors, UnsupportedHeadersNameTheirLine) {
  test::ScratchDir dir;
  const auto error_of = [&](const std::string& header) {
    return io_error_of(dir.write("bad.ply", "ply\n" + header + "end_header\n" + std::string(64, '\0')));
  };
  EXPECT_IO_ERROR(error_of("format binary_big_endian 1.0\nelement vertex 1\nproperty float x\n"), "bad.ply:2:",
                  "binary_big_endian PLY is not supported");
  EXPECT_IO_ERROR(error_of("format binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                           "property float z\nproperty list uchar int n\n"),
                  "bad.ply:3:", "list property 'n' in vertex");
  EXPECT_IO_ERROR(error_of("format ascii 1.0\nelement vertex 1\nproperty int x\nproperty float y\nproperty float z\n"),
                  "bad.ply:3:", "'x' must be float or double");
  EXPECT_IO_ERROR(error_of("format ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"), "bad.ply:3:",
                  "lacks one of the properties x, y, z");
  EXPECT_IO_ERROR(error_of("format ascii 1.0\nelement face 1\n"), "bad.ply", "no vertex element");
  EXPECT_IO_ERROR(error_of("format ascii 1.0\nelement vertex -1\n"), "bad.ply:3:", "bad element count");
  EXPECT_IO_ERROR(error_of("format ascii 1.0\nproperty float x\n"), "bad.ply:3:", "property before any element");
  EXPECT_IO_ERROR(io_error_of(dir.write("not.ply", "solid cube\n")), "not.ply:1:", "not a PLY file");
}

TEST(PlyReaderErrors, AsciiRowsNameTheirLine) {
  test::ScratchDir dir;
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  EXPECT_IO_ERROR(io_error_of(dir.write("word.ply", header + "1 2 3\n4 abc 6\n7 8 9\n")), "word.ply:9:",
                  "bad number 'abc'");
  EXPECT_IO_ERROR(io_error_of(dir.write("short.ply", header + "1 2 3\n4 5\n7 8 9\n\n\n")), "short.ply:9:",
                  "expected 3 values in a vertex row, found 2");
  std::string more = header;
  more.replace(more.find("vertex 3"), 8, "vertex 4");
  EXPECT_IO_ERROR(io_error_of(dir.write("ends.ply", more + "1 2 3\n4 5 6\n7 8 9\n" + std::string(30, ' ') + "\n")),
                  "ends.ply:11:", "file ends after 3 of 4 vertices");
  more.replace(more.find("vertex 4"), 8, "vertex 4000");
  EXPECT_IO_ERROR(io_error_of(dir.write("absurd.ply", more + "1 2 3\n")), "absurd.ply:8:",
                  "claims 4000 vertices but only 6 bytes follow the header");
}

TEST(PoseFileErrors, MalformedMatrixNamesTheFile) {
  test::ScratchDir dir;
  const auto cloud = dir.write("cloud.xyz", "1 2 3\n");
  ScanSourceOptions options;
  options.pose_file = dir.write("pose.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0\n");
  EXPECT_IO_ERROR(io_error_of(cloud, options), "pose.txt", "expected 16 numbers (a 4x4 matrix), found 15");
  options.pose_file = dir.write("pose.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1\n");
  EXPECT_IO_ERROR(io_error_of(cloud, options), "pose.txt:4:", "last row of the pose must be 0 0 0 1");
  options.pose_file = dir.write("pose.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1 0\n");
  EXPECT_IO_ERROR(io_error_of(cloud, options), "pose.txt:4:", "more than 16 numbers");
  options.pose_file = dir / "missing_pose.txt";
  EXPECT_IO_ERROR(io_error_of(small_gicp("source.ply"), options), "missing_pose.txt", "cannot open");
}

TEST(XyzReaderErrors, BadLinesNameTheirLine) {
  test::ScratchDir dir;
  EXPECT_IO_ERROR(io_error_of(dir.write("cloud.xyz", "# header\n1 2 3\n1 2 x3\n")), "cloud.xyz:3:", "bad number 'x3'");
  EXPECT_IO_ERROR(io_error_of(dir.write("cloud.xyz", "1 2 3\n1 2\n")), "cloud.xyz:2:", "expected x y z, found 2 values");
  EXPECT_IO_ERROR(io_error_of(dir.write("cloud.xyz", "1 2 1e999\n")), "cloud.xyz:1:", "bad number '1e999'");
}

TEST(ScanSourceErrors, UnknownMissingOrMisusedFilesNameTheFile) {
  test::ScratchDir dir;
  EXPECT_IO_ERROR(io_error_of(dir.write("scan.pcd", "x")), "scan.pcd", "unknown scan format '.pcd'");
  EXPECT_IO_ERROR(io_error_of(dir / "missing.graph"), "missing.graph", "cannot open");
  EXPECT_IO_ERROR(io_error_of(dir / "missing.ply"), "missing.ply", "cannot open");
  EXPECT_IO_ERROR(io_error_of(dir / "missing.xyz"), "missing.xyz", "cannot open");
  ScanSourceOptions options;
  options.pose_file = small_gicp("T_target_source.txt");
  EXPECT_IO_ERROR(io_error_of(kSphericalScan, options), "spherical_scan.graph", "a pose file applies to .ply and .xyz");
}

}  // namespace
}  // namespace octoray
