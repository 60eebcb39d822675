find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Shared helpers for tests: generated meshes and the path of the bundled data.
add_library(evenmesh_test_support STATIC support/shapes.cpp)
target_link_libraries(evenmesh_test_support PUBLIC evenmesh::engine GTest::gtest PRIVATE evenmesh_build_flags)
target_compile_definitions(evenmesh_test_support PUBLIC
  EVENMESH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# evenmesh_add_test(<name> [TIMEOUT <seconds>] [LABEL <label>] <source>...): one GoogleTest binary
# registered with CTest, each of its tests stopped after 300 s unless TIMEOUT gives another limit. (On CI's
# shared 2-core machines a test has run 10 to 40 times as long as on a quiet one.) LABEL model puts its tests
# in the whole-model tier, which tools/test.sh runs only with --models.
function(evenmesh_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "TIMEOUT;LABEL" "")
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT 300)
  endif()
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE evenmesh_test_support GTest::gtest_main evenmesh_build_flags)
  set(properties TIMEOUT ${arg_TIMEOUT})
  if(arg_LABEL)
    list(APPEND properties LABELS ${arg_LABEL})
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES ${properties})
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
include(mpi/tests.cmake)
