// SPDX-License-Identifier: BSD-3-Clause
#include "io/atomic_file.hpp"

#include <octoray/io.hpp>

#include <cerrno>
#include <fcntl.h>
#include <cstring>
#include <string>
#include <unistd.h>

namespace octoray::detail {

namespace {

/// Flushes a closed file (or a folder) to disk, so that the rename cannot reach the disk
/// before the data does and leave an empty file after a power loss.
bool sync_to_disk(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  return synced;
}

}  // namespace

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
  if (!sync_to_disk(temporary)) {
    const std::string reason = std::strerror(errno);
    std::filesystem::remove(temporary, ignored);
    throw IoError(path.string() + ": cannot flush to disk: " + reason);
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, ignored);
    throw IoError(path.string() + ": cannot replace: " + error.message());
  }
  // The rename itself lives in the folder; a folder that cannot be synced loses no data.
  sync_to_disk(path.parent_path().empty() ? "." : path.parent_path());
}

}  // namespace octoray::detail
