# Tests of the apps module (included from tests/CMakeLists.txt; paths relative to tests/).
