# Tests of the geometry module (included from tests/CMakeLists.txt; paths relative to tests/).
evenmesh_add_test(geometry_bvh_test geometry/bvh_test.cpp)
evenmesh_add_test(geometry_triangle_test geometry/triangle_test.cpp)
evenmesh_add_test(geometry_self_intersection_test geometry/self_intersection_test.cpp)
evenmesh_add_test(geometry_near_points_test geometry/near_points_test.cpp)
