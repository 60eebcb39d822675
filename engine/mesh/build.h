#pragma once
// From an indexed triangle soup to the halfedge mesh (analyze_soup(), build_mesh()), and back (to_soup()).
// Every function is re-entrant. Design: docs/architecture.md, "The mesh".

#include "engine/mesh/mesh.h"
#include "engine/mesh/soup.h"

#include <cstddef>
#include <string>
#include <vector>

namespace evenmesh {

/// A defect count plus the first few offending ids (soup face or vertex indices, as documented per field).
struct DefectCount {
  static constexpr std::size_t kMaxSamples = 5;
  std::size_t count = 0;
  std::vector<std::uint32_t> first;  ///< up to kMaxSamples ids, ascending

  void add(std::uint32_t id) {
    ++count;
    if (first.size() < kMaxSamples) first.push_back(id);
  }
};

/// What analyze_soup() found. Face ids are soup triangle indices; vertex ids are soup vertex indices.
struct SoupReport {
  std::size_t vertices = 0;           ///< vertices in the soup
  std::size_t faces = 0;              ///< triangles in the soup
  DefectCount unreferenced_vertices;  ///< vertex ids used by no triangle
  DefectCount repeated_index_faces;   ///< face ids with a repeated vertex index (cannot be represented)
  DefectCount duplicate_faces;        ///< face ids repeating an earlier face's vertex set (the later ones)
  DefectCount zero_area_faces;        ///< face ids with area <= 1e-12 * bbox_diagonal^2 (kept, reported)
  DefectCount non_manifold_edges;     ///< edges with more than two faces; ids: first face on the edge
  DefectCount inconsistent_edges;     ///< edges whose two faces traverse it in the same direction; ids: a face
  DefectCount non_manifold_vertices;  ///< vertices whose faces do not form one fan; ids: vertex
  std::size_t edges = 0;              ///< undirected edges (of the faces without a repeated index)
  std::size_t boundary_edges = 0;     ///< edges with exactly one face
  std::size_t boundary_loops = 0;     ///< connected components of the boundary-edge graph
  std::size_t components = 0;         ///< connected components of faces (sharing an edge or a vertex)
  double bbox_diagonal = 0;           ///< of the referenced vertices

  /// True when the soup (after dropping repeated-index and duplicate faces) is an oriented 2-manifold.
  [[nodiscard]] bool is_oriented_manifold() const {
    return non_manifold_edges.count == 0 && inconsistent_edges.count == 0 && non_manifold_vertices.count == 0;
  }
};

/// Inspects a soup without building anything and counts every defect that matters to a halfedge mesh.
/// O(V + F) time and memory (counting sort, no hashing).
SoupReport analyze_soup(SoupView soup);

struct BuildOptions {
  bool drop_repeated_index_faces = true;  ///< else: refuse such a soup
  bool drop_duplicate_faces = true;       ///< else: refuse such a soup (duplicates make edges non-manifold)
  bool reorient = true;                   ///< flip faces to make the orientation consistent per component
};

/// What build_mesh() did to the soup besides copying it.
struct BuildReport {
  SoupReport soup;  ///< the analysis of the input, before repairs
  std::size_t dropped_repeated_index_faces = 0;
  std::size_t dropped_duplicate_faces = 0;
  std::size_t dropped_unreferenced_vertices = 0;
  std::size_t reoriented_faces = 0;
};

struct BuildResult {
  Mesh mesh;
  BuildReport report;
  std::vector<std::uint32_t> vertex_map;  ///< soup vertex -> mesh vertex (kInvalidIndex if dropped)
};

/// Builds the halfedge mesh when the soup describes an oriented 2-manifold (possibly with boundary), after
/// the repairs `options` allows (dropping faces with a repeated index and duplicated faces, dropping
/// unreferenced vertices, re-orienting faces consistently). Otherwise throws TopologyError (an InputError):
/// the message starts with `what` (for example the file name) and names each defect with its count and the
/// first offending ids. O(V + F) time and memory (counting sort, no hashing).
BuildResult build_mesh(SoupView soup, const BuildOptions& options = {}, const std::string& what = "mesh");

/// The halfedge twins of a soup that builds as an oriented 2-manifold without repairs (as the soup of a
/// MeshSnapshot does): twins[3f + i] is the halfedge 3g + j traversing edge (t_f[i], t_f[i+1]) the other
/// way, kInvalidIndex on a boundary; the same as Mesh::opposites() of the mesh it builds, without building
/// it (12 bytes per face, plus about as much while it runs). Parallel; the same for any thread count.
std::vector<std::uint32_t> soup_twins(SoupView soup);

/// The live vertices and faces of a mesh as a compact soup (deleted elements skipped, order kept).
TriangleSoup to_soup(const Mesh& mesh);

/// A one-line human-readable summary of the defects in a report ("" when there are none).
std::string describe_defects(const SoupReport& report);

}  // namespace evenmesh
