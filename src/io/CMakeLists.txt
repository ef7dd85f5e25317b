target_sources(octoray PRIVATE
  atomic_file.cpp
  binary_file.cpp
  octree_files.cpp
  pose_files.cpp
  text_numbers.cpp)
