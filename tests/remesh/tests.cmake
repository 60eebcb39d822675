# Tests of the remesh module (included from tests/CMakeLists.txt; paths relative to tests/).
evenmesh_add_test(remesh_placement_test remesh/placement_test.cpp)
evenmesh_add_test(remesh_stellar_test remesh/stellar_test.cpp)
evenmesh_add_test(remesh_valence_test remesh/valence_test.cpp)
evenmesh_add_test(smooth_tangential_test smooth/tangential_test.cpp)
evenmesh_add_test(remesh_postprocess_test remesh/postprocess_test.cpp)
evenmesh_add_test(schedule_coloring_test schedule/coloring_test.cpp)
evenmesh_add_test(remesh_pipeline_test remesh/remesh_test.cpp)
evenmesh_add_test(stats_mesh_info_test stats/mesh_info_test.cpp)
