# SPDX-License-Identifier: BSD-3-Clause
# octoray-mpi: `octoray map` over MPI ranks (docs/distributed.md). Built with OCTORAY_MPI.
add_executable(octoray_mpi
  main.cpp
  rank_agreement.cpp
  scan_dealer.cpp
  shard_table.cpp
  update_exchange.cpp
  rank_mapper.cpp
  shard_pieces.cpp
  top_tree.cpp
  distributed_file.cpp
  rank_summary.cpp
  rank_checkpoints.cpp
  rank_status.cpp
  job_launcher.cpp)
set_target_properties(octoray_mpi PROPERTIES OUTPUT_NAME octoray-mpi)
# Part of the project: it runs the library's stages (src/core) and atomic writes (src/io).
target_include_directories(octoray_mpi PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(octoray_mpi PRIVATE octoray::octoray octoray_map_args MPI::MPI_CXX TBB::tbb)
target_compile_options(octoray_mpi PRIVATE -Wall -Wextra)
# The launcher (--ranks) runs this mpirun when it is there, else the one on PATH.
target_compile_definitions(octoray_mpi PRIVATE OCTORAY_MPIEXEC_PATH="${MPIEXEC_EXECUTABLE}")

install(TARGETS octoray_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
