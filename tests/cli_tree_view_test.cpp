// SPDX-License-Identifier: BSD-3-Clause
// `octoray query`, `export` and `render` on a real map, against liboctomap reading the
// same file: OcTree::search(key, depth), octree2pointcloud's loop, the leaves at a depth.
#include "support/cli_expect.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <octomap/OcTree.h>
#include <png.h>

#include <array>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

namespace octoray::test {
namespace {

const std::string kOusterGraph = std::string(OCTORAY_TEST_DATA_DIR) + "/ouster-os1-128/scans.graph";

/// One Ouster map at 0.2 m (.ot with its log-odds, .bt as octree2pointcloud reads), shared
/// by the tests of this file and read by liboctomap.
class CliTreeViewTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir();
    for (const char* name : {"map.ot", "map.bt"}) {
      const CommandResult mapped =
          run_octoray({"map", kOusterGraph, "-o", *dir_ / name, "--resolution", "0.2", "--max-range", "30"});
      ASSERT_EQ(mapped.exit_code, 0) << mapped.err;
    }
    std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(*dir_ / "map.ot"));
    ot_.reset(dynamic_cast<octomap::OcTree*>(read.release()));
    ASSERT_NE(ot_, nullptr);
    bt_ = std::make_unique<octomap::OcTree>(0.1);
    ASSERT_TRUE(bt_->readBinary(*dir_ / "map.bt"));
  }
  static void TearDownTestSuite() {
    ot_.reset();
    bt_.reset();
    delete dir_;
  }
  static ScratchDir* dir_;
  static std::unique_ptr<octomap::OcTree> ot_, bt_;
};
ScratchDir* CliTreeViewTest::dir_ = nullptr;
std::unique_ptr<octomap::OcTree> CliTreeViewTest::ot_, CliTreeViewTest::bt_;

/// "name value" lines of `query`'s output.
std::map<std::string, std::string> fields_of(const std::string& out) {
  std::map<std::string, std::string> fields;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    const auto space = line.find(' ');
    fields[line.substr(0, space)] = line.substr(line.find_first_not_of(' ', space));
  }
  return fields;
}

std::string text_of(double value) {
  std::ostringstream text;
  text.precision(17);
  text << value;
  return text.str();
}

TEST_F(CliTreeViewTest, QueryEqualsOctomapSearchAtEveryDepth) {
  // Points on occupied and free leaves, between voxels, and above the map (unknown).
  std::vector<octomap::point3d> points;
  int occupied = 0, free = 0;
  for (auto it = ot_->begin_leafs(); it != ot_->end_leafs() && (occupied < 3 || free < 3); ++it) {
    const bool is_occupied = ot_->isNodeOccupied(*it);
    if ((is_occupied ? occupied : free) >= 3 || it.getDepth() != 16) continue;
    ++(is_occupied ? occupied : free);
    points.push_back(it.getCoordinate());
  }
  points.push_back({1.05f, -2.37f, 0.13f});
  points.push_back({0.0f, 0.0f, 200.0f});
  int unknown = 0;
  for (const octomap::point3d& point : points) {
    for (int depth : {16, 15, 13, 10, 5, 1}) {
      SCOPED_TRACE("point " + text_of(point.x()) + " " + text_of(point.y()) + " " + text_of(point.z()) +
                   ", depth " + std::to_string(depth));
      const CommandResult result = run_octoray(
          {"query", *dir_ / "map.ot", text_of(point.x()), text_of(point.y()), text_of(point.z()), "--depth",
           std::to_string(depth)});
      ASSERT_EQ(result.exit_code, 0) << result.err;
      auto fields = fields_of(result.out);
      const octomap::OcTreeKey key = ot_->coordToKey(point);
      const octomap::OcTreeNode* node = ot_->search(key, depth);
      if (!node) {
        ++unknown;
        EXPECT_EQ(fields["state"], "unknown");
        EXPECT_EQ(fields["depth"], std::to_string(depth));
        continue;
      }
      EXPECT_EQ(fields["state"], ot_->isNodeOccupied(node) ? "occupied" : "free");
      EXPECT_EQ(std::stof(fields["log_odds"]), node->getLogOdds());
      EXPECT_NEAR(std::stod(fields["probability"]), node->getOccupancy(), 1e-8);
      // The node's depth: the shallowest depth at which search still finds this node.
      int found_depth = depth;
      while (found_depth > 1 && ot_->search(key, found_depth - 1) == node) --found_depth;
      EXPECT_EQ(fields["depth"], std::to_string(found_depth));
      EXPECT_DOUBLE_EQ(std::stod(fields["size_m"]), ot_->getNodeSize(found_depth));
      const octomap::point3d centre = ot_->keyToCoord(ot_->adjustKeyAtDepth(key, found_depth), found_depth);
      std::istringstream centre_text(fields["centre_m"]);
      double x = 0, y = 0, z = 0;
      centre_text >> x >> y >> z;
      EXPECT_FLOAT_EQ(float(x), centre.x());
      EXPECT_FLOAT_EQ(float(y), centre.y());
      EXPECT_FLOAT_EQ(float(z), centre.z());
    }
  }
  EXPECT_GT(unknown, 0) << "the point above the map should be unknown at the fine depths";
  EXPECT_LT(unknown, int(points.size()) * 6);
}

