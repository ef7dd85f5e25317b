// SPDX-License-Identifier: BSD-3-Clause
#include "io/atomic_file.hpp"
#include "io/input_file.hpp"
#include "io/scan_memory.hpp"
#include "mls/patch_tile.hpp"

#include <octoray/mls_io.hpp>

#include <zlib.h>

#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <unordered_set>

namespace octoray {

namespace {

static_assert(std::endian::native == std::endian::little, ".mls is written little endian as in memory");

constexpr std::array<char, 8> kMagic = {'O', 'C', 'T', 'O', 'M', 'L', 'S', '\n'};
constexpr uint32_t kMaxPatchesPerCell = 1u << 16;

std::array<double, 8> config_values(const MlsConfig& c) {
  return {c.resolution_m, c.gap_m, c.vertical_m, c.gate_sigmas, c.max_range_m, c.robot_height_m,
          c.sensor.sigma_at_zero_m, c.sensor.sigma_per_range2};
}

template <class T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

uint32_t crc_of(const char* data, std::size_t size) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (size > 0) {  // zlib takes the length as a 32-bit uInt
    const auto chunk = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk;
    size -= chunk;
  }
  return static_cast<uint32_t>(crc);
}

/// Bounds-checked reads from the file's bytes; every error names the file and offset.
class Cursor {
 public:
  Cursor(std::string name, const std::string& bytes, std::size_t end) : name_(std::move(name)), bytes_(bytes), end_(end) {}
  template <class T>
  T get(const char* what) {
    if (end_ - offset_ < sizeof(T))
      fail("truncated: " + std::string(what) + " needs " + std::to_string(sizeof(T)) + " bytes");
    T value;
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return value;
  }
  [[noreturn]] void fail(const std::string& why) const { fail_at(offset_, why); }
  [[noreturn]] void fail_at(std::size_t offset, const std::string& why) const {
    throw IoError(name_ + ": offset " + std::to_string(offset) + ": " + why);
  }
  std::size_t offset() const { return offset_; }

 private:
  std::string name_;
  const std::string& bytes_;
  std::size_t end_;
  std::size_t offset_ = 0;
};

MlsConfig read_config(Cursor& in) {
  const std::size_t offset = in.offset();
  MlsConfig c;
  for (double* field : {&c.resolution_m, &c.gap_m, &c.vertical_m, &c.gate_sigmas, &c.max_range_m,
                        &c.robot_height_m, &c.sensor.sigma_at_zero_m, &c.sensor.sigma_per_range2}) {
    *field = in.get<double>("the parameters");
    if (!std::isfinite(*field)) in.fail("parameter is not finite");
  }
  try {
    validate(c);
  } catch (const InvalidConfig& error) {
    in.fail_at(offset, std::string("bad parameter: ") + error.what());
  }
  return c;
}

}  // namespace

void write_mls(const MlsMap& map, const std::filesystem::path& path) {
  std::string bytes(kMagic.begin(), kMagic.end());
  put(bytes, kMlsFormatVersion);
  for (const double value : config_values(map.config())) put(bytes, value);
  put(bytes, static_cast<uint64_t>(map.cell_count()));
  map.for_each_cell([&](CellIndex cell, std::span<const Patch> patches) {
    put(bytes, cell.x);
    put(bytes, cell.y);
    put(bytes, static_cast<uint32_t>(patches.size()));
    for (const Patch& p : patches) {
      put(bytes, p.mean_m);
      put(bytes, p.variance_m2);
      put(bytes, p.depth_m);
    }
  });
  put(bytes, crc_of(bytes.data(), bytes.size()));
  detail::write_atomically(path, [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

namespace {

MlsMap read_mls_file(const std::filesystem::path& path) {
  std::ifstream file = detail::open_input_file(path);
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) throw IoError(path.string() + ": read failed: " + std::strerror(errno));
  const std::size_t crc_offset = bytes.size() >= sizeof(uint32_t) ? bytes.size() - sizeof(uint32_t) : 0;
  Cursor in(path.string(), bytes, crc_offset);
  if (bytes.size() < kMagic.size() || std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) != 0)
    in.fail("not an .mls file (bad magic)");
  for (std::size_t i = 0; i < kMagic.size(); ++i) in.get<char>("the magic");
  const auto version = in.get<uint32_t>("the version");
  if (version != kMlsFormatVersion)
    in.fail_at(8, "format version " + std::to_string(version) + " (this build reads " +
                      std::to_string(kMlsFormatVersion) + ")");
  MlsMap map(read_config(in));
  const auto cell_count = in.get<uint64_t>("the cell count");
  // A cell alone in its tile costs a whole tile (12 kB for 24 bytes of file): a file of
  // scattered cells could ask for far more memory than it is large. Refused before that.
  const std::uint64_t max_tiles = detail::physical_memory_bytes() / sizeof(detail::PatchTile);
  std::unordered_set<detail::TileKey> tiles;
  std::vector<Patch> patches;
  for (uint64_t c = 0; c < cell_count; ++c) {
    const std::size_t cell_offset = in.offset();
    const CellIndex cell{in.get<int32_t>("a cell index"), in.get<int32_t>("a cell index")};
    const auto count = in.get<uint32_t>("a patch count");
    if (count == 0 || count > kMaxPatchesPerCell) in.fail("bad patch count " + std::to_string(count));
    patches.clear();
    for (uint32_t i = 0; i < count; ++i) {
      const std::size_t patch_offset = in.offset();
      Patch p{in.get<float>("a patch"), in.get<float>("a patch"), in.get<float>("a patch")};
      if (!std::isfinite(p.mean_m) || !(p.variance_m2 > 0.0f) || !std::isfinite(p.variance_m2) ||
          !(p.depth_m >= 0.0f) || !std::isfinite(p.depth_m))
        in.fail_at(patch_offset, "invalid patch (variance must be > 0, depth >= 0, all finite)");
      if (!patches.empty() && !(p.bottom_m() > patches.back().mean_m))
        in.fail_at(patch_offset, "patches out of height order");
      patches.push_back(p);
    }
    if (!map.patches(cell).empty()) in.fail_at(cell_offset, "cell listed twice");
    if (tiles.insert(detail::tile_key(cell)).second && tiles.size() > max_tiles)
      in.fail_at(cell_offset, "the cells so far need " +
                                  detail::readable_bytes(tiles.size() * sizeof(detail::PatchTile)) +
                                  " of tiles, more than the memory of this machine");
    map.set_patches(cell, patches);
  }
  if (in.offset() != crc_offset || bytes.size() < sizeof(uint32_t))
    in.fail(bytes.size() < in.offset() + sizeof(uint32_t) ? "truncated: checksum missing"
                                                          : "unexpected bytes after the cells");
  uint32_t stored;
  std::memcpy(&stored, bytes.data() + crc_offset, sizeof(stored));
  if (stored != crc_of(bytes.data(), crc_offset))
    in.fail_at(crc_offset, "checksum mismatch: the file is damaged");
  return map;
}

}  // namespace

MlsMap read_mls(const std::filesystem::path& path) {
  return detail::naming_out_of_memory(path, [&] { return read_mls_file(path); });
}

}  // namespace octoray
