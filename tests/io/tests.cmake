# Tests of the io module (included from tests/CMakeLists.txt; paths relative to tests/).
evenmesh_add_test(io_read_test io/io_read_test.cpp)
evenmesh_add_test(io_roundtrip_test io/io_roundtrip_test.cpp)
evenmesh_add_test(io_write_test io/io_write_test.cpp)
evenmesh_add_test(io_robustness_test io/io_robustness_test.cpp)
evenmesh_add_test(io_xyz_test io/xyz_test.cpp)
evenmesh_add_test(io_ply_ranges_test io/ply_ranges_test.cpp)
