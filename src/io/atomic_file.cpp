// SPDX-License-Identifier: BSD-3-Clause
#include "io/atomic_file.hpp"

#include <octoray/io.hpp>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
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

/// ".NAME.tmp": the temporary of a write to NAME is this and the writer's process id.
std::string temporary_prefix(const std::filesystem::path& target) {
  std::string prefix = ".";  // appended, not concatenated: GCC 12 warns wrongly on "." + string
  prefix += target.filename().string();
  prefix += ".tmp";
  return prefix;
}

}  // namespace

std::filesystem::path resolve_output_link(const std::filesystem::path& path) {
  std::filesystem::path target = path;
  std::error_code error;
  // 40 links, as the kernel's own limit (ELOOP); a longer chain is left for open() to refuse.
  for (int links = 0; links < 40 && std::filesystem::is_symlink(target, error); ++links) {
    const std::filesystem::path next = std::filesystem::read_symlink(target, error);
    if (error) break;
    target = next.is_absolute() ? next : target.parent_path() / next;
  }
  return target;
}

void remove_stale_temporaries(const std::filesystem::path& path) {
  const std::filesystem::path target = resolve_output_link(path);
  const std::string prefix = temporary_prefix(target);
  const std::filesystem::path folder = target.parent_path().empty() ? "." : target.parent_path();
  std::error_code ignored;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ignored)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    // A temporary of a process still alive (another run writing now) is not stale.
    if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    std::filesystem::remove(entry.path(), ignored);
  }
}

void write_atomically(const std::filesystem::path& link_or_path, const std::function<void(std::ostream&)>& write) {
  std::error_code ignored;  // cleaning up after a failure must not hide the failure
  const std::filesystem::path path = resolve_output_link(link_or_path);
  remove_stale_temporaries(path);
  // Hidden, beside the target (rename must not cross file systems), unique per process.
  const std::filesystem::path temporary = path.parent_path() / (temporary_prefix(path) + std::to_string(::getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(link_or_path.string() + ": cannot write: " + std::strerror(errno));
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
      throw IoError(link_or_path.string() + ": write failed: " + reason);
    }
  }
  if (!sync_to_disk(temporary)) {
    const std::string reason = std::strerror(errno);
    std::filesystem::remove(temporary, ignored);
    throw IoError(link_or_path.string() + ": cannot flush to disk: " + reason);
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, ignored);
    throw IoError(link_or_path.string() + ": cannot replace: " + error.message());
  }
  // The rename itself lives in the folder; a folder that cannot be synced loses no data.
  sync_to_disk(path.parent_path().empty() ? "." : path.parent_path());
}

}  // namespace octoray::detail
