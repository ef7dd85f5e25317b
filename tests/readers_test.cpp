// SPDX-License-Identifier: BSD-3-Clause
// Each scan reader gives the floats an independent parse (or liboctomap, for .graph) gives.
#include "support/octomap_oracle.hpp"
#include "support/scratch_dir.hpp"

#include "io/octomath_pose.hpp"

#include <octoray/io.hpp>

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace octoray {
namespace {

const std::string kSphericalScan = "/usr/share/doc/liboctomap-dev/examples/data/spherical_scan.graph";

std::string ouster(const std::string& name) { return test::test_data_dir() + "/ouster-os1-128/" + name; }
std::string small_gicp(const std::string& name) { return test::test_data_dir() + "/small-gicp/" + name; }

std::vector<Scan> read_all(const std::filesystem::path& path, const ScanSourceOptions& options = {}) {
  auto source = open_scan_source(path, options);
  std::vector<Scan> scans;
  while (auto scan = source->next()) scans.push_back(std::move(*scan));
  return scans;
}

std::array<std::uint32_t, 3> bits(const Eigen::Vector3f& p) {
  return {std::bit_cast<std::uint32_t>(p.x()), std::bit_cast<std::uint32_t>(p.y()),
          std::bit_cast<std::uint32_t>(p.z())};
}

/// Bit-for-bit equality (NaN included); reports the first differing point only.
void expect_same_points(const std::vector<Eigen::Vector3f>& actual, const std::vector<Eigen::Vector3f>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i) {
    if (bits(actual[i]) != bits(expected[i])) {
      ADD_FAILURE() << "point " << i << ": " << actual[i].transpose() << " != " << expected[i].transpose();
      return;
    }
  }
}

void expect_same_scans(const std::vector<Scan>& actual, const std::vector<Scan>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t k = 0; k < actual.size(); ++k) {
    SCOPED_TRACE("scan " + std::to_string(k));
    EXPECT_EQ(bits(actual[k].origin_world), bits(expected[k].origin_world));
    expect_same_points(actual[k].points_world, expected[k].points_world);
  }
}

/// The documented float pose: world_i = ((R_i0 x + R_i1 y) + R_i2 z) + t_i.
Eigen::Vector3f pose_point(const float (&m)[12], const Eigen::Vector3f& p) {
  Eigen::Vector3f out;
  for (int i = 0; i < 3; ++i) {
    float sum = m[4 * i] * p.x();
    sum += m[4 * i + 1] * p.y();
    sum += m[4 * i + 2] * p.z();
    out[i] = sum + m[4 * i + 3];
  }
  return out;
}

/// Row `row` of a text file of numbers, parsed with iostreams (not the library's parser).
std::vector<float> numbers_of_line(const std::string& path, std::size_t row) {
  std::ifstream in(path);
  std::string line;
  for (std::size_t i = 0; i <= row; ++i) std::getline(in, line);
  std::istringstream fields(line);
  std::vector<float> numbers;
  for (float value; fields >> value;) numbers.push_back(value);
  return numbers;
}

std::vector<float> floats_after(const std::string& bytes, std::size_t offset) {
  std::vector<float> values((bytes.size() - offset) / sizeof(float));
  std::memcpy(values.data(), bytes.data() + offset, values.size() * sizeof(float));
  return values;
}

TEST(GraphReader, StreamsOusterScansLikeGraph2tree) {
  const std::string path = ouster("scans.graph");
  EXPECT_EQ(open_scan_source(path)->size_hint(), std::optional<std::size_t>(3));
  expect_same_scans(read_all(path), test::load_graph_as_graph2tree(path));
}

