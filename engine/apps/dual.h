#pragma once
// The dual polygon mesh of a triangle mesh (docs/method.md §5; paper §4.1): the hexagonal "carbon" mesh of a
// regular triangulation.
// Design: docs/dual.md, "Construction".

#include "engine/mesh/mesh.h"
#include "engine/mesh/soup.h"

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

namespace evenmesh {

/// [A19] Where the dual vertex of a triangle sits.
enum class DualPlacement {
  kCentroid,      ///< (a + b + c) / 3 (default)
  kCircumcenter,  ///< the centre of the circumscribed circle, in the triangle's plane (centroid if degenerate)
};

/// What boundary vertices contribute: nothing, or a polygon closed with edge midpoints (docs/dual.md).
enum class DualBoundary {
  kOmit,                ///< no dual face (default)
  kCloseWithMidpoints,  ///< a face closed by the two boundary edges' midpoints and the vertex itself
};

struct DualOptions {
  DualPlacement placement = DualPlacement::kCentroid;
  DualBoundary boundary = DualBoundary::kOmit;
};

struct DualStats {
  std::map<int, std::size_t> faces_by_size;  ///< polygon size -> number of dual faces (5: pentagons, 6: hexagons, ...)
  std::size_t faces = 0;                     ///< dual faces
  std::size_t bonds = 0;                     ///< dual edges (see make_dual() for the boundary policies)
  double bond_mean = 0, bond_std = 0;        ///< bond lengths: mean and population standard deviation
  double bond_min = 0, bond_max = 0;         ///< (all 0 when there is no bond)
};

struct DualMesh {
  PolygonSoup soup;  ///< dual vertices (positions) and faces
  DualStats stats;
  std::vector<std::uint32_t> primal_vertex;  ///< per dual face: the primal vertex id it comes from
};

/// Builds the dual polygon mesh of `mesh`: one dual vertex per live face, one dual face per interior vertex
/// (counter-clockwise, starting at the face of Mesh::halfedge(v), so oriented like the primal surface), one
/// bond per interior edge, and for boundary vertices what options.boundary says (docs/dual.md,
/// "Construction"). With kCloseWithMidpoints each boundary edge adds three bonds (mid - c(f), v - mid,
/// mid - a), so the bonds are exactly the edges of the output polygon mesh.
///
/// Numbering (deleted primal elements are skipped, ids compacted, relative order kept): dual vertex
/// i < #live faces is the i-th live primal face in id order; with kCloseWithMidpoints one vertex per boundary
/// edge (its midpoint) follows, then one per boundary vertex (the vertex itself). Dual face j is the j-th
/// primal vertex in id order that gets a face; primal_vertex[j] is its id in `mesh` (the raw slot index:
/// VertexId(primal_vertex[j])), and the size of the face is that vertex's valence.
///
/// Precondition: `mesh` is a valid triangle mesh (engine/mesh/validate.h); isolated vertices are skipped.
/// O(V + F) time and memory, parallel; the result is identical for any thread count (bond statistics use
/// deterministic reductions). Re-entrant; `mesh` is only read. Throws InputError if the output would need
/// more than 2^32 - 1 indices.
DualMesh make_dual(const Mesh& mesh, const DualOptions& options = {});

/// The dual vertex position of one triangle under `placement`: the centroid, or the circumcenter. The
/// circumcenter of a degenerate triangle (|(b-a)x(c-a)|^2 <= 1e-20 |b-a|^2 |c-a|^2, i.e. an angle below about
/// 1e-10 rad, or a zero-length side) is not defined, and the centroid is returned for it instead; that of an
/// obtuse triangle lies outside it (so dual faces can fold), which is the option's nature, not an error.
/// Pure; exposed for tests and tools.
Vec3 dual_vertex_position(const Vec3& a, const Vec3& b, const Vec3& c, DualPlacement placement);

}  // namespace evenmesh
