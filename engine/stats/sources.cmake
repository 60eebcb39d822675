# The stats module: edge lengths, quality, distances, mesh descriptions.
# Included from engine/CMakeLists.txt; paths relative to engine/.
evenmesh_module(stats
  DEPENDS geometry
  SOURCES
    stats/edge_stats.cpp
    stats/quality.cpp
    stats/distance.cpp
    stats/curve_distance.cpp
    stats/mesh_info.cpp
)
