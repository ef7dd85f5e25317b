# SPDX-License-Identifier: BSD-3-Clause
# libFuzzer targets, one per reader (run them with scripts/fuzz.sh). The library and
# these targets are instrumented by OCTORAY_SANITIZE_FLAGS (top level); the targets alone
# link libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "OCTORAY_BUILD_FUZZERS needs clang (libFuzzer); configure with CXX=clang++")
endif()

function(octoray_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE octoray::octoray)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

octoray_add_fuzzer(fuzz_graph fuzz_graph.cpp)
octoray_add_fuzzer(fuzz_kitti fuzz_kitti.cpp)
octoray_add_fuzzer(fuzz_ply fuzz_ply.cpp)
octoray_add_fuzzer(fuzz_xyz fuzz_xyz.cpp)
octoray_add_fuzzer(fuzz_ot fuzz_tree.cpp)
target_compile_definitions(fuzz_ot PRIVATE OCTORAY_FUZZ_TREE_EXTENSION=".ot")
octoray_add_fuzzer(fuzz_bt fuzz_tree.cpp)
target_compile_definitions(fuzz_bt PRIVATE OCTORAY_FUZZ_TREE_EXTENSION=".bt")
# The harness computes the .mls checksum with zlib, as the writer does.
find_package(ZLIB REQUIRED)
octoray_add_fuzzer(fuzz_mls fuzz_mls.cpp)
target_link_libraries(fuzz_mls PRIVATE ZLIB::ZLIB)
