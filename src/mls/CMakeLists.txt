find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
target_link_libraries(octoray PRIVATE ZLIB::ZLIB PNG::PNG)
target_sources(octoray PRIVATE
  cell_groups.cpp
  elevation_files.cpp
  elevation_map.cpp
  height_map.cpp
  measurements.cpp
  mls_config.cpp
  mls_file.cpp
  mls_from_octree.cpp
  mls_map.cpp
  mls_ply.cpp
  mls_png.cpp
  mls_queries.cpp
  patch_tile.cpp
  patch_update.cpp
  traversability.cpp)
