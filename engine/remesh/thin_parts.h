#pragma once
// Thin parts of a reference surface: faces that have another part of the surface facing against them close
// by — the far side of a plate or fin (its thickness), or the near side of a narrow gap (a mouth, a hairpin
// fold). There, a vertex that moves by a fraction of an edge can put a face through the other sheet, so the
// remesher checks its moves for self-intersections there and only there (docs/method.md, "Fidelity to the
// input").

#include "engine/remesh/projection.h"

#include <cstdint>
#include <vector>

namespace evenmesh {

struct ThinParts {
  /// Per reference face (FaceId index): the distance from its centroid to the closest face facing against
  /// it (unit normals with n_g · -n_f >= 1/2) within the radius of the search; +infinity if there is none.
  std::vector<float> opposite_distance;
  double radius = 0;  ///< the search radius

  /// Whether face f has an opposite face within `distance` (<= radius).
  [[nodiscard]] bool within(FaceId f, double distance) const {
    return f.valid() && f.idx() < opposite_distance.size() && opposite_distance[f.idx()] <= distance;
  }
  [[nodiscard]] bool any() const;
};

/// The opposite-sheet distance of every face of `reference` within `radius`. Parallel, deterministic.
ThinParts find_thin_parts(const ReferenceSurface& reference, double radius);

struct ThinAreaStats {
  std::size_t faces = 0;  ///< reference faces with an opposite sheet closer than the threshold
  double area = 0;        ///< their area
};

/// The faces of `reference` whose opposite sheet is within `distance` (a part thinner than an edge of that
/// length, or a gap narrower than it), with their area. Precondition: distance <= parts.radius.
ThinAreaStats thin_area(const ReferenceSurface& reference, const ThinParts& parts, double distance);

}  // namespace evenmesh
