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
  octree_png.cpp
  ply_header.cpp
  ply_reader.cpp
  point_cloud_map.cpp
  png_file.cpp
  pose_files.cpp
  scan_memory.cpp
  scan_source.cpp
  text_numbers.cpp
  voxel_points.cpp
  xyz_reader.cpp)
if(OCTORAY_WITH_OPENVDB)
  target_sources(octoray PRIVATE vdb_file.cpp)
  target_include_directories(octoray SYSTEM PRIVATE ${OCTORAY_OPENVDB_INCLUDE_DIR})
  target_link_libraries(octoray PRIVATE ${OCTORAY_OPENVDB_LIBRARY} Imath::Imath)
else()
  target_sources(octoray PRIVATE vdb_unavailable.cpp)
endif()
