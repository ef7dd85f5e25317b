target_sources(octoray PRIVATE tbb_stage.cpp)
