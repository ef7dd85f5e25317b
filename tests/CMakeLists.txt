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
octoray_add_test(octomap_bridge_test octomap_bridge_test.cpp)
octoray_add_test(exactness_test exactness_test.cpp)
octoray_add_test(mapper_test mapper_test.cpp)
octoray_add_test(batch_update_test batch_update_test.cpp)
octoray_add_test(merge_split_test merge_split_test.cpp)
octoray_add_test(tree_writer_test tree_writer_test.cpp)
octoray_add_test(ray_lanes_test ray_lanes_test.cpp)
octoray_add_test(lane_feed_test lane_feed_test.cpp)
octoray_add_test(free_word_log_test free_word_log_test.cpp)
octoray_add_test(serial_walk_test serial_walk_test.cpp)
octoray_add_test(chunk_buffer_test chunk_buffer_test.cpp)
octoray_add_test(readers_test readers_test.cpp)
octoray_add_test(reader_errors_test reader_errors_test.cpp)
octoray_add_test(read_ahead_test read_ahead_test.cpp)
octoray_add_test(tree_file_errors_test tree_file_errors_test.cpp)
octoray_add_test(scan_memory_test scan_memory_test.cpp)

octoray_add_test(update_sort_test update_sort_test.cpp)
octoray_add_test(ray_cast_backend_test ray_cast_backend_test.cpp)

if(OCTORAY_WITH_VULKAN)
  # Vulkan tests use the library's private validation switch and the generated SPIR-V.
  foreach(name exactness_test mapper_test ray_cast_backend_test)
    target_compile_definitions(${name} PRIVATE OCTORAY_HAVE_VULKAN)
  endforeach()
  octoray_add_test(vulkan_layout_test vulkan_layout_test.cpp)
  target_include_directories(vulkan_layout_test PRIVATE ${OCTORAY_SPIRV_INCLUDE_DIRS})
  add_dependencies(vulkan_layout_test octoray_spirv)
  octoray_add_test(vulkan_stage_test vulkan_stage_test.cpp)
  target_compile_definitions(vulkan_stage_test PRIVATE OCTORAY_HAVE_VULKAN)
endif()

# Fine resolutions take OctoMap minutes and gigabytes: run with `ctest -L long`.
add_executable(exactness_long_test exactness_long_test.cpp)
target_link_libraries(exactness_long_test PRIVATE octoray_test_support)
gtest_discover_tests(exactness_long_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 3600 LABELS long)

