# Tests of engine/ops (included from tests/CMakeLists.txt; paths relative to tests/).
evenmesh_add_test(ops_split_test ops/split_test.cpp)
evenmesh_add_test(ops_collapse_test ops/collapse_test.cpp)
evenmesh_add_test(ops_flip_test ops/flip_test.cpp)
evenmesh_add_test(ops_random_test ops/random_ops_test.cpp)
