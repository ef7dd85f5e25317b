target_sources(octoray PRIVATE
  backend.cpp
  config.cpp
  key_collector.cpp
  ray_lanes.cpp
  mapper.cpp
  octree.cpp
  octomap_bridge.cpp
  octree_ops.cpp
  octree_update.cpp
  octomap_engine.cpp
  discretize.cpp
  serial_stage.cpp
  update_sort.cpp)
