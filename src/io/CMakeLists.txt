target_sources(octoray PRIVATE
  atomic_file.cpp
  octree_files.cpp)
