# SPDX-License-Identifier: BSD-3-Clause
find_package(benchmark REQUIRED)

add_library(octoray_bench_data STATIC bench_data.cpp)
target_link_libraries(octoray_bench_data PUBLIC octoray::octoray)
target_compile_definitions(octoray_bench_data PRIVATE OCTORAY_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

add_executable(octoray_insert_bench insert_bench.cpp)
target_link_libraries(octoray_insert_bench PRIVATE octoray_bench_data benchmark::benchmark)

add_executable(octoray_stage_bench stage_bench.cpp)
target_include_directories(octoray_stage_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(octoray_stage_bench PRIVATE octoray_bench_data benchmark::benchmark)

if(OCTORAY_WITH_VULKAN)
  # The OctoMap oracle of the tests is the baseline, linked into the same binary.
  add_executable(octoray_vulkan_bench vulkan_bench.cpp ${PROJECT_SOURCE_DIR}/tests/support/octomap_oracle.cpp)
  target_include_directories(octoray_vulkan_bench PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(octoray_vulkan_bench PRIVATE
    OCTORAY_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  target_compile_options(octoray_vulkan_bench PRIVATE -ffp-contract=off)
  target_link_libraries(octoray_vulkan_bench PRIVATE octoray::octoray benchmark::benchmark TBB::tbb)
endif()
add_executable(octoray_mls_bench mls_bench.cpp)
target_link_libraries(octoray_mls_bench PRIVATE octoray_bench_data benchmark::benchmark)

add_executable(octoray_query_bench query_bench.cpp)
target_link_libraries(octoray_query_bench PRIVATE octoray_bench_data benchmark::benchmark)

add_executable(octoray_octomap_backend_bench octomap_backend_bench.cpp)
target_link_libraries(octoray_octomap_backend_bench PRIVATE octoray_bench_data benchmark::benchmark)
target_compile_definitions(octoray_octomap_backend_bench PRIVATE OCTORAY_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

add_executable(octoray_bridge_bench bridge_bench.cpp)
target_link_libraries(octoray_bridge_bench PRIVATE octoray_bench_data benchmark::benchmark)

add_executable(octoray_localization_bench localization_bench.cpp)
target_link_libraries(octoray_localization_bench PRIVATE octoray::octoray benchmark::benchmark)

add_executable(octoray_representations_bench representations_bench.cpp)
target_link_libraries(octoray_representations_bench PRIVATE octoray_bench_data benchmark::benchmark)
target_compile_definitions(octoray_representations_bench PRIVATE OCTORAY_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
