# The mesh module: the corner-table mesh, its building, repair, validation and topology.
# Included from engine/CMakeLists.txt; paths relative to engine/.
evenmesh_module(mesh
  DEPENDS core
  SOURCES
    mesh/mesh.cpp
    mesh/snapshot.cpp
    mesh/build.cpp
    mesh/validate.cpp
    mesh/topology.cpp
    mesh/reorder.cpp
    mesh/adjacency.cpp
    mesh/subdivide.cpp
    mesh/repair.cpp
)
