# SPDX-License-Identifier: BSD-3-Clause
# A program outside the octoray tree that uses the installed package, as a user's would.
cmake_minimum_required(VERSION 3.22)
project(octoray_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(octoray REQUIRED)

add_executable(octoray_consumer main.cpp)
target_link_libraries(octoray_consumer PRIVATE octoray::octoray)

# An OctoMap program, built without octoray and with its accelerated insert call.
find_package(octomap REQUIRED)
add_executable(octomap_program octomap_program.cpp)
target_include_directories(octomap_program PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(octomap_program PRIVATE ${OCTOMAP_LIBRARIES})
add_executable(octomap_program_accelerated octomap_program.cpp)
target_compile_definitions(octomap_program_accelerated PRIVATE OCTORAY_ACCELERATED)
target_link_libraries(octomap_program_accelerated PRIVATE octoray::octoray)
