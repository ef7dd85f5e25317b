// SPDX-License-Identifier: BSD-3-Clause
#include "io/input_file.hpp"

#include <octoray/io.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>

namespace octoray::detail {

namespace {

const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::uint64_t check_input_file(const std::filesystem::path& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) throw IoError(path.string() + ": cannot open: " + std::strerror(errno));
  if (!S_ISREG(info.st_mode))
    throw IoError(path.string() + ": cannot open: it is " + file_kind(info.st_mode) + ", not a regular file");
  if (::access(path.c_str(), R_OK) != 0) throw IoError(path.string() + ": cannot open: " + std::strerror(errno));
  return static_cast<std::uint64_t>(info.st_size);
}

std::ifstream open_input_file(const std::filesystem::path& path) {
  check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open: " + std::strerror(errno));
  return in;
}

bool read_bounded_line(std::istream& in, std::string& line, std::size_t max_chars, const std::string& place) {
  line.clear();
  for (int c; (c = in.get()) != std::char_traits<char>::eof();) {
    if (c == '\n') return true;
    if (line.size() == max_chars)
      throw IoError(place + "line longer than " + std::to_string(max_chars) + " characters (not a text header)");
    line.push_back(static_cast<char>(c));
  }
  return !line.empty();
}

void throw_out_of_memory(const std::filesystem::path& path) {
  std::error_code ignored;
  const auto bytes = std::filesystem::file_size(path, ignored);
  throw IoError(path.string() + ": out of memory while reading it" +
                (ignored ? std::string() : " (the file holds " + readable_bytes(bytes) + ")"));
}

std::string readable_bytes(std::uint64_t bytes) {
  if (bytes < 1000) return std::to_string(bytes) + (bytes == 1 ? " byte" : " bytes");
  const char* const units[] = {"kB", "MB", "GB", "TB", "PB", "EB"};
  double value = static_cast<double>(bytes) / 1000.0;
  int unit = 0;
  while (value >= 1000.0 && unit < 5) {
    value /= 1000.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, value < 10.0 ? "%.1f %s" : "%.0f %s", value, units[unit]);
  return text;
}

}  // namespace octoray::detail
