#pragma once
// Which edges outside the interval the post-processing may work on and counts: not the boundary's edges
// when it is frozen (BoundaryMode::kFixed), and not those whose midpoint lies within a margin of a frozen
// boundary vertex when the caller remeshes that zone again later (RemeshOptions::fixed_boundary_margin).

#include "engine/geometry/near_points.h"
#include "engine/mesh/mesh.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace evenmesh {

struct EdgeScope {
  bool frozen_boundary = false;
  std::shared_ptr<const NearPoints> exempt;  ///< null: no margin

  /// True when the stages leave edge h as it is, inside the interval or not.
  [[nodiscard]] bool excludes(const Mesh& mesh, HalfedgeId h) const {
    if (frozen_boundary && mesh.is_boundary(h)) return true;
    return exempt && exempt->near(0.5 * (mesh.position(mesh.from_vertex(h)) + mesh.position(mesh.to_vertex(h))));
  }
  [[nodiscard]] bool restricts() const { return frozen_boundary || exempt; }
};

/// The edges outside [emin, emax] that `scope` does not exclude (one halfedge each, ascending).
[[nodiscard]] std::vector<HalfedgeId> scoped_bad_edges(const Mesh& mesh, double emin, double emax,
                                                       const EdgeScope& scope);
/// Their number.
[[nodiscard]] std::size_t scoped_bad_count(const Mesh& mesh, double emin, double emax, const EdgeScope& scope);

}  // namespace evenmesh
