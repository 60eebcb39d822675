# Tests of the io module (included from tests/CMakeLists.txt; paths relative to tests/).
