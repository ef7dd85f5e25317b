// SPDX-License-Identifier: BSD-3-Clause
#include "io/atomic_file.hpp"

#include <octoray/io.hpp>

#include <cerrno>
#include <cstring>
#include <string>
#include <unistd.h>

namespace octoray::detail {

void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  std::error_code ignored;  // cleaning up after a failure must not hide the failure
  // Hidden, beside the target (rename must not cross file systems), unique per process.
  std::string temporary_name = ".";
  temporary_name += path.filename().string();
  temporary_name += ".tmp";
  temporary_name += std::to_string(::getpid());
  const std::filesystem::path temporary = path.parent_path() / temporary_name;
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(path.string() + ": cannot write: " + std::strerror(errno));
    try {
      write(out);
      out.flush();
    } catch (...) {
      out.close();
      std::filesystem::remove(temporary, ignored);
      throw;
    }
    if (!out) {
      const std::string reason = std::strerror(errno);
      out.close();
      std::filesystem::remove(temporary, ignored);
      throw IoError(path.string() + ": write failed: " + reason);
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, ignored);
    throw IoError(path.string() + ": cannot replace: " + error.message());
  }
}

}  // namespace octoray::detail
