# The engine's layer rule, run at build time by the evenmesh_layers target (engine/CMakeLists.txt):
# every file of engine/<module> may include only "engine/<m>/..." headers of the modules LAYERS allows it
# (itself and the modules below it). Fails naming each file and include that breaks the rule.
#   cmake -DLAYERS=build/engine/layers.cmake -DENGINE=engine -P cmake/check_layers.cmake
cmake_minimum_required(VERSION 3.25)
include(${LAYERS})
set(violations "")
foreach(module IN LISTS EVENMESH_MODULES)
  file(GLOB files ${ENGINE}/${module}/*.h ${ENGINE}/${module}/*.cpp)
  foreach(file IN LISTS files)
    file(STRINGS ${file} includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"engine/[a-z_]+/")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE ".*\"engine/([a-z_]+)/.*" "\\1" target "${line}")
      if(NOT target IN_LIST EVENMESH_ALLOWED_${module})
        file(RELATIVE_PATH shown ${ENGINE}/.. ${file})
        string(STRIP "${line}" line)
        string(APPEND violations "  ${shown}: ${line} (the ${module} module may include: ${EVENMESH_ALLOWED_${module}})\n")
      endif()
    endforeach()
  endforeach()
endforeach()
if(violations)
  message(FATAL_ERROR "engine layer rule broken: a module includes one that is not below it\n${violations}")
endif()
