target_sources(octoray PRIVATE
  atomic_file.cpp
  binary_file.cpp
  binary_tree_body.cpp
  graph_nodes.cpp
  graph_reader.cpp
  input_file.cpp
  kitti_reader.cpp
  npy_file.cpp
  octree_files.cpp
  octomath_pose.cpp
  octree_png.cpp
  ply_header.cpp
  ply_reader.cpp
  point_cloud_map.cpp
  png_file.cpp
  pose_files.cpp
  read_ahead.cpp
  scan_memory.cpp
  scan_source.cpp
  text_numbers.cpp
  voxel_points.cpp
  xyz_reader.cpp)
if(OCTORAY_WITH_OPENVDB)
  # OpenVDB lives in a module loaded on the first .vdb write (vdb_module.hpp says why).
  add_library(octoray_vdb MODULE vdb_module.cpp)
  target_include_directories(octoray_vdb PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_include_directories(octoray_vdb SYSTEM PRIVATE ${OCTORAY_OPENVDB_INCLUDE_DIR})
  target_link_libraries(octoray_vdb PRIVATE ${OCTORAY_OPENVDB_LIBRARY} Imath::Imath TBB::tbb)
  target_compile_options(octoray_vdb PRIVATE -Wall -Wextra)
  install(TARGETS octoray_vdb LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/octoray)

  target_sources(octoray PRIVATE vdb_file.cpp)
  target_compile_definitions(octoray PRIVATE
    OCTORAY_VDB_MODULE_BUILD_PATH="$<TARGET_FILE:octoray_vdb>"
    OCTORAY_VDB_MODULE_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/octoray/$<TARGET_FILE_NAME:octoray_vdb>")
  target_link_libraries(octoray PRIVATE ${CMAKE_DL_LIBS})
  # Whatever writes a .vdb needs the module built.
  add_dependencies(octoray octoray_vdb)
else()
  target_sources(octoray PRIVATE vdb_unavailable.cpp)
endif()
