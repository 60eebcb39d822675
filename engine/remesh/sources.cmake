# The remesh module: the interval remesher.
# Included from engine/CMakeLists.txt; paths relative to engine/.
evenmesh_module(remesh
  DEPENDS ops schedule smooth stats
  SOURCES
    remesh/placement.cpp
    remesh/stellar.cpp
    remesh/valence.cpp
    remesh/projection.cpp
    remesh/remesh.cpp
    remesh/postprocess.cpp
    remesh/enforce.cpp
    remesh/untangle.cpp
    remesh/local_intersections.cpp
    remesh/corners.cpp
    remesh/thin_parts.cpp
    remesh/features.cpp
    remesh/fold_guard.cpp
    remesh/fit.cpp
    remesh/edge_scope.cpp
)
