# The evenmesh engine library. Sources are listed explicitly, one module per block.
add_library(evenmesh_engine STATIC)
add_library(evenmesh::engine ALIAS evenmesh_engine)

target_sources(evenmesh_engine PRIVATE
  core/error.cpp
  core/progress.cpp
  core/huge_pages.cpp
  core/process_memory.cpp
  mesh/mesh.cpp
  mesh/snapshot.cpp
  mesh/build.cpp
  mesh/validate.cpp
  mesh/topology.cpp
  mesh/reorder.cpp
  mesh/adjacency.cpp
  mesh/subdivide.cpp
  mesh/repair.cpp
  ops/split.cpp
  ops/collapse.cpp
  ops/flip.cpp
  geometry/normals.cpp
  stats/edge_stats.cpp
  stats/quality.cpp
  stats/distance.cpp
  stats/curve_distance.cpp
  stats/mesh_info.cpp
  smooth/tangential.cpp
)
include(remesh/sources.cmake)
include(schedule/sources.cmake)
include(apps/sources.cmake)
include(smooth/sources.cmake)
include(io/sources.cmake)
include(geometry/sources.cmake)

# Installed headers live under include/evenmesh (cmake/install.cmake), included as "engine/...".
target_include_directories(evenmesh_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/evenmesh>)
target_link_libraries(evenmesh_engine
  PUBLIC Eigen3::Eigen TBB::tbb
  PRIVATE embree FastFloat::fast_float $<BUILD_INTERFACE:evenmesh_build_flags>)
set_target_properties(evenmesh_engine PROPERTIES EXPORT_NAME engine)
