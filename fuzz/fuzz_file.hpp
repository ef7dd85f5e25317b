// SPDX-License-Identifier: BSD-3-Clause
// The readers take paths, not bytes: each fuzz input is written to a file of this process,
// named as the reader expects (extension, KITTI scan number), and rewritten per input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace octoray::fuzz {

/// A private folder per process (libFuzzer's -jobs run several), removed at exit.
class FuzzDir {
 public:
  FuzzDir()
      : path_(std::filesystem::temp_directory_path() / ("octoray-fuzz-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~FuzzDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  FuzzDir(const FuzzDir&) = delete;
  FuzzDir& operator=(const FuzzDir&) = delete;

  /// Writes `size` bytes to `name` in the folder (replacing it) and returns its path.
  std::filesystem::path write(const std::string& name, const std::uint8_t* data, std::size_t size) const {
    const std::filesystem::path file = path_ / name;
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) __builtin_trap();  // a harness that cannot write its input tests nothing
    return file;
  }

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// The folder of this process, made on first use.
inline const FuzzDir& fuzz_dir() {
  static const FuzzDir dir;
  return dir;
}

}  // namespace octoray::fuzz
