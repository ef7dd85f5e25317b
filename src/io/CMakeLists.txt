target_sources(octoray PRIVATE
  atomic_file.cpp
  binary_file.cpp
  binary_tree_body.cpp
  graph_reader.cpp
  input_file.cpp
  kitti_reader.cpp
  octree_files.cpp
  octree_png.cpp
  ply_header.cpp
  ply_reader.cpp
  png_file.cpp
  pose_files.cpp
  scan_memory.cpp
  scan_source.cpp
  text_numbers.cpp
  voxel_points.cpp
  xyz_reader.cpp)
