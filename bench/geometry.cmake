# Benchmarks of the geometry module (included from bench/CMakeLists.txt).
add_executable(bvh_bench bvh_bench.cpp)
target_link_libraries(bvh_bench PRIVATE evenmesh::engine benchmark::benchmark evenmesh_build_flags)
# Counting self-intersections and SelfIntersectionIndex queries, on the benchmark inputs (bench/support).
add_executable(self_intersection_bench self_intersection_bench.cpp)
target_link_libraries(self_intersection_bench PRIVATE evenmesh_bench_support benchmark::benchmark evenmesh_build_flags)