using PointSet = std::set<std::array<float, 3>>;

/// The vertices of a binary PLY of float x y z, as `export` writes it.
PointSet read_ply_points(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t count = 0;
  while (std::getline(in, line) && line != "end_header")
    if (line.rfind("element vertex ", 0) == 0) count = std::stoul(line.substr(15));
  PointSet points;
  for (std::size_t i = 0; i < count; ++i) {
    std::array<float, 3> p;
    in.read(reinterpret_cast<char*>(p.data()), sizeof p);
    EXPECT_TRUE(in.good()) << path << ": short at vertex " << i;
    points.insert(p);
  }
  EXPECT_EQ(points.size(), count) << "duplicate points in " << path;
  EXPECT_EQ(in.peek(), std::char_traits<char>::eof()) << path << " has bytes after its vertices";
  return points;
}

/// octree2pointcloud's loop (octomap/src/octree2pointcloud.cpp): `begin(res)` with res
/// converted to a depth of 0, i.e. every leaf; occupied ones as float centres. Debian 12's
/// octomap-tools does not ship that program, so its loop runs here on the same tree.
PointSet octree2pointcloud(const octomap::OcTree& tree, int depth, bool occupied) {
  PointSet points;
  for (auto it = tree.begin(depth == 16 ? 0 : depth); it != tree.end(); ++it)
    if (tree.isNodeOccupied(*it) == occupied) points.insert({float(it.getX()), float(it.getY()), float(it.getZ())});
  return points;
}

TEST_F(CliTreeViewTest, ExportEqualsOctree2pointcloud) {
  struct Case {
    std::vector<std::string> flags;
    int depth;
    bool occupied;
  };
  for (const Case& c : {Case{{}, 16, true}, Case{{"--depth", "12"}, 12, true}, Case{{"--free"}, 16, false},
                        Case{{"--free", "--depth", "9"}, 9, false}, Case{{"--occupied", "--depth", "14"}, 14, true}}) {
    for (const char* map : {"map.bt", "map.ot"}) {
      SCOPED_TRACE(std::string(map) + " depth " + std::to_string(c.depth) + (c.occupied ? " occupied" : " free"));
      const std::string output = *dir_ / "points.ply";
      std::vector<std::string> args = {"export", *dir_ / map, "-o", output};
      args.insert(args.end(), c.flags.begin(), c.flags.end());
      const CommandResult result = run_octoray(args);
      ASSERT_EQ(result.exit_code, 0) << result.err;
      const PointSet expected = octree2pointcloud(std::string(map) == "map.bt" ? *bt_ : *ot_, c.depth, c.occupied);
      EXPECT_GT(expected.size(), 0u);
      EXPECT_EQ(read_ply_points(output), expected);
    }
  }
}

struct Image {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgb;
  std::array<uint8_t, 3> at(uint32_t column, uint32_t row) const {
    const uint8_t* p = &rgb[(std::size_t{row} * width + column) * 3];
    return {p[0], p[1], p[2]};
  }
};

Image read_png(const std::string& path) {
  png_image info{};
  info.version = PNG_IMAGE_VERSION;
  Image image;
  if (!png_image_begin_read_from_file(&info, path.c_str())) {
    ADD_FAILURE() << path << ": " << info.message;
    return image;
  }
  info.format = PNG_FORMAT_RGB;
  image.width = info.width;
  image.height = info.height;
  image.rgb.resize(PNG_IMAGE_SIZE(info));
  EXPECT_TRUE(png_image_finish_read(&info, nullptr, image.rgb.data(), 0, nullptr)) << info.message;
  return image;
}

/// The columns (x, y node index at `depth`) of the map's leaves down to `depth`, with the
/// kind each column's pixel must show.
enum class Shown { unknown, free, occupied };
struct Columns {
  int min_x = 1 << 16, max_x = -1, min_y = 1 << 16, max_y = -1;
  std::map<std::pair<int, int>, Shown> shown;
};
Columns columns_of(const octomap::OcTree& tree, int depth, std::optional<octomap::key_type> slice_key) {
  Columns columns;
  const int shift = 16 - depth;
  for (auto it = tree.begin_leafs(depth); it != tree.end_leafs(); ++it) {
    const int span = 1 << (16 - int(it.getDepth()));
    const octomap::OcTreeKey key = it.getKey();
    const int x0 = (key[0] & ~(span - 1)) >> shift, x1 = ((key[0] & ~(span - 1)) + span - 1) >> shift;
    const int y0 = (key[1] & ~(span - 1)) >> shift, y1 = ((key[1] & ~(span - 1)) + span - 1) >> shift;
    columns.min_x = std::min(columns.min_x, x0), columns.max_x = std::max(columns.max_x, x1);
    columns.min_y = std::min(columns.min_y, y0), columns.max_y = std::max(columns.max_y, y1);
    const int z0 = key[2] & ~(span - 1);
    if (slice_key && (*slice_key < z0 || *slice_key >= z0 + span)) continue;
    const Shown kind = tree.isNodeOccupied(*it) ? Shown::occupied : Shown::free;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        Shown& cell = columns.shown[{x, y}];
        cell = std::max(cell, kind);
      }
  }
  return columns;
}

