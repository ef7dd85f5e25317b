target_sources(octoray PRIVATE
  cell_groups.cpp
  elevation_map.cpp
  measurements.cpp
  mls_map.cpp
  mls_queries.cpp
  patch_tile.cpp
  patch_update.cpp
  traversability.cpp)
