# The evenmesh engine library. Sources are listed explicitly, one module per block.
add_library(evenmesh_engine STATIC)
add_library(evenmesh::engine ALIAS evenmesh_engine)

target_sources(evenmesh_engine PRIVATE
  core/error.cpp
  mesh/mesh.cpp
  mesh/build.cpp
  mesh/validate.cpp
  mesh/topology.cpp
  ops/split.cpp
  ops/collapse.cpp
  ops/flip.cpp
)
include(io/sources.cmake)

target_include_directories(evenmesh_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evenmesh_engine
  PUBLIC Eigen3::Eigen TBB::tbb
  PRIVATE embree FastFloat::fast_float evenmesh_build_flags)
