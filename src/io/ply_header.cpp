// SPDX-License-Identifier: BSD-3-Clause
#include "io/ply_header.hpp"

#include "io/input_file.hpp"
#include "io/text_numbers.hpp"

#include <octoray/io.hpp>

#include <charconv>
#include <optional>
#include <string_view>

namespace octoray::detail {

namespace {

// Header lines are keywords, names and counts; a comment of a few kB is the longest seen.
constexpr std::size_t kMaxHeaderLineChars = 1 << 16;

std::optional<PlyType> parse_type(std::string_view word) {
  // Both the original PLY names and the sized ones that newer writers emit.
  if (word == "char" || word == "int8") return PlyType::int8;
  if (word == "uchar" || word == "uint8") return PlyType::uint8;
  if (word == "short" || word == "int16") return PlyType::int16;
  if (word == "ushort" || word == "uint16") return PlyType::uint16;
  if (word == "int" || word == "int32") return PlyType::int32;
  if (word == "uint" || word == "uint32") return PlyType::uint32;
  if (word == "float" || word == "float32") return PlyType::float32;
  if (word == "double" || word == "float64") return PlyType::float64;
  return std::nullopt;
}

}  // namespace

std::uint64_t ply_type_bytes(PlyType type) {
  switch (type) {
    case PlyType::int8:
    case PlyType::uint8: return 1;
    case PlyType::int16:
    case PlyType::uint16: return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32: return 4;
    case PlyType::float64: return 8;
  }
  return 0;
}

PlyHeader read_ply_header(std::istream& in, const std::string& name) {
  PlyHeader header;
  bool has_format = false;
  std::string line;
  std::vector<std::string_view> fields;
  for (std::size_t line_number = 1; read_bounded_line(in, line, kMaxHeaderLineChars, text_place(name, line_number));
       ++line_number) {
    header.line_count = line_number;
    const std::string place = text_place(name, line_number);
    split_fields(line, fields);
    if (line_number == 1) {
      if (fields.size() != 1 || fields[0] != "ply") throw IoError(place + "not a PLY file (no 'ply' line)");
      continue;
    }
    if (fields.empty() || fields[0] == "comment" || fields[0] == "obj_info") continue;
    const std::string_view keyword = fields[0];
    if (keyword == "end_header") {
      if (!has_format) throw IoError(place + "end_header before a format line");
      return header;
    }
    if (keyword == "format") {
      if (fields.size() != 3) throw IoError(place + "expected 'format <type> 1.0'");
      if (fields[1] == "ascii") header.format = PlyFormat::ascii;
      else if (fields[1] == "binary_little_endian") header.format = PlyFormat::binary_little_endian;
      else if (fields[1] == "binary_big_endian") throw IoError(place + "binary_big_endian PLY is not supported");
      else throw IoError(place + "unknown PLY format " + quote_token(fields[1]));
      has_format = true;
    } else if (keyword == "element") {
      PlyElement element;
      if (fields.size() != 3) throw IoError(place + "expected 'element <name> <count>'");
      const char* count_end = fields[2].data() + fields[2].size();
      const auto [stop, error] = std::from_chars(fields[2].data(), count_end, element.count);
      if (error != std::errc() || stop != count_end) throw IoError(place + "bad element count " + quote_token(fields[2]));
      element.name = std::string(fields[1]);
      element.header_line = line_number;
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) throw IoError(place + "property before any element");
      PlyProperty property;
      const bool is_list = fields.size() == 5 && fields[1] == "list";
      if (!is_list && fields.size() != 3) throw IoError(place + "expected 'property <type> <name>'");
      const auto count_type = is_list ? parse_type(fields[2]) : std::optional<PlyType>(PlyType::uint8);
      const auto type = parse_type(fields[is_list ? 3 : 1]);
      if (!type || !count_type) throw IoError(place + "unknown property type in " + quote_token(line));
      property.is_list = is_list;
      property.list_count_type = *count_type;
      property.type = *type;
      property.name = std::string(fields.back());
      header.elements.back().properties.push_back(std::move(property));
    } else {
      throw IoError(place + "unknown header line " + quote_token(line));
    }
  }
  throw IoError(name + ": the header has no end_header line (truncated or not a PLY file)");
}

}  // namespace octoray::detail
