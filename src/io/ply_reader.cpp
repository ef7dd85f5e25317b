// SPDX-License-Identifier: BSD-3-Clause
// One PLY cloud, ascii or binary little endian: the float or double x y z of each vertex;
// the vertex's other properties are skipped by their declared type. Points at exactly
// (0, 0, 0) are beams without a return (as in small_gicp's data) and are dropped.
#include "io/binary_file.hpp"
#include "io/input_file.hpp"
#include "io/ply_header.hpp"
#include "io/pose_files.hpp"
#include "io/scan_memory.hpp"
#include "io/scan_readers.hpp"
#include "io/text_numbers.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>

namespace octoray::detail {

namespace {

static_assert(std::endian::native == std::endian::little, "binary PLY is read as little endian");

constexpr std::uint64_t kRowsPerChunk = 1 << 16;

/// Where x, y and z sit in a vertex row.
struct VertexLayout {
  std::size_t element = 0;
  std::size_t property[3] = {0, 0, 0};
  std::uint64_t offset_bytes[3] = {0, 0, 0};
  bool is_double[3] = {false, false, false};
  std::uint64_t row_bytes = 0;
};

VertexLayout find_vertex_layout(const PlyHeader& header, const std::string& name) {
  const auto vertex = std::find_if(header.elements.begin(), header.elements.end(),
                                   [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex == header.elements.end()) throw IoError(name + ": no vertex element in the PLY header");
  const std::string place = text_place(name, vertex->header_line);
  VertexLayout layout;
  layout.element = static_cast<std::size_t>(vertex - header.elements.begin());
  bool found[3] = {false, false, false};
  for (std::size_t i = 0; i < vertex->properties.size(); ++i) {
    const PlyProperty& property = vertex->properties[i];
    if (property.is_list) throw IoError(place + "list property " + quote_token(property.name) + " in vertex is not supported");
    const int axis = property.name == "x" ? 0 : property.name == "y" ? 1 : property.name == "z" ? 2 : -1;
    if (axis >= 0) {
      if (property.type != PlyType::float32 && property.type != PlyType::float64)
        throw IoError(place + "vertex property " + quote_token(property.name) + " must be float or double");
      found[axis] = true;
      layout.property[axis] = i;
      layout.offset_bytes[axis] = layout.row_bytes;
      layout.is_double[axis] = property.type == PlyType::float64;
    }
    layout.row_bytes += ply_type_bytes(property.type);
  }
  if (!found[0] || !found[1] || !found[2]) throw IoError(place + "vertex lacks one of the properties x, y, z");
  return layout;
}

bool is_no_return(const Eigen::Vector3f& p) { return p.x() == 0.0f && p.y() == 0.0f && p.z() == 0.0f; }

class PlySource final : public SingleScanSource {
 public:
  PlySource(const std::filesystem::path& path, const ScanSourceOptions& options)
      : path_(path), name_(path.string()), in_(open_input_file(path)) {
    header_ = read_ply_header(in_, name_);
    layout_ = find_vertex_layout(header_, name_);
    data_offset_ = static_cast<std::uint64_t>(in_.tellg());
    pose_ = OptionalPose(options.pose_file, options.origin);
  }

  Scan read_scan() override {
    Scan scan;
    scan.origin_world = pose_.origin_world;
    if (header_.format == PlyFormat::ascii) read_ascii(scan.points_world);
    else read_binary(scan.points_world);
    return scan;
  }

 private:
  void add_point(const Eigen::Vector3f& p_sensor, std::vector<Eigen::Vector3f>& points) const {
    if (is_no_return(p_sensor)) return;
    points.push_back(pose_.to_world(p_sensor));
  }

  const PlyElement& vertex() const { return header_.elements[layout_.element]; }

  std::string too_many(std::uint64_t bytes_left) const {
    return "element vertex claims " + std::to_string(vertex().count) + " vertices but only " +
           std::to_string(bytes_left) + " bytes follow the header (truncated or corrupt)";
  }

  void read_binary(std::vector<Eigen::Vector3f>& points) {
    in_.close();
    BinaryFile file(path_);
    file.seek(data_offset_);
    for (std::size_t e = 0; e < layout_.element; ++e) skip_binary_element(file, header_.elements[e]);
    const std::uint64_t count = vertex().count;
    if (count > file.remaining() / layout_.row_bytes) file.fail_at(file.offset(), too_many(file.remaining()));
    check_scan_fits_memory(count, text_place(name_, vertex().header_line) + "element vertex");
    points.reserve(count);
    std::vector<unsigned char> chunk;
    for (std::uint64_t first = 0; first < count; first += kRowsPerChunk) {
      const std::uint64_t rows = std::min(kRowsPerChunk, count - first);
      chunk.resize(rows * layout_.row_bytes);
      file.read(chunk.data(), chunk.size(), "vertices");
      for (std::uint64_t row = 0; row < rows; ++row) {
        const unsigned char* bytes = chunk.data() + row * layout_.row_bytes;
        Eigen::Vector3f p;
        for (int axis = 0; axis < 3; ++axis) {
          const unsigned char* value = bytes + layout_.offset_bytes[axis];
          if (layout_.is_double[axis]) {
            double v;
            std::memcpy(&v, value, sizeof v);
            p[axis] = static_cast<float>(v);
          } else {
            std::memcpy(&p[axis], value, sizeof(float));
          }
        }
        add_point(p, points);
      }
    }
  }

  void skip_binary_element(BinaryFile& file, const PlyElement& element) const {
    std::uint64_t row_bytes = 0;
    for (const PlyProperty& property : element.properties) {
      // Rows of lists have no fixed size; no writer seen puts them before the vertices.
      if (property.is_list)
        throw IoError(text_place(name_, element.header_line) + "element " + quote_token(element.name) +
                      " with list properties before vertex is not supported in binary PLY");
      row_bytes += ply_type_bytes(property.type);
    }
    if (row_bytes > 0 && element.count > file.remaining() / row_bytes)
      file.fail_at(file.offset(), "element " + quote_token(element.name) + " claims " + std::to_string(element.count) +
                                      " rows but only " + std::to_string(file.remaining()) + " bytes are left");
    file.skip(element.count * row_bytes);
  }

  void read_ascii(std::vector<Eigen::Vector3f>& points) {
    std::size_t line_number = header_.line_count;
    std::string line;
    std::vector<std::string_view> fields;
    // Rows are one a line, as every PLY writer emits them; blank lines are not rows.
    const auto next_row = [&]() {
      while (std::getline(in_, line)) {
        ++line_number;
        split_fields(line, fields);
        if (!fields.empty()) return true;
      }
      return false;
    };
    for (std::size_t e = 0; e < layout_.element; ++e) {
      for (std::uint64_t row = 0; row < header_.elements[e].count; ++row)
        if (!next_row())
          throw IoError(text_place(name_, line_number) + "file ends inside element " + quote_token(header_.elements[e].name));
    }
    const std::size_t property_count = vertex().properties.size();
    // Every value takes at least one character and one separator.
    std::error_code error;
    const std::uint64_t file_bytes = std::filesystem::file_size(path_, error);
    if (error) throw IoError(name_ + ": cannot tell its size: " + error.message());
    const std::uint64_t bytes_left = file_bytes - static_cast<std::uint64_t>(in_.tellg());
    if (vertex().count > bytes_left / (2 * property_count))
      throw IoError(text_place(name_, line_number + 1) + too_many(bytes_left));
    check_scan_fits_memory(vertex().count, text_place(name_, vertex().header_line) + "element vertex");
    points.reserve(vertex().count);
    for (std::uint64_t row = 0; row < vertex().count; ++row) {
      if (!next_row())
        throw IoError(text_place(name_, line_number) + "file ends after " + std::to_string(row) + " of " +
                      std::to_string(vertex().count) + " vertices");
      const std::string place = text_place(name_, line_number);
      if (fields.size() != property_count)
        throw IoError(place + "expected " + std::to_string(property_count) + " values in a vertex row, found " +
                      std::to_string(fields.size()));
      Eigen::Vector3f p;
      for (int axis = 0; axis < 3; ++axis) {
        const std::string_view token = fields[layout_.property[axis]];
        std::optional<float> value;
        if (layout_.is_double[axis]) {
          if (const auto v = parse_double(token)) value = static_cast<float>(*v);
        } else {
          value = parse_float(token);
        }
        if (!value) throw IoError(place + "bad number " + quote_token(token));
        p[axis] = *value;
      }
      add_point(p, points);
    }
  }

  std::filesystem::path path_;
  std::string name_;
  std::ifstream in_;
  PlyHeader header_;
  VertexLayout layout_;
  std::uint64_t data_offset_ = 0;
  OptionalPose pose_;
};

}  // namespace

std::unique_ptr<ScanSource> open_ply_source(const std::filesystem::path& path, const ScanSourceOptions& options) {
  return std::make_unique<PlySource>(path, options);
}

}  // namespace octoray::detail
