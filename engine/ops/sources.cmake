# The ops module: the stellar operations: split, collapse, flip.
# Included from engine/CMakeLists.txt; paths relative to engine/.
evenmesh_module(ops
  DEPENDS geometry
  SOURCES
    ops/split.cpp
    ops/collapse.cpp
    ops/flip.cpp
)
