# Sources of the apps module (dual mesh, Lennard-Jones); paths relative to engine/.
target_sources(evenmesh_engine PRIVATE
  apps/dual.cpp
  apps/lennard_jones.cpp
)
