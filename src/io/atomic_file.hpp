// SPDX-License-Identifier: BSD-3-Clause
// Writes a file through a temporary beside it, renamed into place only when complete,
// so a failed or interrupted write never leaves a partial file or loses an older one.
// A path that is a symbolic link is written through the link: the link stays, its target
// is replaced.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>

namespace octoray::detail {

/// The file a write to `path` replaces: `path` itself, or the end of its chain of symbolic
/// links (a dangling link's target, resolved from the link's folder).
std::filesystem::path resolve_output_link(const std::filesystem::path& path);

/// Removes the temporaries that killed writes to `path` left beside it (".NAME.tmpPID" of a
/// process that no longer runs). Failures to remove are ignored: they cost disk, not data.
void remove_stale_temporaries(const std::filesystem::path& path);

/// Calls `write` on a stream to a temporary file beside `path`, flushes it to disk and
/// renames it to `path`, so a crash or kill -9 at any moment leaves the old file or the
/// new one, never a partial file. Throws IoError naming `path` when any step fails; the
/// temporary is removed. Temporaries of earlier killed writes to `path` are removed first.
void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

}  // namespace octoray::detail
