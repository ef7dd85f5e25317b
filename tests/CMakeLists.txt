find_package(GTest REQUIRED)
include(GoogleTest)

add_library(octoray_test_support STATIC support/octomap_oracle.cpp)
target_include_directories(octoray_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(octoray_test_support PUBLIC octoray::octoray GTest::gtest GTest::gtest_main)
target_compile_definitions(octoray_test_support PUBLIC OCTORAY_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_compile_options(octoray_test_support PUBLIC -ffp-contract=off)

# octoray_add_test(NAME source...) : one GoogleTest binary, its tests registered with ctest.
function(octoray_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE octoray_test_support TBB::tbb)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

octoray_add_test(octree_test octree_test.cpp)
octoray_add_test(exactness_test exactness_test.cpp)
octoray_add_test(readers_test readers_test.cpp)
octoray_add_test(reader_errors_test reader_errors_test.cpp)
octoray_add_test(batch_update_test batch_update_test.cpp)

# Fine resolutions take OctoMap minutes and gigabytes: run with `ctest -L long`.
add_executable(exactness_long_test exactness_long_test.cpp)
target_link_libraries(exactness_long_test PRIVATE octoray_test_support)
gtest_discover_tests(exactness_long_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 3600 LABELS long)

find_program(OCTORAY_GRAPH2TREE_PROGRAM graph2tree)
octoray_add_test(simulate_test simulate_test.cpp)
target_compile_definitions(simulate_test PRIVATE
  OCTORAY_GRAPH2TREE="$<$<BOOL:${OCTORAY_GRAPH2TREE_PROGRAM}>:${OCTORAY_GRAPH2TREE_PROGRAM}>")

# The CLI's benchmark runner and the commands end to end, when the CLI is built.
if(TARGET octoray_bench_runner)
  octoray_add_test(bench_runner_test bench_runner_test.cpp)
  target_link_libraries(bench_runner_test PRIVATE octoray_bench_runner)
  add_test(NAME cli_bench_json_and_plots
           COMMAND ${CMAKE_COMMAND} -DOCTORAY=$<TARGET_FILE:octoray_cli> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli_bench -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bench_test.cmake)
endif()
