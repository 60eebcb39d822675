# The apps module: the applications: the dual mesh and Lennard-Jones.
# Included from engine/CMakeLists.txt; paths relative to engine/.
evenmesh_module(apps
  DEPENDS mesh
  SOURCES
    apps/dual.cpp
    apps/lennard_jones.cpp
)
