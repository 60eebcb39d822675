find_package(benchmark CONFIG REQUIRED)
include(geometry.cmake)

# Reading and writing mesh files (engine/io) on a generated 1M-triangle mesh.
add_executable(io_bench io_bench.cpp)
target_link_libraries(io_bench PRIVATE evenmesh::engine benchmark::benchmark evenmesh_build_flags)
