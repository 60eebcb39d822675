# Sources of the schedule module (included from engine/CMakeLists.txt; paths relative to engine/).
target_sources(evenmesh_engine PRIVATE
  schedule/coloring.cpp
)
