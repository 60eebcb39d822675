# Sources of the remesh module (included from engine/CMakeLists.txt; paths relative to engine/).
target_sources(evenmesh_engine PRIVATE
  remesh/placement.cpp
  remesh/stellar.cpp
  remesh/valence.cpp
  remesh/projection.cpp
  remesh/remesh.cpp
  remesh/postprocess.cpp
  remesh/enforce.cpp
  remesh/untangle.cpp
  remesh/corners.cpp
  remesh/thin_parts.cpp
  remesh/features.cpp
  remesh/fold_guard.cpp
  remesh/fit.cpp
)
