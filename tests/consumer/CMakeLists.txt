# SPDX-License-Identifier: BSD-3-Clause
# A program outside the octoray tree that uses the installed package, as a user's would.
cmake_minimum_required(VERSION 3.22)
project(octoray_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(octoray REQUIRED)

add_executable(octoray_consumer main.cpp)
target_link_libraries(octoray_consumer PRIVATE octoray::octoray)
