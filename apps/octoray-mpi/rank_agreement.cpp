// SPDX-License-Identifier: BSD-3-Clause
#include "rank_agreement.hpp"

#include <climits>
#include <exception>
#include <new>
#include <vector>

namespace octoray::mpi {

void check_mpi(int result, const char* call) {
  if (result == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(result, text, &length);
  throw std::runtime_error(std::string(call) + ": " + std::string(text, static_cast<std::size_t>(length)));
}

int mpi_count(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error(std::string(what) + " exceed MPI's count limit (" + std::to_string(n) + ")");
  return static_cast<int>(n);
}

void all_or_none(MPI_Comm comm, const std::function<void()>& step) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  std::string message;
  bool failed = false;
  try {
    step();
  } catch (const std::bad_alloc&) {
    failed = true;
    message = "out of memory";
  } catch (const std::exception& error) {
    failed = true;
    message = error.what();
  }
  int first_failed = failed ? rank : ranks;
  check_mpi(MPI_Allreduce(MPI_IN_PLACE, &first_failed, 1, MPI_INT, MPI_MIN, comm), "MPI_Allreduce");
  if (first_failed == ranks) return;
  int length = static_cast<int>(message.size());
  check_mpi(MPI_Bcast(&length, 1, MPI_INT, first_failed, comm), "MPI_Bcast");
  std::vector<char> text(message.begin(), message.end());
  text.resize(static_cast<std::size_t>(length));
  check_mpi(MPI_Bcast(text.data(), length, MPI_CHAR, first_failed, comm), "MPI_Bcast");
  throw RankFailure(first_failed, std::string(text.begin(), text.end()));
}

}  // namespace octoray::mpi
