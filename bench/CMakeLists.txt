# SPDX-License-Identifier: BSD-3-Clause
find_package(benchmark REQUIRED)

if(OCTORAY_WITH_VULKAN)
  # The OctoMap oracle of the tests is the baseline, linked into the same binary.
  add_executable(octoray_vulkan_bench vulkan_bench.cpp ${PROJECT_SOURCE_DIR}/tests/support/octomap_oracle.cpp)
  target_include_directories(octoray_vulkan_bench PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(octoray_vulkan_bench PRIVATE
    OCTORAY_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  target_compile_options(octoray_vulkan_bench PRIVATE -ffp-contract=off)
  target_link_libraries(octoray_vulkan_bench PRIVATE octoray::octoray benchmark::benchmark TBB::tbb)
endif()
