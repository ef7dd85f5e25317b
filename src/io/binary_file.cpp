// SPDX-License-Identifier: BSD-3-Clause
#include "io/binary_file.hpp"

#include "io/input_file.hpp"

#include <octoray/io.hpp>

#include <cerrno>
#include <cstring>

namespace octoray::detail {

BinaryFile::BinaryFile(const std::filesystem::path& path)
    : name_(path.string()), in_(open_input_file(path)), size_(check_input_file(path)) {}

void BinaryFile::read(void* out, std::uint64_t bytes, const std::string& what) {
  if (bytes > remaining())
    fail_at(offset_, "truncated " + what + " (needs " + std::to_string(bytes) + " bytes, " +
                         std::to_string(remaining()) + " left)");
  if (!in_.read(static_cast<char*>(out), static_cast<std::streamsize>(bytes)))
    fail_at(offset_, std::string("read failed: ") + std::strerror(errno));
  offset_ += bytes;
}

void BinaryFile::skip(std::uint64_t bytes) { seek(offset_ + bytes); }

void BinaryFile::seek(std::uint64_t offset_bytes) {
  if (offset_bytes > size_) fail_at(size_, "truncated: data ends here");
  if (!in_.seekg(static_cast<std::streamoff>(offset_bytes))) fail_at(offset_bytes, "seek failed");
  offset_ = offset_bytes;
}

void BinaryFile::fail_at(std::uint64_t offset_bytes, const std::string& message) const {
  throw IoError(name_ + ": byte " + std::to_string(offset_bytes) + ": " + message);
}

}  // namespace octoray::detail
