# The evenmesh engine: one static library per module, each linking only the modules below it, in the
# layer order of docs/architecture.md:
#   core -> mesh -> {geometry, io, schedule} -> ops -> {smooth, stats} -> remesh;  apps on mesh.
# evenmesh::engine is the umbrella that links them all. An include of a module that is not below the
# includer (its DEPENDS, transitively) fails the build: the evenmesh_layers target checks every engine
# source before the libraries compile (cmake/check_layers.cmake).
add_library(evenmesh_engine INTERFACE)
add_library(evenmesh::engine ALIAS evenmesh_engine)
set_target_properties(evenmesh_engine PROPERTIES EXPORT_NAME engine)
set_property(GLOBAL PROPERTY EVENMESH_MODULES "")

# evenmesh_module(<name> [DEPENDS <modules below it>...] SOURCES <files relative to engine/>...)
function(evenmesh_module name)
  cmake_parse_arguments(PARSE_ARGV 1 M "" "" "DEPENDS;SOURCES")
  add_library(evenmesh_${name} STATIC ${M_SOURCES})
  add_library(evenmesh::${name} ALIAS evenmesh_${name})
  # Installed headers live under include/evenmesh (cmake/install.cmake), included as "engine/...".
  target_include_directories(evenmesh_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/evenmesh>)
  foreach(dep IN LISTS M_DEPENDS)
    target_link_libraries(evenmesh_${name} PUBLIC evenmesh_${dep})
  endforeach()
  target_link_libraries(evenmesh_${name} PRIVATE $<BUILD_INTERFACE:evenmesh_build_flags>)
  set_target_properties(evenmesh_${name} PROPERTIES EXPORT_NAME ${name})
  add_dependencies(evenmesh_${name} evenmesh_layers)
  target_link_libraries(evenmesh_engine INTERFACE evenmesh_${name})
  set_property(GLOBAL APPEND PROPERTY EVENMESH_MODULES ${name})
  set_property(GLOBAL PROPERTY EVENMESH_MODULE_DEPENDS_${name} "${M_DEPENDS}")
endfunction()

# Sources and headers of every module, for the layer check (re-globbed when files come or go).
file(GLOB_RECURSE evenmesh_engine_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(EVENMESH_LAYERS_FILE ${CMAKE_CURRENT_BINARY_DIR}/layers.cmake)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp
                   COMMAND ${CMAKE_COMMAND} -DLAYERS=${EVENMESH_LAYERS_FILE} -DENGINE=${CMAKE_CURRENT_SOURCE_DIR}
                           -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
                   COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp
                   DEPENDS ${evenmesh_engine_files} ${EVENMESH_LAYERS_FILE} ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
                   COMMENT "Checking that engine modules include only the modules below them")
add_custom_target(evenmesh_layers DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp)

include(core/sources.cmake)
include(mesh/sources.cmake)
include(geometry/sources.cmake)
include(io/sources.cmake)
include(schedule/sources.cmake)
include(ops/sources.cmake)
include(smooth/sources.cmake)
include(stats/sources.cmake)
include(remesh/sources.cmake)
include(apps/sources.cmake)

# What each module may include: itself and its DEPENDS, transitively.
get_property(evenmesh_modules GLOBAL PROPERTY EVENMESH_MODULES)
set(layers_text "# Written by engine/CMakeLists.txt: the modules each engine module may include.\n")
foreach(module IN LISTS evenmesh_modules)
  set(allowed ${module})
  set(queue ${module})
  while(queue)
    list(POP_FRONT queue current)
    get_property(deps GLOBAL PROPERTY EVENMESH_MODULE_DEPENDS_${current})
    foreach(dep IN LISTS deps)
      if(NOT dep IN_LIST allowed)
        list(APPEND allowed ${dep})
        list(APPEND queue ${dep})
      endif()
    endforeach()
  endwhile()
  string(APPEND layers_text "set(EVENMESH_ALLOWED_${module} \"${allowed}\")\n")
endforeach()
string(APPEND layers_text "set(EVENMESH_MODULES \"${evenmesh_modules}\")\n")
file(CONFIGURE OUTPUT ${EVENMESH_LAYERS_FILE} CONTENT "${layers_text}")
set(EVENMESH_MODULE_TARGETS "")
foreach(module IN LISTS evenmesh_modules)
  list(APPEND EVENMESH_MODULE_TARGETS evenmesh_${module})
endforeach()
set(EVENMESH_MODULE_TARGETS ${EVENMESH_MODULE_TARGETS} PARENT_SCOPE)
set(EVENMESH_LAYERS_FILE ${EVENMESH_LAYERS_FILE} PARENT_SCOPE)
