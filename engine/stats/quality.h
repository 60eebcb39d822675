#pragma once
// Shape quality of a triangle mesh: valences and angles.

#include "engine/mesh/mesh.h"

#include <cstddef>
#include <vector>

namespace evenmesh {

struct MeshQuality {
  std::vector<std::size_t> valence_histogram;  ///< [v] = number of vertices with valence v (all live vertices)
  double regular_percent = 0;                  ///< percentage of vertices with valence exactly 6 (docs/method.md §1)
  /// The same over interior vertices only: a boundary vertex's regular valence is 4, not 6, so on scans with
  /// holes this is the figure comparable between meshes of different boundary resolution. 0 when none is interior.
  double interior_regular_percent = 0;
  double min_angle_deg = 0;  ///< smallest interior angle of any face, degrees
  double max_angle_deg = 0;  ///< largest interior angle of any face, degrees
  double mean_aspect = 0;    ///< mean of (longest edge / shortest altitude) · (sqrt(3)/2): 1 = equilateral
};

/// Parallel and deterministic.
MeshQuality mesh_quality(const Mesh& mesh);

/// Sum of the live faces' areas (serial, in face order: the same value for every thread count).
double surface_area(const Mesh& mesh);

}  // namespace evenmesh
