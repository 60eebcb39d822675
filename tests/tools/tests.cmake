# Tests of the command-line tool (included from tests/CMakeLists.txt).
