target_sources(octoray PRIVATE
  beam_model.cpp
  divergence.cpp
  localization_config.cpp
  localization_scans.cpp
  motion_model.cpp
  particle_filter.cpp
  pose_math.cpp
  resampling.cpp
  sensor_update.cpp)
