# Tests of engine/schedule (included from tests/CMakeLists.txt; paths relative to tests/).
evenmesh_add_test(schedule_coloring_test schedule/coloring_test.cpp)
evenmesh_add_test(schedule_cells_test schedule/cells_test.cpp)
