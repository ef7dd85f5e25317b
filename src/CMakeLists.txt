# SPDX-License-Identifier: BSD-3-Clause
# One library; each folder adds its sources with target_sources().
add_library(octoray)
add_library(octoray::octoray ALIAS octoray)
set_target_properties(octoray PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME octoray)
target_include_directories(octoray
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(octoray PUBLIC Eigen3::Eigen PRIVATE TBB::tbb)
# Public: Octree converts to and from octomap::OcTree.
target_link_libraries(octoray PUBLIC octomap octomath)
# Exactness with OctoMap needs IEEE float steps: no FMA contraction, no fast-math.
target_compile_options(octoray PRIVATE -ffp-contract=off -Wall -Wextra)

# The backend table names every backend's folder (and OCTORAY_HAVE_VULKAN picks its row).
target_sources(octoray PRIVATE backend_table.cpp)
add_subdirectory(core)
add_subdirectory(tbb)
add_subdirectory(io)
if(OCTORAY_WITH_VULKAN)
  add_subdirectory(vulkan)
endif()
add_subdirectory(mls)
add_subdirectory(sim)
add_subdirectory(localization)

install(TARGETS octoray EXPORT octorayTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
