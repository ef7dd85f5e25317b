find_package(benchmark REQUIRED)

add_library(octoray_bench_data STATIC bench_data.cpp)
target_link_libraries(octoray_bench_data PUBLIC octoray::octoray)
target_compile_definitions(octoray_bench_data PRIVATE OCTORAY_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

add_executable(octoray_insert_bench insert_bench.cpp)
target_link_libraries(octoray_insert_bench PRIVATE octoray_bench_data benchmark::benchmark)

add_executable(octoray_stage_bench stage_bench.cpp)
target_include_directories(octoray_stage_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(octoray_stage_bench PRIVATE octoray_bench_data benchmark::benchmark)

add_executable(octoray_mls_bench mls_bench.cpp)
target_link_libraries(octoray_mls_bench PRIVATE octoray_bench_data benchmark::benchmark)
