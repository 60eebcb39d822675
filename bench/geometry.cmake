# Benchmarks of the geometry module (included from bench/CMakeLists.txt).
add_executable(bvh_bench bvh_bench.cpp)
target_link_libraries(bvh_bench PRIVATE evenmesh::engine benchmark::benchmark evenmesh_build_flags)
