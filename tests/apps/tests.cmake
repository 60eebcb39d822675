# Tests of the apps module (included from tests/CMakeLists.txt; paths relative to tests/).
evenmesh_add_test(apps_dual_test apps/dual_test.cpp)
evenmesh_add_test(apps_lennard_jones_test apps/lennard_jones_test.cpp)