// The reader's inlined pose against liboctomath's own Pose6D::transform, bit for bit, on
// poses and points no real log has: signed zeros, NaN, infinities, denormals, huge values,
// and quaternions that are not normalised. A NaN only has to be a NaN: which operand's NaN
// an operation returns (its sign) follows the operand order a compiler picks for a + b or
// a * b, and a non-finite point is skipped by mapping either way.
TEST(GraphReader, InlinedPoseEqualsOctomathBitForBit) {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float denormal = std::numeric_limits<float>::denorm_min();
  const std::vector<float> specials = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, nan, inf, -inf, denormal, -denormal,
                                       1e30f, -3e38f, 1e-30f, 0.1f, 12345.678f};
  std::mt19937 random(7);
  std::uniform_real_distribution<float> angle(-3.2f, 3.2f), coordinate(-100.0f, 100.0f);
  std::uniform_int_distribution<std::size_t> special(0, specials.size() - 1);

  std::vector<octomath::Pose6D> poses = {
      octomath::Pose6D(), octomath::Pose6D(octomath::Vector3(1, -2, 3), octomath::Quaternion(0.0f, 0.0f, 0.0f, 0.0f)),
      octomath::Pose6D(octomath::Vector3(-0.0f, nan, inf), octomath::Quaternion(2.0f, -1.0f, 0.5f, 3.0f)),
      octomath::Pose6D(octomath::Vector3(0, 0, 0), octomath::Quaternion(-0.0f, 1.0f, -0.0f, 0.0f))};
  for (int i = 0; i < 200; ++i)
    poses.emplace_back(coordinate(random), coordinate(random), coordinate(random), angle(random), angle(random),
                       angle(random));

  const auto expect_same = [](const Eigen::Vector3f& actual, const octomath::Vector3& expected, const char* how,
                               const octomath::Pose6D& pose, const Eigen::Vector3f& p) {
    for (int axis = 0; axis < 3; ++axis) {
      if (std::isnan(actual[axis]) && std::isnan(expected(axis))) continue;
      ASSERT_EQ(std::bit_cast<std::uint32_t>(actual[axis]), std::bit_cast<std::uint32_t>(expected(axis)))
          << how << ", axis " << axis << ", pose " << pose << ", point " << p.transpose();
    }
  };
  std::size_t compared = 0;
  for (const octomath::Pose6D& pose : poses) {
    const detail::OctomathPose inlined(pose);
    // 301 points: transform_all's groups of eight and its tail of five.
    std::vector<Eigen::Vector3f> points;
    for (int i = 0; i < 301; ++i) {
      const bool hostile = i % 3 == 0;
      points.push_back(hostile ? Eigen::Vector3f(specials[special(random)], specials[special(random)],
                                                 specials[special(random)])
                               : Eigen::Vector3f(coordinate(random), coordinate(random), coordinate(random)));
    }
    std::vector<Eigen::Vector3f> all = points;
    inlined.transform_all(all);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3f& p = points[i];
      const octomath::Vector3 expected = pose.transform(octomath::Vector3(p.x(), p.y(), p.z()));
      expect_same(inlined.transform(p), expected, "transform", pose, p);
      expect_same(all[i], expected, "transform_all", pose, p);
      ++compared;
    }
  }
  EXPECT_EQ(compared, poses.size() * 301);
}

TEST(GraphReader, StreamsSphericalScanLikeGraph2tree) {
  const auto scans = read_all(kSphericalScan);
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].points_world.size(), 10201u);
  expect_same_scans(scans, test::load_graph_as_graph2tree(kSphericalScan));
}

TEST(KittiReader, PosesEachScanByItsLineOfPosesTxt) {
  const auto graph = test::load_graph_as_graph2tree(ouster("scans.graph"));
  for (std::size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE("scan " + std::to_string(k));
    const std::string path = ouster("00000" + std::to_string(k) + ".bin");
    const std::vector<float> pose = numbers_of_line(ouster("poses.txt"), k);
    ASSERT_EQ(pose.size(), 12u);
    float m[12];
    std::copy(pose.begin(), pose.end(), m);

    const std::vector<float> raw = floats_after(test::read_file_bytes(path), 0);
    Scan expected;
    expected.origin_world = Eigen::Vector3f(m[3], m[7], m[11]);
    for (std::size_t i = 0; i + 3 < raw.size(); i += 4)
      expected.points_world.push_back(pose_point(m, Eigen::Vector3f(raw[i], raw[i + 1], raw[i + 2])));
    const auto scans = read_all(path);
    expect_same_scans(scans, {expected});

    // The .graph holds the same scans with a quaternion pose: equal up to float rounding,
    // which pins the line index, the row-major order and the sensor -> world direction.
    ASSERT_EQ(scans[0].points_world.size(), graph[k].points_world.size());
    float max_difference_m = (scans[0].origin_world - graph[k].origin_world).cwiseAbs().maxCoeff();
    for (std::size_t i = 0; i < graph[k].points_world.size(); ++i)
      max_difference_m = std::max(
          max_difference_m, (scans[0].points_world[i] - graph[k].points_world[i]).cwiseAbs().maxCoeff());
    EXPECT_LT(max_difference_m, 1e-3f);
  }
}

