// SPDX-License-Identifier: BSD-3-Clause
// How the ranks fail together: a step that throws on one rank must end every rank (else the
// others wait forever in the next collective call), with one message that names the rank.
#pragma once

#include <mpi.h>

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace octoray::mpi {

/// A failure every rank knows of: what() is "rank R: <the failing rank's message>".
class RankFailure : public std::runtime_error {
 public:
  RankFailure(int rank, const std::string& message)
      : std::runtime_error("rank " + std::to_string(rank) + ": " + message), rank_(rank) {}
  int rank() const { return rank_; }

 private:
  int rank_;
};

/// Runs `step` on every rank of `comm` (a collective call). When it throws on any rank,
/// every rank throws RankFailure with the message of the lowest rank that failed. Nothing
/// inside `step` may itself be collective over `comm` when another rank could throw first.
void all_or_none(MPI_Comm comm, const std::function<void()>& step);

/// Calls MPI with a check: MPI's own errors abort the job by default (MPI_ERRORS_ARE_FATAL),
/// so a returned error only comes from a communicator set to return them.
void check_mpi(int result, const char* call);

/// `n` as an MPI count; throws, naming `what` was counted, past MPI's int limit.
int mpi_count(std::size_t n, const char* what);

}  // namespace octoray::mpi
