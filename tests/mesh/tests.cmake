# Tests of engine/mesh (included from tests/CMakeLists.txt; paths relative to tests/).
evenmesh_add_test(mesh_build_test mesh/build_test.cpp)
evenmesh_add_test(mesh_topology_test mesh/topology_test.cpp)
evenmesh_add_test(mesh_repair_test mesh/repair_test.cpp)
evenmesh_add_test(mesh_snapshot_test mesh/snapshot_test.cpp)
evenmesh_add_test(mesh_subdivide_test mesh/subdivide_test.cpp)
evenmesh_add_test(mesh_reorder_test mesh/reorder_test.cpp)