# Tests that run the built CLI (and graph2tree, where octomap-tools is installed).
if(OCTORAY_BUILD_APPS)
  find_program(OCTORAY_GRAPH2TREE graph2tree)
  if(NOT OCTORAY_GRAPH2TREE)
    set(OCTORAY_GRAPH2TREE "")  # the graph2tree comparisons skip themselves
  endif()
  add_library(octoray_cli_test_support STATIC support/cli_runner.cpp)
  target_link_libraries(octoray_cli_test_support PUBLIC octoray_test_support)
  target_compile_definitions(octoray_cli_test_support PRIVATE
    OCTORAY_CLI_PATH="$<TARGET_FILE:octoray_cli>" OCTORAY_GRAPH2TREE_PATH="${OCTORAY_GRAPH2TREE}")
  add_dependencies(octoray_cli_test_support octoray_cli)

  foreach(name cli_errors_test cli_inspect_test cli_long_run_test cli_bad_values_test cli_files_test
               cli_localize_test cli_representations_test)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE octoray_cli_test_support)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endforeach()

  # query, export and render against liboctomap reading the same files (PNGs decoded).
  find_package(PNG REQUIRED)
  add_executable(cli_tree_view_test cli_tree_view_test.cpp)
  target_link_libraries(cli_tree_view_test PRIVATE octoray_cli_test_support PNG::PNG)
  gtest_discover_tests(cli_tree_view_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

  # The 0.1 m and 0.05 m cases take minutes (graph2tree itself is slow): label `long`.
  add_executable(cli_exactness_test cli_exactness_test.cpp)
  target_link_libraries(cli_exactness_test PRIVATE octoray_cli_test_support)
  gtest_discover_tests(cli_exactness_test TEST_FILTER "-Long/*" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  gtest_discover_tests(cli_exactness_test TEST_FILTER "Long/*" DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 1800 LABELS long)

  # octoray-mpi against `octoray map`, through mpiexec with more ranks than cores.
  if(OCTORAY_MPI)
    add_executable(mpi_map_test mpi_map_test.cpp)
    target_link_libraries(mpi_map_test PRIVATE octoray_cli_test_support)
    target_compile_definitions(mpi_map_test PRIVATE
      OCTORAY_MPI_PATH="$<TARGET_FILE:octoray_mpi>" OCTORAY_MPIEXEC_PATH="${MPIEXEC_EXECUTABLE}")
    add_dependencies(mpi_map_test octoray_mpi)
    gtest_discover_tests(mpi_map_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endif()

# find_package(octoray) from another project, against an installed copy of this build.
# Not in a sanitizer build: its library needs the sanitizer runtime the consumer lacks.
if(NOT OCTORAY_SANITIZE)
  add_test(NAME find_package_consumer
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_test -DGENERATOR=${CMAKE_GENERATOR}
            -DGRAPH=${CMAKE_CURRENT_SOURCE_DIR}/data/ouster-os1-128/scans.graph
            -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(find_package_consumer PROPERTIES TIMEOUT 600)
endif()
octoray_add_test(mls_update_test mls_update_test.cpp)
octoray_add_test(mls_file_test mls_file_test.cpp)
octoray_add_test(mls_elevation_test mls_elevation_test.cpp)
octoray_add_test(elevation_map_test elevation_map_test.cpp)
if(OCTORAY_WITH_OPENVDB)
  octoray_add_test(voxel_grid_vdb_test voxel_grid_vdb_test.cpp)
  target_include_directories(voxel_grid_vdb_test SYSTEM PRIVATE ${OCTORAY_OPENVDB_INCLUDE_DIR})
  target_link_libraries(voxel_grid_vdb_test PRIVATE ${OCTORAY_OPENVDB_LIBRARY} Imath::Imath)
endif()
octoray_add_test(height_map_test height_map_test.cpp)
octoray_add_test(point_cloud_map_test point_cloud_map_test.cpp)
octoray_add_test(voxel_grid_test voxel_grid_test.cpp)
if(OCTORAY_WITH_VULKAN)
  target_compile_definitions(voxel_grid_test PRIVATE OCTORAY_HAVE_VULKAN)
endif()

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

# Queries on an Octree (ray casts, ray keys, single updates, leaf ranges, change
# detection, concurrent readers) against liboctomap on the same tree.
octoray_add_test(ray_cast_test ray_cast_test.cpp)
octoray_add_test(node_update_test node_update_test.cpp)
octoray_add_test(change_detection_test change_detection_test.cpp)
if(OCTORAY_WITH_VULKAN)
  target_compile_definitions(change_detection_test PRIVATE OCTORAY_HAVE_VULKAN)
endif()
octoray_add_test(leaf_range_test leaf_range_test.cpp)
octoray_add_test(concurrent_queries_test concurrent_queries_test.cpp)
octoray_add_test(class_grid_test class_grid_test.cpp)

# The accelerated insert into OctoMap's own trees; every point of the scans at 30 m is `long`.
add_executable(octomap_backend_test octomap_backend_test.cpp)
target_link_libraries(octomap_backend_test PRIVATE octoray_test_support TBB::tbb)
target_include_directories(octomap_backend_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
octoray_add_test(octomap_backend_types_test octomap_backend_types_test.cpp)
octoray_add_test(mapper_options_test mapper_options_test.cpp)
if(OCTORAY_WITH_VULKAN)
  target_compile_definitions(mapper_options_test PRIVATE OCTORAY_HAVE_VULKAN)
  target_compile_definitions(octomap_backend_test PRIVATE OCTORAY_HAVE_VULKAN)
  target_compile_definitions(octomap_backend_types_test PRIVATE OCTORAY_HAVE_VULKAN)
endif()
gtest_discover_tests(octomap_backend_test TEST_FILTER "-*Long*" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
gtest_discover_tests(octomap_backend_test TEST_FILTER "*Long*" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800 LABELS long)

# 6D localization on simulated logs in geb079.bt and a staircase.
octoray_add_test(localization_test localization_test.cpp)
