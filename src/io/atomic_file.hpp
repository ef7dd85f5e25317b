// SPDX-License-Identifier: BSD-3-Clause
// Writes a file through a temporary beside it, renamed into place only when complete,
// so a failed or interrupted write never leaves a partial file or loses an older one.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>

namespace octoray::detail {

/// Calls `write` on a stream to a temporary file beside `path`, flushes it to disk and
/// renames it to `path`, so a crash or kill -9 at any moment leaves the old file or the
/// new one, never a partial file. Throws IoError naming `path` when any step fails; the
/// temporary is removed.
void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

}  // namespace octoray::detail
