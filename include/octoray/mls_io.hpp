// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/io.hpp>
#include <octoray/mls.hpp>
#include <octoray/traversability.hpp>

#include <filesystem>
#include <optional>
#include <string_view>

namespace octoray {

/// @brief Version of the .mls format that write_mls writes and read_mls reads.
inline constexpr uint32_t kMlsFormatVersion = 1;

/// @brief Writes `map` as .mls (little endian): magic "OCTOMLS\n", u32 version, the
/// config as 8 f64, u64 cell count, per cell i32 x, i32 y, u32 n and n patches of 3 f32,
/// then the zlib CRC-32 of all preceding bytes. Written to a temporary, renamed into place.
void write_mls(const MlsMap& map, const std::filesystem::path& path);
/// @brief Reads an .mls file; throws IoError naming the file and the byte offset when it
/// is truncated, of another version, inconsistent, or fails its checksum.
MlsMap read_mls(const std::filesystem::path& path);

/// @brief Writes the patches as boxes (binary PLY, one cell wide, from bottom to top;
/// horizontal patches a tenth of a cell thick) coloured by class: traversable green,
/// non-traversable red, vertical blue.
void write_mls_ply(const MlsMap& map, const std::filesystem::path& path, const TraversabilityConfig& config = {});

/// @brief What a PNG render shows, one pixel a cell, north up.
enum class MlsLayer {
  top,     ///< height of each cell's highest patch, colour-mapped
  bottom,  ///< height of each cell's lowest patch, colour-mapped
  classes,  ///< class of the highest patch, coloured as in write_mls_ply; gap cells yellow
  /// the extended elevation map's class (extended_cell with the map's robot height):
  /// seen from above grey, vertical blue, gap yellow
  extended
};
std::optional<MlsLayer> parse_mls_layer(std::string_view name);

/// @brief Renders `layer` as an RGB PNG; unknown cells are black.
void write_mls_png(const MlsMap& map, const std::filesystem::path& path, MlsLayer layer,
                   const TraversabilityConfig& config = {});

}  // namespace octoray
