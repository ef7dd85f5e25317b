target_sources(octoray PRIVATE
  lidar_simulator.cpp
  trajectory.cpp
  graph_writer.cpp)
