// SPDX-License-Identifier: BSD-3-Clause
#include "support/mls_scenes.hpp"

#include <octoray/mapper.hpp>
#include <octoray/mls_io.hpp>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace octoray {
namespace {

namespace fs = std::filesystem;

class MlsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("octoray_mls_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    auto scene = test::bridge_scene();
    scene.wall(4.05f, -5, 5, 0.0f, 2.0f);
    map_.insert(scene.scan());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  void put(const fs::path& path, const std::string& data) {
    std::ofstream(path, std::ios::binary).write(data.data(), static_cast<std::streamsize>(data.size()));
  }
  std::string error_of(const fs::path& path) {
    try {
      read_mls(path);
    } catch (const IoError& error) {
      return error.what();
    }
    return "";
  }
  fs::path dir_;
  MlsMap map_{MlsConfig{.robot_height_m = 1.7}};
};

TEST_F(MlsFile, RoundTripIsLossless) {
  write_mls(map_, dir_ / "map.mls");
  const MlsMap back = read_mls(dir_ / "map.mls");
  EXPECT_TRUE(back == map_);
  EXPECT_EQ(back.config().robot_height_m, 1.7);
  EXPECT_EQ(back.cell_count(), map_.cell_count());
  write_mls(back, dir_ / "again.mls");
  EXPECT_EQ(bytes(dir_ / "map.mls"), bytes(dir_ / "again.mls"));
  EXPECT_FALSE(fs::exists(dir_ / ".map.mls.tmp"));
}

TEST_F(MlsFile, CorruptFileIsRefused) {
  write_mls(map_, dir_ / "map.mls");
  std::string data = bytes(dir_ / "map.mls");
  data[data.size() / 2] ^= 0x10;
  put(dir_ / "flipped.mls", data);
  const std::string error = error_of(dir_ / "flipped.mls");
  EXPECT_NE(error.find("flipped.mls"), std::string::npos) << error;
  EXPECT_NE(error.find("offset"), std::string::npos) << error;
}

TEST_F(MlsFile, TruncatedFileIsRefused) {
  write_mls(map_, dir_ / "map.mls");
  const std::string data = bytes(dir_ / "map.mls");
  for (const std::size_t size : {std::size_t{0}, std::size_t{6}, std::size_t{40}, data.size() / 2, data.size() - 1}) {
    put(dir_ / "cut.mls", data.substr(0, size));
    const std::string error = error_of(dir_ / "cut.mls");
    EXPECT_NE(error.find("cut.mls: offset"), std::string::npos) << size << ": " << error;
  }
}

TEST_F(MlsFile, OtherVersionIsRefused) {
  write_mls(map_, dir_ / "map.mls");
  std::string data = bytes(dir_ / "map.mls");
  data[8] = 9;
  put(dir_ / "v9.mls", data);
  EXPECT_NE(error_of(dir_ / "v9.mls").find("format version 9"), std::string::npos);
  EXPECT_NE(error_of(dir_ / "missing.mls").find("cannot open"), std::string::npos);
}

TEST_F(MlsFile, PlyHasOneBoxPerPatch) {
  write_mls_ply(map_, dir_ / "map.ply");
  const std::string data = bytes(dir_ / "map.ply");
  const std::size_t patches = map_.patch_count();
  EXPECT_NE(data.find("element vertex " + std::to_string(8 * patches) + "\n"), std::string::npos);
  EXPECT_NE(data.find("element face " + std::to_string(6 * patches) + "\n"), std::string::npos);
  const std::size_t header = data.find("end_header\n") + 11;
  EXPECT_EQ(data.size() - header, patches * (8 * 15 + 6 * 17));
}

TEST_F(MlsFile, PngLayers) {
  for (const char* layer : {"top", "bottom", "class"}) {
    const fs::path path = dir_ / (std::string(layer) + ".png");
    write_mls_png(map_, path, *parse_mls_layer(layer));
    const std::string data = bytes(path);
    ASSERT_GT(data.size(), 8u);
    EXPECT_EQ(data.substr(1, 3), "PNG");
  }
  EXPECT_FALSE(parse_mls_layer("middle"));
  EXPECT_THROW(write_mls_png(MlsMap{}, dir_ / "empty.png", MlsLayer::top), IoError);
}

TEST_F(MlsFile, FromOctreeKeepsBothLevelsOfTheBridge) {
  test::SceneBuilder scene(Eigen::Vector3f(3.0f, 0.0f, 1.5f), 0.0f);
  scene.plane(-5, 5, -5, 5, 0.0f, 0.05f);
  scene.plane(-1, 1, -5, 5, 2.7f, 0.05f);
  scene.plane(-1, 1, -5, 5, 3.0f, 0.05f);
  MapperOptions options;
  options.backend = Backend::serial;
  Mapper mapper(MapConfig{}, options);
  mapper.insert(scene.scan());
  write_ot(mapper.tree(), dir_ / "bridge.ot");
  const MlsMap map = mls_from_octree(read_tree(dir_ / "bridge.ot", mapper.tree().params()));
  EXPECT_EQ(map.resolution_m(), 0.1);
  const auto under = map.patches_at(0.05, 2.05);
  ASSERT_EQ(under.size(), 2u);
  EXPECT_NEAR(under[0].mean_m, 0.05, 1e-6);  // centre of the voxel [0, 0.1)
  EXPECT_NEAR(under[1].mean_m, 3.05, 1e-5);
  EXPECT_NEAR(under[1].depth_m, 0.3, 1e-5);
  EXPECT_EQ(map.patches_at(3.05, 2.05).size(), 1u);
}

}  // namespace
}  // namespace octoray
