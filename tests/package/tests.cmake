# The installed CMake package, used as a consumer would use it (included from tests/CMakeLists.txt): the build
# is installed into a scratch prefix, tests/package/consumer is configured against that prefix alone, built
# and run on a bundled mesh (it checks the interval contract on its output).
set(EVENMESH_PACKAGE_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/package)
# A sanitizer build's static library needs the sanitizer runtime at the consumer's link too.
set(EVENMESH_PACKAGE_LINK_FLAGS "")
if(EVENMESH_SANITIZE)
  set(EVENMESH_PACKAGE_LINK_FLAGS "-fsanitize=${EVENMESH_SANITIZE}")
endif()
add_test(NAME package_find_and_link
         COMMAND sh -c "set -e; rm -rf \"$0\"; \
\"$1\" --install \"$2\" --prefix \"$0/prefix\" > /dev/null; \
\"$1\" -S \"$3\" -B \"$0/build\" -DCMAKE_PREFIX_PATH=\"$0/prefix\" -DCMAKE_BUILD_TYPE=Release \
-DCMAKE_EXE_LINKER_FLAGS=\"$5\" > /dev/null; \
\"$1\" --build \"$0/build\"; \
\"$0/build/consumer\" \"$4\" \"$0/out.ply\""
                 ${EVENMESH_PACKAGE_TEST_DIR} ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer ${PROJECT_SOURCE_DIR}/data/fertility.off
                 "${EVENMESH_PACKAGE_LINK_FLAGS}")
set_tests_properties(package_find_and_link PROPERTIES TIMEOUT 600)
