// SPDX-License-Identifier: BSD-3-Clause
#include "io/pose_files.hpp"

#include "io/input_file.hpp"
#include "io/text_numbers.hpp"

#include <octoray/io.hpp>

#include <cmath>
#include <fstream>
#include <vector>

namespace octoray::detail {

namespace {

/// A pose number: finite, unlike a point (a NaN in a pose would silently empty the map).
float pose_number(std::string_view field, const std::string& place) {
  const auto value = parse_float(field);
  if (!value) throw IoError(place + "bad number " + quote_token(field));
  if (!std::isfinite(*value)) throw IoError(place + quote_token(field) + ": a pose number must be finite");
  return *value;
}

/// Fills `pose` from 12 row-major numbers of [R|t].
PoseF pose_from_rows(const float* numbers) {
  PoseF pose;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) pose.rotation[row][col] = numbers[row * 4 + col];
    pose.translation_m[row] = numbers[row * 4 + 3];
  }
  return pose;
}

}  // namespace

PoseF read_kitti_pose(const std::filesystem::path& poses_path, std::size_t line_index,
                      const std::string& scan_name) {
  const std::string name = poses_path.string();
  std::ifstream in = open_input_file(poses_path);
  std::string line;
  std::size_t lines_read = 0;
  while (lines_read <= line_index && std::getline(in, line)) ++lines_read;
  if (lines_read <= line_index)
    throw IoError(text_place(name, line_index + 1) + "no pose for " + scan_name + " (the file has " +
                  std::to_string(lines_read) + " lines)");

  const std::string place = text_place(name, line_index + 1);
  std::vector<std::string_view> fields;
  split_fields(line, fields);
  if (fields.size() != 12)
    throw IoError(place + "expected 12 numbers (3x4 [R|t]) for " + scan_name + ", found " +
                  std::to_string(fields.size()));
  float numbers[12];
  for (int i = 0; i < 12; ++i) numbers[i] = pose_number(fields[i], place);
  return pose_from_rows(numbers);
}

PoseF read_pose_matrix(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in = open_input_file(path);
  std::vector<float> numbers;
  std::vector<std::size_t> number_lines;
  std::vector<std::string_view> fields;
  std::string line;
  for (std::size_t line_number = 1; std::getline(in, line); ++line_number) {
    split_fields(std::string_view(line).substr(0, line.find('#')), fields);
    for (const std::string_view field : fields) {
      const float value = pose_number(field, text_place(name, line_number));
      if (numbers.size() == 16) throw IoError(text_place(name, line_number) + "more than 16 numbers (a 4x4 matrix)");
      numbers.push_back(value);
      number_lines.push_back(line_number);
    }
  }
  if (numbers.size() != 16)
    throw IoError(name + ": expected 16 numbers (a 4x4 matrix), found " + std::to_string(numbers.size()));
  if (numbers[12] != 0 || numbers[13] != 0 || numbers[14] != 0 || numbers[15] != 1)
    throw IoError(text_place(name, number_lines[12]) + "last row of the pose must be 0 0 0 1");
  return pose_from_rows(numbers.data());
}

}  // namespace octoray::detail
