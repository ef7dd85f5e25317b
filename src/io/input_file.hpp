// SPDX-License-Identifier: BSD-3-Clause
// Opening an input the same way in every reader: only regular files are read (a FIFO or a
// device could block open() or never end, and /dev/zero would fill memory), every failure
// says why (strerror), and an allocation that fails while reading names the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <new>
#include <string>

namespace octoray::detail {

/// Throws IoError "NAME: cannot open: <reason>" unless `path` is a regular file (symlinks
/// followed) that this process may read. Returns its size in bytes. Does not open it, so a
/// FIFO is refused without blocking.
std::uint64_t check_input_file(const std::filesystem::path& path);

/// check_input_file, then opens it (binary mode); throws IoError with strerror on failure.
std::ifstream open_input_file(const std::filesystem::path& path);

/// getline that stops at `max_chars`: a header or text line longer than that is not a line
/// of these formats. Returns false at the end of the input; throws IoError "PLACE: line
/// longer than N characters" when the limit is hit.
bool read_bounded_line(std::istream& in, std::string& line, std::size_t max_chars, const std::string& place);

[[noreturn]] void throw_out_of_memory(const std::filesystem::path& path);

/// Runs `read` and turns std::bad_alloc into IoError "NAME: out of memory while reading it",
/// so no allocation failure reaches the user without the file's name.
template <class Read>
auto naming_out_of_memory(const std::filesystem::path& path, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const std::bad_alloc&) {
    throw_out_of_memory(path);
  }
}

/// "1.5 GB", "12 kB", "17 bytes": a size a person reads.
std::string readable_bytes(std::uint64_t bytes);

}  // namespace octoray::detail
