// SPDX-License-Identifier: BSD-3-Clause
// What a rank tells octoray-mpi's launcher (job_launcher.hpp) it is doing, so that when it
// dies the launcher can name the file and scan it was on: a dead process cannot say, and
// under Open MPI 4.1 the other ranks are ended before they could. Off unless the launcher
// started the job (it names a folder in OCTORAY_MPI_STATUS_DIR); then rank R keeps one
// line in FOLDER/rank-R and creates FOLDER/rank-R.ended when it ends by itself or is ended
// by its parent (mpirun or orted ending the job), so the rank without it is the one that died.
#pragma once

#include <filesystem>
#include <string>

namespace octoray::mpi::rank_status {

inline constexpr const char* kFolderVariable = "OCTORAY_MPI_STATUS_DIR";

/// Starts reporting for `rank` when the launcher asked for it; else every call is a no-op.
void start(int rank);
/// Replaces this rank's line: what it does now ("tracing FILE scan 3").
void report(const std::string& doing);
/// Rank 0: the output file, whose temporaries the launcher removes after a death.
void report_output(const std::filesystem::path& output);
/// This rank ends by itself (any exit code): it did not die.
void end();

}  // namespace octoray::mpi::rank_status
