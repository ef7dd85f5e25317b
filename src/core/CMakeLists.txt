target_sources(octoray PRIVATE
  backend.cpp
  config.cpp
  key_collector.cpp
  leaf_range.cpp
  ray_lanes.cpp
  mapper.cpp
  node_update.cpp
  octree.cpp
  octree_keys.cpp
  octomap_bridge.cpp
  octree_ops.cpp
  octree_update.cpp
  ray_cast.cpp
  octomap_engine.cpp
  discretize.cpp
  serial_stage.cpp
  update_sort.cpp)
