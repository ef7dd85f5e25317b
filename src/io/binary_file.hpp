// SPDX-License-Identifier: BSD-3-Clause
// A binary input file that knows its size and read position, so every reader can check a
// claimed count against the bytes left before allocating, and name the byte offset of a
// short or bad record.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace octoray::detail {

class BinaryFile {
 public:
  /// Opens `path` (throws IoError naming it when it cannot be opened or sized).
  explicit BinaryFile(const std::filesystem::path& path);

  /// Reads exactly `bytes` bytes or throws IoError "name: byte N: truncated <what> ...".
  void read(void* out, std::uint64_t bytes, const std::string& what);
  /// Moves the read position forward by `bytes` (the caller has checked remaining()).
  void skip(std::uint64_t bytes);
  /// Moves the read position to `offset_bytes` from the start (within the file).
  void seek(std::uint64_t offset_bytes);

  std::uint64_t offset() const { return offset_; }
  std::uint64_t size() const { return size_; }
  std::uint64_t remaining() const { return size_ - offset_; }
  const std::string& name() const { return name_; }

  /// Throws IoError "name: byte <offset>: <message>".
  [[noreturn]] void fail_at(std::uint64_t offset_bytes, const std::string& message) const;

 private:
  std::string name_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
  std::uint64_t offset_ = 0;
};

}  // namespace octoray::detail
