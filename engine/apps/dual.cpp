// The dual polygon mesh: docs/method.md §5 and docs/dual.md, [A19] for the vertex placement; the
// paper's §4.1 (Applications) for its purpose.
#include "engine/apps/dual.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace evenmesh {
namespace {

/// Position of `id` in the ascending list `sorted` (which must contain it).
std::uint32_t rank_in(const std::vector<std::uint32_t>& sorted, std::uint32_t id) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), id);
  EVENMESH_ASSERT(it != sorted.end() && *it == id);
  return std::uint32_t(it - sorted.begin());
}

struct LengthSums {
  double sum = 0;
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
};

}  // namespace

Vec3 dual_vertex_position(const Vec3& a, const Vec3& b, const Vec3& c, DualPlacement placement) {
  const Vec3 centroid = (a + b + c) / 3.0;
  if (placement == DualPlacement::kCentroid) return centroid;
  // Circumcenter relative to a:  (|ac|^2 (n x ab) + |ab|^2 (ac x n)) / (2 |n|^2),  n = ab x ac.
  const Vec3 ab = b - a, ac = c - a;
  const Vec3 n = ab.cross(ac);
  const double n2 = n.squaredNorm();
  const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
  // |n|^2 = |ab|^2 |ac|^2 sin^2(angle at a): the relative test rejects slivers whatever the scale. The
  // division would otherwise amplify rounding without bound (or divide by zero).
  if (!(n2 > 1e-20 * ab2 * ac2) || !std::isfinite(n2)) return centroid;
  return a + (ac2 * n.cross(ab) + ab2 * ac.cross(n)) / (2.0 * n2);
}

