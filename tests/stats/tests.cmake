# Tests of engine/stats (included from tests/CMakeLists.txt; paths relative to tests/).
evenmesh_add_test(stats_quality_test stats/quality_test.cpp)
evenmesh_add_test(stats_distance_test stats/distance_test.cpp)
evenmesh_add_test(stats_curve_distance_test stats/curve_distance_test.cpp)
evenmesh_add_test(stats_mesh_info_test stats/mesh_info_test.cpp)
