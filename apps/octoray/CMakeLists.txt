# SPDX-License-Identifier: BSD-3-Clause
# The octoray CLI: one file per subcommand, registered in main.cpp.
find_package(CLI11 CONFIG REQUIRED)

# The benchmark's measuring and reporting, apart from the CLI so the tests can call them.
add_library(octoray_bench_runner STATIC bench_runner.cpp bench_report.cpp)
target_include_directories(octoray_bench_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(octoray_bench_runner PUBLIC octoray::octoray CLI11::CLI11 PRIVATE TBB::tbb)
target_compile_options(octoray_bench_runner PRIVATE -Wall -Wextra)

# What `octoray map` and `octoray-mpi` (apps/octoray-mpi) share: the map options and their
# checks, the one error report, the summary's peak memory, checkpoints.
find_package(ZLIB REQUIRED)  # checkpoint checksums
add_library(octoray_map_args STATIC
  checkpoint.cpp
  map_args.cpp
  map_options.cpp
  cli_checks.cpp
  run_command.cpp
  mls_output.cpp
  more_outputs.cpp
  map_summary.cpp
  devices_command.cpp)
target_include_directories(octoray_map_args PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(octoray_map_args PUBLIC octoray::octoray CLI11::CLI11 TBB::tbb PRIVATE ZLIB::ZLIB)
target_compile_options(octoray_map_args PRIVATE -Wall -Wextra)

add_executable(octoray_cli
  main.cpp
  progress.cpp
  map_command.cpp
  mls_command.cpp
  info_command.cpp
  stop_signal.cpp
  compare_command.cpp
  query_command.cpp
  export_command.cpp
  render_command.cpp
  simulate_command.cpp
  localize_command.cpp
  localize_report.cpp
  bench_command.cpp
  tree_diff.cpp)
set_target_properties(octoray_cli PROPERTIES OUTPUT_NAME octoray)
# The CLI is part of the project: it may use the library's private helpers (atomic writes,
# stage timers) and its headers in src/.
target_include_directories(octoray_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(octoray_cli PRIVATE octoray::octoray octoray_map_args octoray_bench_runner CLI11::CLI11 TBB::tbb)
target_compile_options(octoray_cli PRIVATE -Wall -Wextra)
target_compile_definitions(octoray_cli PRIVATE OCTORAY_VERSION="${PROJECT_VERSION}")

install(TARGETS octoray_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