TEST(KittiReader, DropsNoReturnsAndPassesNanOn) {
  test::ScratchDir dir;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float records[][4] = {{1, 2, 3, 9}, {0, 0, 0, 9}, {nan, 1, 1, 9}, {-0.0f, 0, 0, 9}, {4, 5, 6, 0}};
  dir.write("000001.bin", std::string(reinterpret_cast<const char*>(records), sizeof records));
  dir.write("poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 10 0 1 0 20 0 0 1 30\n");
  const auto scans = read_all(dir / "000001.bin");
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].origin_world, Eigen::Vector3f(10, 20, 30));
  ASSERT_EQ(scans[0].points_world.size(), 3u);
  EXPECT_EQ(scans[0].points_world[0], Eigen::Vector3f(11, 22, 33));
  EXPECT_TRUE(std::isnan(scans[0].points_world[1].x()));
  EXPECT_EQ(scans[0].points_world[2], Eigen::Vector3f(14, 25, 36));
}

/// The x y z of small_gicp's binary PLY (float x y z intensity), parsed by hand.
std::vector<Eigen::Vector3f> small_gicp_points(const std::string& name) {
  const std::string bytes = test::read_file_bytes(small_gicp(name));
  const std::string end = "end_header\n";
  const std::vector<float> values = floats_after(bytes, bytes.find(end) + end.size());
  std::vector<Eigen::Vector3f> points;
  for (std::size_t i = 0; i + 3 < values.size(); i += 4) {
    const Eigen::Vector3f p(values[i], values[i + 1], values[i + 2]);
    if (p != Eigen::Vector3f::Zero()) points.push_back(p);
  }
  return points;
}

TEST(PlyReader, BinaryLittleEndianDropsNoReturns) {
  const auto expected = small_gicp_points("source.ply");
  EXPECT_EQ(expected.size(), 69792u - 5107u);
  const auto scans = read_all(small_gicp("source.ply"));
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].origin_world, Eigen::Vector3f::Zero());
  expect_same_points(scans[0].points_world, expected);
}

TEST(PlyReader, PoseFileMovesPointsAndOrigin) {
  std::ifstream in(small_gicp("T_target_source.txt"));
  float m[16];
  for (float& value : m) ASSERT_TRUE(in >> value);
  ScanSourceOptions options;
  options.pose_file = small_gicp("T_target_source.txt");
  const auto scans = read_all(small_gicp("source.ply"), options);
  ASSERT_EQ(scans.size(), 1u);
  float rows[12];
  std::copy(m, m + 12, rows);
  EXPECT_EQ(scans[0].origin_world, Eigen::Vector3f(m[3], m[7], m[11]));
  std::vector<Eigen::Vector3f> expected;
  for (const auto& p : small_gicp_points("source.ply")) expected.push_back(pose_point(rows, p));
  expect_same_points(scans[0].points_world, expected);
}

TEST(PlyReader, AsciiGivesTheSameFloatsAsBinary) {
  test::ScratchDir dir;
  const std::string bytes = test::read_file_bytes(small_gicp("target.ply"));
  const std::string end = "end_header\n";
  const std::vector<float> values = floats_after(bytes, bytes.find(end) + end.size());
  std::string text = "ply\r\nformat ascii 1.0\r\ncomment converted\r\nelement vertex " +
                     std::to_string(values.size() / 4) +
                     "\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\nproperty float intensity\r\n"
                     "end_header\r\n";
  char row[160];
  for (std::size_t i = 0; i + 3 < values.size(); i += 4) {
    std::snprintf(row, sizeof row, "%.9g %.9g %.9g %.9g\r\n", values[i], values[i + 1], values[i + 2], values[i + 3]);
    text += row;
  }
  const auto ascii = read_all(dir.write("target_ascii.ply", text));
  const auto binary = read_all(small_gicp("target.ply"));
  expect_same_scans(ascii, binary);
}

template <typename T>
void append(std::string& bytes, T value) {
  bytes.append(reinterpret_cast<const char*>(&value), sizeof value);
}

