# The engine's layer rule (cmake/check_layers.cmake, run by every build): it passes on the engine as it is,
# and fails, naming the file and the include, on a module that includes one above it.
set(EVENMESH_LAYER_FIXTURE ${CMAKE_CURRENT_BINARY_DIR}/layers_fixture)
add_test(NAME layers_the_engine_keeps_the_rule
         COMMAND ${CMAKE_COMMAND} -DLAYERS=${EVENMESH_LAYERS_FILE} -DENGINE=${PROJECT_SOURCE_DIR}/engine
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
# A copy of the engine's geometry module with one upward include added.
add_test(NAME layers_an_upward_include_fails
         COMMAND sh -c "set -e; rm -rf \"$0\"; mkdir -p \"$0/geometry\"; cp \"$1\"/geometry/*.h \"$0/geometry/\"; \
printf '#include \"engine/remesh/options.h\"\\n' >> \"$0/geometry/bvh.h\"; \
if \"$2\" -DLAYERS=\"$3\" -DENGINE=\"$0\" -P \"$4\" > \"$0/log\" 2>&1; then echo 'the check passed'; exit 1; fi; \
cat \"$0/log\"; grep -q 'geometry/bvh.h: #include \"engine/remesh/options.h\"' \"$0/log\""
                 ${EVENMESH_LAYER_FIXTURE} ${PROJECT_SOURCE_DIR}/engine ${CMAKE_COMMAND} ${EVENMESH_LAYERS_FILE}
                 ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
