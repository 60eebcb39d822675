# The Python module's tests (pytest), included from tests/CMakeLists.txt when the module is built. They
# import the module from the build folder, not from an installed copy.
if(TARGET evenmesh_python)
  add_test(NAME python_module
           COMMAND ${EVENMESH_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_LIST_DIR})
  set_tests_properties(python_module PROPERTIES
                       ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:evenmesh_python>;EVENMESH_CLI=$<TARGET_FILE:evenmesh>"
                       TIMEOUT 600)
endif()