TEST(PlyReader, SkipsOtherPropertiesAndElementsByTheirTypes) {
  const std::string header_tail =
      "comment typed\n"
      "element camera 2\nproperty uchar id\nproperty float fx\n"
      "element vertex 3\nproperty uchar red\nproperty double x\nproperty short s\nproperty float32 y\n"
      "property int i\nproperty float z\nproperty float64 extra\n"
      "element face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  struct Row { double x; float y, z; };
  const Row rows[] = {{1.5, -2.25f, 3.125f}, {0.0, 0.0f, 0.0f}, {0.001, 7.0f, nan}};

  std::string binary = "ply\nformat binary_little_endian 1.0\n" + header_tail;
  for (int c = 0; c < 2; ++c) {
    append<std::uint8_t>(binary, 7);
    append<float>(binary, 500.0f);
  }
  for (const Row& row : rows) {
    append<std::uint8_t>(binary, 255);
    append<double>(binary, row.x);
    append<std::int16_t>(binary, -3);
    append<float>(binary, row.y);
    append<std::int32_t>(binary, 123456);
    append<float>(binary, row.z);
    append<double>(binary, 1e300);
  }
  append<std::uint8_t>(binary, 3);
  for (std::int32_t index = 0; index < 3; ++index) append(binary, index);

  const std::string ascii = "ply\nformat ascii 1.0\n" + header_tail +
                            "7 500\n7 500\n255 1.5 -3 -2.25 123456 3.125 1e300\n\n"
                            "255 0 -3 0 123456 0 1e300\n255 0.001 -3 7 123456 nan 1e300\n3 0 1 2\n";
  test::ScratchDir dir;
  for (const auto& [name, bytes] : {std::pair{"typed_binary.ply", binary}, std::pair{"typed_ascii.ply", ascii}}) {
    SCOPED_TRACE(name);
    const auto scans = read_all(dir.write(name, bytes));
    ASSERT_EQ(scans.size(), 1u);
    ASSERT_EQ(scans[0].points_world.size(), 2u);
    EXPECT_EQ(scans[0].points_world[0], Eigen::Vector3f(1.5f, -2.25f, 3.125f));
    EXPECT_EQ(scans[0].points_world[1].x(), static_cast<float>(0.001));
    EXPECT_EQ(scans[0].points_world[1].y(), 7.0f);
    EXPECT_TRUE(std::isnan(scans[0].points_world[1].z()));
  }
}

TEST(XyzReader, ReadsColumnsSkipsCommentsAndUsesTheOrigin) {
  test::ScratchDir dir;
  const auto path = dir.write("cloud.xyz",
                              "# x y z\n1 2 3\n   \n\t4.5 -6 7 99 extra  # trailing comment\nnan 1 2\n+1e2 0 0\n0 0 0\n");
  ScanSourceOptions options;
  options.origin = Eigen::Vector3f(1, 2, 3);
  auto source = open_scan_source(path, options);
  EXPECT_EQ(source->size_hint(), std::optional<std::size_t>(1));
  const auto scan = source->next();
  ASSERT_TRUE(scan);
  EXPECT_FALSE(source->next());
  EXPECT_EQ(scan->origin_world, Eigen::Vector3f(1, 2, 3));
  ASSERT_EQ(scan->points_world.size(), 5u);
  EXPECT_EQ(scan->points_world[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(scan->points_world[1], Eigen::Vector3f(4.5f, -6, 7));
  EXPECT_TRUE(std::isnan(scan->points_world[2].x()));
  EXPECT_EQ(scan->points_world[3], Eigen::Vector3f(100, 0, 0));
  // Unlike .bin and .ply, (0, 0, 0) marks nothing in .xyz: the origin is the user's.
  EXPECT_EQ(scan->points_world[4], Eigen::Vector3f::Zero());
}

TEST(XyzReader, PoseFileMovesPointsAndTheGivenOrigin) {
  test::ScratchDir dir;
  const auto pose = dir.write("pose.txt", "# T_world_sensor\n0 -1 0 10\n1 0 0 20\n0 0 1 30\n0 0 0 1\n");
  ScanSourceOptions options;
  options.origin = Eigen::Vector3f(1, 0, 0);
  options.pose_file = pose;
  const auto scans = read_all(dir.write("cloud.xyz", "1 2 3\n"), options);
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].origin_world, Eigen::Vector3f(10, 21, 30));
  ASSERT_EQ(scans[0].points_world.size(), 1u);
  EXPECT_EQ(scans[0].points_world[0], Eigen::Vector3f(8, 21, 33));
}

}  // namespace
}  // namespace octoray
