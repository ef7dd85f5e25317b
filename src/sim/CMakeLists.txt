target_sources(octoray PRIVATE
  lidar_simulator.cpp
  simulate_config.cpp
  trajectory.cpp
  graph_writer.cpp)
