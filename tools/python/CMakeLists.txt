# The `evenmesh` Python module (pybind11), built when Debian's pybind11-dev and python3-dev are found.
# tools/setup.sh installs it into Debian python3's site folder; tests/python runs pytest against the build.
if(EVENMESH_SANITIZE)
  message(STATUS "evenmesh: sanitizer build, the Python module is not built (python3 does not load the ASan runtime)")
  return()
endif()
# Debian's own python3 (with numpy from apt) rather than whichever python3 comes first on PATH.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "evenmesh: no pybind11-dev or python3-dev, the Python module is not built")
  return()
endif()

# The module is a shared object, so the static libraries it links are compiled position-independent;
# -fno-semantic-interposition keeps calls between their own functions direct, as in the executable.
set_target_properties(${EVENMESH_MODULE_TARGETS} evenmesh_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(library ${EVENMESH_MODULE_TARGETS} evenmesh_cli)
  target_compile_options(${library} PRIVATE -fno-semantic-interposition)
endforeach()
pybind11_add_module(evenmesh_python NO_EXTRAS module.cpp)
set_target_properties(evenmesh_python PROPERTIES OUTPUT_NAME evenmesh)
target_compile_definitions(evenmesh_python PRIVATE EVENMESH_VERSION="${PROJECT_VERSION}")
target_link_libraries(evenmesh_python PRIVATE evenmesh_cli evenmesh_build_flags)
# The stub beside the module, for help() in editors and type checkers.
add_custom_command(TARGET evenmesh_python POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/evenmesh.pyi
                           $<TARGET_FILE_DIR:evenmesh_python>/evenmesh.pyi)

# Where Debian's python3 looks for modules installed outside apt (/usr/local/lib/python3.X/dist-packages).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib', 'posix_local') if 'posix_local' in sysconfig.get_scheme_names() else sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE python_site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(EVENMESH_PYTHON_SITE "${python_site}" CACHE PATH "Folder `cmake --install --component python` puts the module in")
install(TARGETS evenmesh_python LIBRARY DESTINATION ${EVENMESH_PYTHON_SITE} COMPONENT python EXCLUDE_FROM_ALL)
install(FILES evenmesh.pyi DESTINATION ${EVENMESH_PYTHON_SITE} COMPONENT python EXCLUDE_FROM_ALL)
set(EVENMESH_PYTHON ${Python3_EXECUTABLE} CACHE INTERNAL "The python3 the module is built for")