DualMesh make_dual(const Mesh& mesh, const DualOptions& options) {
  const bool close = options.boundary == DualBoundary::kCloseWithMidpoints;
  DualMesh out;

  // ---- which primal elements become what (ascending id lists, so the numbering is stable) -----------------
  const std::vector<std::uint32_t> faces = parallel_filter(
      std::uint32_t(0), mesh.face_capacity(), [&](std::uint32_t f) { return !mesh.is_deleted(FaceId(f)); });
  const auto usable = [&](VertexId v) { return !mesh.is_deleted(v) && !mesh.is_isolated(v); };
  std::vector<std::uint32_t> verts = parallel_filter(std::uint32_t(0), mesh.vertex_capacity(), [&](std::uint32_t v) {
    const VertexId id(v);
    return usable(id) && (close || !mesh.is_boundary(id));
  });
  std::vector<std::uint32_t> boundary_halfedges, boundary_vertices;
  if (close) {
    boundary_halfedges = parallel_filter(std::uint32_t(0), mesh.halfedge_capacity(), [&](std::uint32_t h) {
      return !mesh.is_deleted(HalfedgeId(h)) && mesh.is_boundary(HalfedgeId(h));
    });
    boundary_vertices = parallel_filter(std::uint32_t(0), mesh.vertex_capacity(), [&](std::uint32_t v) {
      return usable(VertexId(v)) && mesh.is_boundary(VertexId(v));
    });
  }
  const std::size_t nf = faces.size(), nbe = boundary_halfedges.size(), nbv = boundary_vertices.size();
  const std::size_t num_dual_vertices = nf + nbe + nbv;
  if (num_dual_vertices >= kInvalidIndex)
    throw InputError("dual mesh: " + std::to_string(num_dual_vertices) +
                     " dual vertices exceed the 32-bit index range");

  std::vector<std::uint32_t> face_to_dual(mesh.face_capacity(), kInvalidIndex);
  parallel_for(std::size_t(0), nf, [&](std::size_t i) { face_to_dual[faces[i]] = std::uint32_t(i); });
  const auto midpoint_id = [&](HalfedgeId h) { return std::uint32_t(nf + rank_in(boundary_halfedges, h.idx())); };
  const auto vertex_id = [&](VertexId v) { return std::uint32_t(nf + nbe + rank_in(boundary_vertices, v.idx())); };

  // ---- dual vertices -----------------------------------------------------------------------------------------
  std::vector<Vec3>& positions = out.soup.positions;
  positions.resize(num_dual_vertices);
  parallel_for(std::size_t(0), nf, [&](std::size_t i) {
    const FaceId f(faces[i]);
    positions[i] = dual_vertex_position(mesh.position(mesh.face_vertex(f, 0)), mesh.position(mesh.face_vertex(f, 1)),
                                        mesh.position(mesh.face_vertex(f, 2)), options.placement);
  });
  parallel_for(std::size_t(0), nbe, [&](std::size_t i) {
    const HalfedgeId h(boundary_halfedges[i]);
    positions[nf + i] = 0.5 * (mesh.position(mesh.from_vertex(h)) + mesh.position(mesh.to_vertex(h)));
  });
  parallel_for(std::size_t(0), nbv,
               [&](std::size_t i) { positions[nf + nbe + i] = mesh.position(VertexId(boundary_vertices[i])); });

  // ---- dual faces: count, scan, fill ---------------------------------------------------------------------------
  std::vector<std::size_t> counts(verts.size());
  parallel_for(std::size_t(0), verts.size(), [&](std::size_t i) {
    const VertexId v(verts[i]);
    std::size_t k = 0;
    mesh.for_each_face(v, [&](FaceId) { ++k; });
    counts[i] = mesh.is_boundary(v) ? k + 3 : k;  // boundary (close): the vertex and two midpoints as well
  });
  std::vector<std::size_t> offsets;
  const std::size_t num_indices = exclusive_scan(counts, offsets);
  if (num_indices >= kInvalidIndex)
    throw InputError("dual mesh: " + std::to_string(num_indices) + " face indices exceed the 32-bit index range");
  std::vector<std::uint32_t>& indices = out.soup.indices;
  indices.resize(num_indices);
  out.soup.offsets.resize(verts.size() + 1);
  parallel_for(std::size_t(0), offsets.size(), [&](std::size_t i) { out.soup.offsets[i] = std::uint32_t(offsets[i]); });
  parallel_for(std::size_t(0), verts.size(), [&](std::size_t i) {
    const VertexId v(verts[i]);
    std::size_t k = offsets[i];
    if (!mesh.is_boundary(v)) {
      mesh.for_each_face(v, [&](FaceId f) { indices[k++] = face_to_dual[f.idx()]; });
      return;
    }
    // Rotating counter-clockwise from the outgoing boundary halfedge v -> a (Mesh keeps it as halfedge(v))
    // sweeps the faces up to the one holding the incoming boundary halfedge b -> v. Starting the polygon at
    // v and then mid(v, a) keeps it counter-clockwise, like the interior faces.
    const HalfedgeId out_boundary = mesh.halfedge(v);
    HalfedgeId last = out_boundary;
    indices[k++] = vertex_id(v);
    indices[k++] = midpoint_id(out_boundary);
    mesh.for_each_outgoing(v, [&](HalfedgeId h) {
      indices[k++] = face_to_dual[Mesh::face(h).idx()];
      last = h;
    });
    const HalfedgeId in_boundary = Mesh::prev(last);
    EVENMESH_ASSERT(mesh.is_boundary(in_boundary));
    indices[k++] = midpoint_id(in_boundary);
  });
  out.primal_vertex = std::move(verts);

  // ---- statistics ------------------------------------------------------------------------------------------------
  DualStats& stats = out.stats;
  stats.faces = out.primal_vertex.size();
  for (const std::size_t c : counts) ++stats.faces_by_size[int(c)];

  // Bonds: the interior primal edges (by representative halfedge), then three per boundary edge (close).
  const std::vector<std::uint32_t> interior_edges =
      parallel_filter(std::uint32_t(0), mesh.halfedge_capacity(), [&](std::uint32_t h) {
        const HalfedgeId id(h);
        return !mesh.is_deleted(id) && !mesh.is_boundary(id) && mesh.opposite(id).idx() > h;
      });
  const std::size_t ni = interior_edges.size();
  stats.bonds = ni + 3 * nbe;
  const auto bond_length = [&](std::size_t b) -> double {
    if (b < ni) {
      const HalfedgeId h(interior_edges[b]);
      return (positions[face_to_dual[Mesh::face(h).idx()]] -
              positions[face_to_dual[Mesh::face(mesh.opposite(h)).idx()]])
          .norm();
    }
    const std::size_t j = (b - ni) / 3;
    const HalfedgeId h(boundary_halfedges[j]);
    const Vec3& mid = positions[nf + j];
    switch ((b - ni) % 3) {
      case 0:
        return (mid - positions[face_to_dual[Mesh::face(h).idx()]]).norm();
      case 1:
        return (mid - mesh.position(mesh.from_vertex(h))).norm();
      default:
        return (mid - mesh.position(mesh.to_vertex(h))).norm();
    }
  };
  if (stats.bonds > 0) {
    const LengthSums s = deterministic_reduce(
        std::size_t(0), stats.bonds, LengthSums{},
        [&](LengthSums& acc, std::size_t b) {
          const double l = bond_length(b);
          acc.sum += l;
          acc.min = std::min(acc.min, l);
          acc.max = std::max(acc.max, l);
        },
        [](LengthSums x, const LengthSums& y) {
          x.sum += y.sum;
          x.min = std::min(x.min, y.min);
          x.max = std::max(x.max, y.max);
          return x;
        });
    stats.bond_mean = s.sum / double(stats.bonds);
    stats.bond_min = s.min;
    stats.bond_max = s.max;
    // Two passes (mean, then squared deviations): no cancellation for tightly clustered lengths.
    const double ss = deterministic_reduce(
        std::size_t(0), stats.bonds, 0.0,
        [&](double& acc, std::size_t b) {
          const double d = bond_length(b) - stats.bond_mean;
          acc += d * d;
        },
        [](double x, double y) { return x + y; });
    stats.bond_std = std::sqrt(ss / double(stats.bonds));
  }
  return out;
}

}  // namespace evenmesh
