// SPDX-License-Identifier: BSD-3-Clause
#include "io/atomic_file.hpp"
#include "mls/mls_colours.hpp"

#include <octoray/mls_io.hpp>

#include <array>
#include <string>

namespace octoray {

namespace {

#pragma pack(push, 1)
struct PlyVertex {
  float x, y, z;
  uint8_t r, g, b;
};
struct PlyFace {
  uint8_t count = 4;
  int32_t index[4];
};
#pragma pack(pop)

// Quads of a box whose vertices are numbered bit 0 = x, bit 1 = y, bit 2 = z, outward.
constexpr std::array<std::array<int32_t, 4>, 6> kBoxFaces = {{
    {0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}}};

}  // namespace

void write_mls_ply(const MlsMap& map, const std::filesystem::path& path, const TraversabilityConfig& config) {
  const std::size_t boxes = map.patch_count();
  const double resolution = map.resolution_m();
  detail::write_atomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment octoray MLS patches, coloured by class\n"
        << "element vertex " << 8 * boxes << "\nproperty float x\nproperty float y\nproperty float z\n"
        << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        << "element face " << 6 * boxes << "\nproperty list uchar int vertex_indices\nend_header\n";
    map.for_each_cell([&](CellIndex cell, std::span<const Patch> patches) {
      const auto [cx, cy] = map.cell_centre(cell);
      for (std::size_t i = 0; i < patches.size(); ++i) {
        const Rgb colour = class_colour(classify_patch(map, cell, i, config));
        const double top = patches[i].mean_m;
        const double bottom = patches[i].vertical() ? patches[i].bottom_m() : top - 0.1 * resolution;
        for (int v = 0; v < 8; ++v) {
          const PlyVertex vertex{static_cast<float>(cx + ((v & 1) ? 0.5 : -0.5) * resolution),
                                 static_cast<float>(cy + ((v & 2) ? 0.5 : -0.5) * resolution),
                                 static_cast<float>((v & 4) ? top : bottom), colour.r, colour.g, colour.b};
          out.write(reinterpret_cast<const char*>(&vertex), sizeof(vertex));
        }
      }
    });
    // Box b owns vertices 8b..8b+7, so the faces need no second pass over the map.
    for (std::size_t b = 0; b < boxes; ++b) {
      for (const auto& quad : kBoxFaces) {
        PlyFace face;
        for (int k = 0; k < 4; ++k) face.index[k] = static_cast<int32_t>(8 * b) + quad[k];
        out.write(reinterpret_cast<const char*>(&face), sizeof(face));
      }
    }
  });
}

}  // namespace octoray
