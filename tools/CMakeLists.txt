# The command-line front end: a small library (so tests can drive it) and the `evenmesh` executable.
add_library(evenmesh_cli STATIC
  cli/app.cpp
  cli/convert_command.cpp
  cli/dual_command.cpp
  cli/dual_report.cpp
  cli/evaluate_command.cpp
  cli/figures_command.cpp
  cli/figures/all.cpp
  cli/figures/dual_lj.cpp
  cli/figures/histogram.cpp
  cli/figures/progression.cpp
  cli/figures/render.cpp
  cli/figures/support.cpp
  cli/info_command.cpp
  cli/interval.cpp
  cli/json_report.cpp
  cli/process_info.cpp
  cli/remesh_command.cpp
  cli/remesh_report.cpp
  cli/repair_command.cpp
  cli/repair_input.cpp
  cli/feature_input.cpp
  cli/scaling_command.cpp
  cli/subdivide_command.cpp
  cli/terminal.cpp
)
target_include_directories(evenmesh_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(evenmesh_cli PRIVATE EVENMESH_VERSION="${PROJECT_VERSION}")
target_link_libraries(evenmesh_cli
  PUBLIC evenmesh::engine CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE evenmesh_build_flags)

include(plot/sources.cmake)

add_executable(evenmesh evenmesh_main.cpp)
target_link_libraries(evenmesh PRIVATE evenmesh_cli evenmesh_build_flags)

option(EVENMESH_BUILD_PYTHON "Build the Python module (needs pybind11-dev and python3-dev)" ON)
if(EVENMESH_BUILD_PYTHON)
  add_subdirectory(python)
endif()

add_subdirectory(mpi)