Shown shown_by(const std::array<uint8_t, 3>& rgb, bool slice) {
  if (rgb == std::array<uint8_t, 3>{128, 128, 128}) return Shown::unknown;
  if (rgb == std::array<uint8_t, 3>{255, 255, 255}) return Shown::free;
  if (slice) EXPECT_EQ(rgb, (std::array<uint8_t, 3>{0, 0, 0}));
  return Shown::occupied;
}

TEST_F(CliTreeViewTest, RenderShowsEveryNodeAtItsDepth) {
  for (int depth : {16, 13, 11}) {
    for (bool slice : {true, false}) {
      SCOPED_TRACE(std::string(slice ? "slice" : "top") + " at depth " + std::to_string(depth));
      const std::string output = *dir_ / "view.png";
      std::vector<std::string> args = {"render", *dir_ / "map.ot", "-o", output, "--depth", std::to_string(depth)};
      if (slice) args.insert(args.end(), {"--z", "0.5"});
      else args.push_back("--top");
      const CommandResult result = run_octoray(args);
      ASSERT_EQ(result.exit_code, 0) << result.err;
      const Image image = read_png(output);
      std::optional<octomap::key_type> slice_key;
      if (slice) slice_key = ot_->coordToKey(0.5);
      const Columns columns = columns_of(*ot_, depth, slice_key);
      ASSERT_EQ(image.width, uint32_t(columns.max_x - columns.min_x + 1));
      ASSERT_EQ(image.height, uint32_t(columns.max_y - columns.min_y + 1));
      std::map<Shown, int> counts;
      for (uint32_t row = 0; row < image.height; ++row)
        for (uint32_t column = 0; column < image.width; ++column) {
          const auto found = columns.shown.find({columns.min_x + int(column), columns.max_y - int(row)});
          const Shown expected = found == columns.shown.end() ? Shown::unknown : found->second;
          const Shown got = shown_by(image.at(column, row), slice);
          ++counts[got];
          ASSERT_EQ(got, expected) << "pixel " << column << ", " << row;
        }
      EXPECT_GT(counts[Shown::occupied], 0);
      EXPECT_GT(counts[Shown::free], 0);
    }
  }
}

TEST_F(CliTreeViewTest, BadDepthMapOrPointIsOneLineAndNoFile) {
  ScratchDir dir;
  const std::string map = *dir_ / "map.bt";
  const std::string corrupt = dir / "corrupt.bt";
  write_text(corrupt, "# Octomap OcTree binary file\nid OcTree\nsize 9\nres 0.1\ndata\n\x03\x03");
  const std::string missing = dir / "missing.ot";
  const std::set<std::string> before = files_in(dir.path());
  const std::string ply = dir / "out.ply", png = dir / "out.png";
  for (const std::string depth : {"0", "17", "-1", "x"}) {
    SCOPED_TRACE("depth " + depth);
    expect_refused(run_octoray({"query", map, "0", "0", "0", "--depth", depth}), 2, "octoray: --depth");
    expect_refused(run_octoray({"export", map, "-o", ply, "--depth", depth}), 2, "octoray: --depth");
    expect_refused(run_octoray({"render", map, "-o", png, "--depth", depth}), 2, "octoray: --depth");
  }
  for (const std::string& bad : {missing, corrupt}) {
    SCOPED_TRACE(bad);
    expect_refused(run_octoray({"query", bad, "0", "0", "0"}), 2, "octoray: " + bad);
    expect_refused(run_octoray({"export", bad, "-o", ply}), 2, "octoray: " + bad);
    expect_refused(run_octoray({"render", bad, "-o", png}), 2, "octoray: " + bad);
  }
  expect_refused(run_octoray({"query", map, "nan", "0", "0"}), 2, "octoray: x: must be a finite number");
  expect_refused(run_octoray({"query", map, "0", "1e9", "0"}), 2, "octoray: point (0, 1e+09, 0) m is outside");
  expect_refused(run_octoray({"render", map, "-o", png, "--z", "1e9"}), 2, "octoray: " + png + ": slice height");
  expect_refused(run_octoray({"render", map, "-o", png, "--z", "1", "--top"}), 2, "octoray: --z excludes --top");
  expect_refused(run_octoray({"export", map, "-o", ply, "--free", "--occupied"}), 2, "octoray: --");
  expect_refused(run_octoray({"export", map, "-o", dir / "out.txt"}), 2, "octoray: " + (dir / "out.txt"));
  EXPECT_EQ(files_in(dir.path()), before);
}

}  // namespace
}  // namespace octoray::test
