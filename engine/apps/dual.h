#pragma once
// The dual polygon mesh of a triangle mesh (docs/method.md §5; paper §4.1): the hexagonal "carbon" mesh of a
// regular triangulation.
//
// Construction:
//   * one dual vertex per live primal face, at its centroid ([A19], default) or its circumcenter. The
//     circumcenter of a degenerate triangle (|(b-a)x(c-a)|^2 <= 1e-20 |b-a|^2 |c-a|^2, i.e. an angle below
//     about 1e-10 rad, or a zero-length side) is not defined: the centroid is used for that face instead.
//     The circumcenter of an obtuse triangle lies outside it (so dual faces can fold); that is the option's
//     nature, not an error.
//   * one dual face per interior primal vertex, formed by the dual vertices of its faces in counter-clockwise
//     rotational order (starting at the face of Mesh::halfedge(v)), so a dual face is oriented like the
//     primal surface: its normal points the way the primal vertex normal does;
//   * one dual edge ("bond") per interior primal edge, joining the dual vertices of its two faces.
// Boundary vertices (DualBoundary):
//   * kOmit: no dual face. The dual vertices of their faces and the bonds across their interior edges are
//     still produced.
//   * kCloseWithMidpoints: a closed face  v, mid(v, a), c(f_0), ..., c(f_{k-1}), mid(b, v)  where v -> a is the
//     outgoing and b -> v the incoming boundary edge and f_0..f_{k-1} the faces in rotational order. Extra dual
//     vertices are appended after the face vertices: first one per boundary edge (its midpoint), then one
//     per boundary vertex (the vertex itself). Each boundary edge adds three bonds (mid - c(f),
//     v - mid, mid - a), so the bonds are exactly the edges of the output polygon mesh.
//
// Output numbering (deleted primal elements are skipped, ids compacted, relative order kept):
//   dual vertex i < #live faces  <->  the i-th live primal face in id order;
//   dual face j                  <->  the j-th primal vertex in id order that gets a face; primal_vertex[j] is
//                                     its id in `mesh` (the raw slot index: VertexId(primal_vertex[j])).
// For a closed mesh V_dual - E_dual + F_dual = F - E + V (the primal's Euler characteristic), and the size
// of dual face j is the valence of primal vertex primal_vertex[j].
//
// Preconditions: `mesh` is a valid triangle mesh (engine/mesh/validate.h); isolated vertices are skipped.
// Complexity: O(V + F) time and memory; parallel (count, scan, fill), and the result is identical for any
// thread count (bond statistics use deterministic reductions).
// Thread safety: re-entrant; `mesh` is only read.
// Errors: InputError if the output would need more than 2^32 - 1 indices.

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
  std::size_t bonds = 0;                     ///< dual edges (see the header comment for the boundary policies)
  double bond_mean = 0, bond_std = 0;        ///< bond lengths: mean and population standard deviation
  double bond_min = 0, bond_max = 0;         ///< (all 0 when there is no bond)
};

struct DualMesh {
  PolygonSoup soup;  ///< dual vertices (positions) and faces
  DualStats stats;
  std::vector<std::uint32_t> primal_vertex;  ///< per dual face: the primal vertex id it comes from
};

/// Builds the dual polygon mesh of `mesh` (see the header comment for the exact construction).
DualMesh make_dual(const Mesh& mesh, const DualOptions& options = {});

/// The dual vertex position of one triangle under `placement` (the centroid, or the circumcenter with the
/// centroid fallback for degenerate triangles described above). Pure; exposed for tests and tools.
Vec3 dual_vertex_position(const Vec3& a, const Vec3& b, const Vec3& c, DualPlacement placement);

}  // namespace evenmesh
