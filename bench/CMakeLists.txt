find_package(benchmark CONFIG REQUIRED)
include(geometry.cmake)

# Reading and writing mesh files (engine/io) on a generated 1M-triangle mesh.
add_executable(io_bench io_bench.cpp)
target_link_libraries(io_bench PRIVATE evenmesh::engine benchmark::benchmark evenmesh_build_flags)

# Inputs shared by the benchmarks: real scans when the developer mesh set is next to the repository.
add_library(evenmesh_bench_support STATIC support/inputs.cpp)
target_link_libraries(evenmesh_bench_support PUBLIC evenmesh::engine PRIVATE evenmesh_build_flags)
target_include_directories(evenmesh_bench_support PUBLIC ${PROJECT_SOURCE_DIR})

# One benchmark per stage of the remesher, on the P1 igea job.
add_executable(stage_bench stage_bench.cpp)
target_link_libraries(stage_bench PRIVATE evenmesh_bench_support benchmark::benchmark evenmesh_build_flags)

# Other remeshers, built on request for bench/peers/compare.sh (optional; see bench/peers/CMakeLists.txt).
add_subdirectory(peers)

# Memory and time of one smoothing step, explicit filter against the linear systems (bench/README.md,
# "The explicit filter against the linear-system approach").
# Not a Google Benchmark: each configuration runs in a child process so that its peak memory can be measured.
add_executable(smoothing_memory smoothing_memory.cpp)
target_link_libraries(smoothing_memory PRIVATE evenmesh_plot nlohmann_json::nlohmann_json evenmesh_build_flags)
