find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Shared helpers for tests: generated meshes and the path of the bundled data.
add_library(evenmesh_test_support STATIC support/shapes.cpp)
target_link_libraries(evenmesh_test_support PUBLIC evenmesh::engine GTest::gtest PRIVATE evenmesh_build_flags)
target_compile_definitions(evenmesh_test_support PUBLIC
  EVENMESH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# evenmesh_add_test(<name> <source>...): one GoogleTest binary registered with CTest.
function(evenmesh_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE evenmesh_test_support GTest::gtest_main evenmesh_build_flags)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)
endfunction()

include(io/tests.cmake)
include(geometry/tests.cmake)
include(remesh/tests.cmake)
include(apps/tests.cmake)
include(tools/tests.cmake)
include(tools/cli.cmake)
include(stats/tests.cmake)
include(package/tests.cmake)
include(python/tests.cmake)
include(layers/tests.cmake)

include(mesh/tests.cmake)
include(ops/tests.cmake)
include(schedule/tests.cmake)
include(smooth/tests.cmake)
