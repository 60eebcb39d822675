#pragma once
// Everything `evenmesh info` reports about a mesh file's contents, for clean and for broken meshes alike.

#include "engine/mesh/build.h"
#include "engine/mesh/soup.h"
#include "engine/mesh/topology.h"
#include "engine/stats/edge_stats.h"

#include <string>
#include <vector>

namespace evenmesh {

struct MeshInfo {
  SoupReport soup;           ///< counts and defects of the soup as read
  bool manifold = false;     ///< the soup builds as an oriented 2-manifold (after the default repairs)
  std::string build_error;   ///< why not, when it does not
  BuildReport build;         ///< repairs made when it does
  TopologySummary topology;  ///< of the built mesh (genus, loops, components); zero when not manifold
  /// Over the unique undirected edges of the usable faces (faces with a repeated index and duplicates left out).
  EdgeLengthStats edge_lengths;
  /// [v] = number of referenced vertices with v distinct neighbours.
  std::vector<std::size_t> valence_histogram;
};

/// Analyses a soup. Never throws for a malformed mesh (non-manifold input is described, not refused).
MeshInfo describe_mesh(const TriangleSoup& soup);

}  // namespace evenmesh
