// SPDX-License-Identifier: BSD-3-Clause
// The header of a PLY file: its format and the elements with their typed properties.
#pragma once

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace octoray::detail {

enum class PlyFormat { ascii, binary_little_endian };

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

/// Bytes a value of `type` takes in a binary PLY.
std::uint64_t ply_type_bytes(PlyType type);

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;  ///< the item type of a list
  bool is_list = false;
  PlyType list_count_type = PlyType::uint8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t header_line = 0;  ///< where the element is declared, for errors
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  std::size_t line_count = 0;  ///< lines up to and including end_header
};

/// Reads the header from `in` (left at the first data byte); throws IoError "name:line: ..."
/// on a malformed header or a big-endian file.
PlyHeader read_ply_header(std::istream& in, const std::string& name);

}  // namespace octoray::detail
