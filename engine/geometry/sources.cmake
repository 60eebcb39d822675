# Sources of the geometry module (included from engine/CMakeLists.txt; paths relative to engine/).
target_sources(evenmesh_engine PRIVATE
  geometry/bvh.cpp
  geometry/brute_force.cpp
  geometry/self_intersection.cpp
)
