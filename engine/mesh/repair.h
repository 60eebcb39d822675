#pragma once
// Repairing a triangle soup so that it builds as an oriented 2-manifold (build_mesh() then succeeds), without
// moving any vertex. Every function is re-entrant.
// Design: docs/method.md, "Repair of non-manifold inputs".

#include "engine/mesh/build.h"
#include "engine/mesh/mesh.h"
#include "engine/mesh/soup.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace evenmesh {

struct RepairOptions {
  /// Vertices closer than this fraction of the bounding-box diagonal merge into one (chains of such pairs
  /// merge into the lowest index, at its position). 0 merges identical positions only; negative: no welding.
  double weld_tolerance = 0;
  /// Components (faces connected across the repaired edges) with fewer faces than this are dropped.
  std::size_t min_component_faces = 0;
  /// With interval_emin > 0: the interval [emin, emax] (absolute) the repaired mesh will be remeshed to.
  /// Components too small for it (too_small_for_interval()) are dropped.
  double interval_emin = 0, interval_emax = 0;
};

/// Whether a component of this area and boundary length is too small for edges of [emin, emax]. Open: its
/// boundary is shorter than 3·emin (a loop needs three edges), or its mean width 2·area / boundary length is
/// below sqrt(emin² − (emax/2)²), the narrowest strip whose two sides a zigzag of such edges can join (0 when
/// emax >= 2·emin). Closed: its area is below that of the regular tetrahedron of edge emin, sqrt(3)·emin².
/// docs/method.md ("Repair") gives the reasons.
bool too_small_for_interval(double area, double boundary_length, double emin, double emax);

/// The components of a built mesh (faces joined across interior edges) that too_small_for_interval() finds
/// too small for [emin, emax]: what repair_soup() with that interval would drop from the soup the mesh was
/// built from. A caller that repaired without the interval repairs again only when this is not 0.
std::size_t count_components_too_small(const Mesh& mesh, double emin, double emax);

/// What repair_soup() did. Face ids are input triangle indices, vertex ids input vertex indices.
struct RepairReport {
  std::size_t welded_vertices = 0;      ///< input vertices merged into another (lower-index) vertex
  DefectCount repeated_index_faces;     ///< faces dropped for a repeated vertex (after welding)
  DefectCount duplicate_faces;          ///< faces dropped for repeating an earlier face's vertex set
  DefectCount cut_edges;                ///< edges of more than two faces cut into sheets; ids: a face on it
  std::size_t detached_face_sides = 0;  ///< faces left unglued along a cut edge (each side a new boundary)
  DefectCount orientation_cuts;         ///< two-face edges cut so that a component can be oriented; ids: a face
  DefectCount split_vertices;           ///< vertices given more than one copy
  std::size_t added_vertices = 0;       ///< the copies those splits made
  std::size_t flipped_faces = 0;        ///< faces reversed to orient their component consistently
  std::size_t dropped_components = 0;   ///< components below RepairOptions::min_component_faces
  std::size_t dropped_component_faces = 0;
  DefectCount narrow_components;  ///< components too small for RepairOptions' interval; ids: lowest face
  std::size_t narrow_component_faces = 0;
  std::size_t dropped_unreferenced_vertices = 0;
  DefectCount dropped_faces;    ///< faces left out because no manifold sheet could keep them (rare)
  DefectCount zero_area_faces;  ///< zero-area faces still in the output (kept: removing one opens a hole)

  /// True when the output differs from the input by more than dropped unreferenced vertices.
  [[nodiscard]] bool changed_faces() const {
    return welded_vertices || repeated_index_faces.count || duplicate_faces.count || cut_edges.count ||
           orientation_cuts.count || split_vertices.count || flipped_faces || dropped_component_faces ||
           narrow_component_faces || dropped_faces.count;
  }
};

struct RepairResult {
  TriangleSoup soup;
  RepairReport report;
  /// Output vertex -> the input vertex it copies (a welded cluster's lowest index).
  std::vector<std::uint32_t> vertex_origin;
  /// Input vertex -> the input vertex it was welded into (itself when it was not welded).
  std::vector<std::uint32_t> weld_target;
};

/// Repairs `soup` (indices must be in range, as readers guarantee): welds coincident vertices, drops faces
/// with a repeated vertex and duplicated faces, cuts non-manifold edges into manifold sheets, splits
/// non-manifold vertices, orients every component and, if asked, drops small components and those too small
/// for the interval. It never moves a vertex: the repaired surface is the input's, with copies of vertices
/// where sheets meet and boundaries where they were cut (docs/method.md, "Repair"). The report gives the
/// first ids of each kind. Throws InputError when nothing usable is left. The result builds with
/// build_mesh() without error. Deterministic; O((V + F) log(V + F)) time, plus O(k³) at an edge of k > 2
/// faces (at most O(k²) from k = 65 on), and O(V + F) memory.
RepairResult repair_soup(const TriangleSoup& soup, const RepairOptions& options = {});

/// Input vertex -> its copies in the repaired soup, ascending (empty when it lies on no kept face).
std::vector<std::uint32_t> repaired_copies(const RepairResult& repair, std::uint32_t input_vertex);

/// Edges given as input vertex pairs (user-given features), as edges of the repaired soup: every repaired
/// edge between copies of the two vertices. An input edge with no repaired edge (it was not an edge, or
/// its ends were welded) maps to its ends' first copies, so that a caller checking it names it; an input
/// vertex on no kept face maps to kInvalidIndex.
std::vector<std::array<std::uint32_t, 2>> map_edges_through_repair(
    const RepairResult& repair, std::span<const std::array<std::uint32_t, 2>> input_edges);

}  // namespace evenmesh
