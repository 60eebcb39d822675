# The schedule module: conflict colouring for deterministic parallel operations.
# Included from engine/CMakeLists.txt; paths relative to engine/.
evenmesh_module(schedule
  DEPENDS core
  SOURCES
    schedule/coloring.cpp
    schedule/cells.cpp
)
