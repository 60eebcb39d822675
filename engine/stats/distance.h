#pragma once
// Sampled two-sided distance between two surfaces (Hausdorff, mean, RMS), as a remeshing report needs it.

#include "engine/mesh/mesh.h"
#include "engine/mesh/soup.h"

#include <cstddef>
#include <cstdint>
#include <memory>

namespace evenmesh {

struct OneSidedDistance {
  double max = 0, mean = 0, rms = 0;
  std::size_t samples = 0;
  /// The sample point of the source surface that is farthest from the other one (the first of equals in
  /// sample order), so a report can say where the Hausdorff distance lies; zero without samples.
  Vec3 max_at = Vec3::Zero();
};

struct SurfaceDistance {
  OneSidedDistance a_to_b, b_to_a;
  [[nodiscard]] double hausdorff() const { return std::max(a_to_b.max, b_to_a.max); }
  /// Mean of the two directions' means.
  [[nodiscard]] double mean() const { return 0.5 * (a_to_b.mean + b_to_a.mean); }
};

struct DistanceOptions {
  std::size_t samples_per_direction = 100000;  ///< points per direction; the vertices of each mesh are added too
  std::uint64_t seed = 0x5eed;
};

/// Each direction samples points on the source surface, area-weighted with a fixed-seed generator (the same
/// points for every run and thread count), and measures their distance to the other surface with an Embree
/// closest-point query. The maximum over samples bounds the one-sided Hausdorff distance from below; with
/// the default sample count it is accurate to a fraction of the mean edge length. Parallel and
/// deterministic. Meshes may contain deleted elements.
SurfaceDistance surface_distance(const Mesh& a, const Mesh& b, const DistanceOptions& options = {});

/// The same against a soup (for example a MeshSnapshot's, MeshSnapshot::soup()), which is shared, not copied
/// or built into a mesh: the remesher's report measures against its input this way. For the soup of a
/// snapshot of a compacted mesh the result is that of surface_distance(a, mesh), bit for bit. Every position
/// of the soup counts as a vertex sample.
SurfaceDistance surface_distance(const Mesh& a, const std::shared_ptr<const TriangleSoup>& b,
                                 const DistanceOptions& options = {});

/// One direction only: the distance from points of `from` to the surface `to`.
OneSidedDistance one_sided_distance(const Mesh& from, const Mesh& to, const DistanceOptions& options = {});

}  // namespace evenmesh
