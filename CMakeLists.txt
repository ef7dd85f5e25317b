# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.22)
project(octoray VERSION 0.1.0 LANGUAGES CXX)

option(OCTORAY_WITH_VULKAN "Build the Vulkan compute backend" ON)
option(OCTORAY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OCTORAY_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(OCTORAY_BUILD_APPS "Build the octoray CLI" ON)
option(OCTORAY_SANITIZE "Build every target with AddressSanitizer and UBSan (tests; not for install)" OFF)
option(OCTORAY_BUILD_FUZZERS "Build the libFuzzer targets under fuzz/ (clang; implies the sanitizers)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
find_package(TBB REQUIRED)
# OpenVDB for `octoray map --grid OUT.vdb`: on when found. Found by hand: Debian's
# libopenvdb-dev ships no CMake config, only OpenVDB's FindOpenVDB.cmake, which requires
# Boost iostreams and brings its own FindTBB. The library needs TBB (linked already) and,
# for OpenVDB 10's half floats, Imath.
find_path(OCTORAY_OPENVDB_INCLUDE_DIR openvdb/openvdb.h)
find_library(OCTORAY_OPENVDB_LIBRARY openvdb)
find_package(Imath CONFIG QUIET)
if(OCTORAY_OPENVDB_INCLUDE_DIR AND OCTORAY_OPENVDB_LIBRARY AND TARGET Imath::Imath)
  set(OCTORAY_OPENVDB_FOUND ON)
else()
  set(OCTORAY_OPENVDB_FOUND OFF)
endif()
option(OCTORAY_WITH_OPENVDB "Write the dense voxel grid as OpenVDB .vdb (Debian: libopenvdb-dev)"
       ${OCTORAY_OPENVDB_FOUND})
if(OCTORAY_WITH_OPENVDB AND NOT OCTORAY_OPENVDB_FOUND)
  message(FATAL_ERROR "OCTORAY_WITH_OPENVDB is on but OpenVDB (openvdb/openvdb.h, libopenvdb, Imath) was not found "
                      "(Debian: apt install libopenvdb-dev)")
endif()
message(STATUS "octoray: OpenVDB .vdb output ${OCTORAY_WITH_OPENVDB}")

# octoray-mpi (docs/distributed.md): on when an MPI is found, as Debian's libopenmpi-dev.
find_package(MPI COMPONENTS CXX QUIET)
option(OCTORAY_MPI "Build octoray-mpi, mapping over MPI ranks" ${MPI_CXX_FOUND})
if(OCTORAY_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "OCTORAY_MPI is on but no MPI was found (Debian: apt install libopenmpi-dev openmpi-bin)")
endif()

add_subdirectory(src)
if(OCTORAY_BUILD_APPS)
  add_subdirectory(apps/octoray)
  if(OCTORAY_MPI)
    add_subdirectory(apps/octoray-mpi)
  endif()
endif()
if(OCTORAY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
include(cmake/OctorayPython.cmake)
if(OCTORAY_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(OCTORAY_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(OCTORAY_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(OCTORAY_SANITIZE OR OCTORAY_BUILD_FUZZERS)
  include(cmake/OctoraySanitize.cmake)
  octoray_sanitize_targets(${PROJECT_SOURCE_DIR})
endif()

include(CMakePackageConfigHelpers)
install(DIRECTORY include/octoray DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT octorayTargets NAMESPACE octoray::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/octoray)
configure_package_config_file(cmake/octorayConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/octorayConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/octoray)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/octorayConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/octorayConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/octorayConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/octoray)
