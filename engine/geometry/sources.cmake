# The geometry module: normals, the BVH (Embree) and self-intersections.
# Included from engine/CMakeLists.txt; paths relative to engine/.
evenmesh_module(geometry
  DEPENDS mesh
  SOURCES
    geometry/normals.cpp
    geometry/bvh.cpp
    geometry/brute_force.cpp
    geometry/self_intersection.cpp
    geometry/near_points.cpp
)
target_link_libraries(evenmesh_geometry PRIVATE embree)
