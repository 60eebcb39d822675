# Tests of engine/smooth (included from tests/CMakeLists.txt; paths relative to tests/).
evenmesh_add_test(smooth_tangential_test smooth/tangential_test.cpp)
evenmesh_add_test(smooth_linear_test smooth/linear_test.cpp)
