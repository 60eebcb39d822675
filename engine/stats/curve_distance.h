#pragma once
// Sampled two-sided distance between two sets of curves (polylines given as segments), for the feature
// curves of a remeshed mesh against those of its input: how far the output's creases lie from the input's,
// and how much of the input's creases the output still has (coverage within a tolerance).

#include "engine/geometry/bvh.h"
#include "engine/mesh/mesh.h"

#include <cstddef>
#include <span>
#include <vector>

namespace evenmesh {

struct OneSidedCurveDistance {
  double max = 0;      ///< largest sample distance (a lower bound of the one-sided Hausdorff distance)
  double mean = 0;     ///< length-weighted mean distance
  double length = 0;   ///< total length of the source curves
  double covered = 1;  ///< fraction of that length whose samples lie within the tolerance of the other set
  std::size_t samples = 0;
};

struct CurveDistance {
  OneSidedCurveDistance a_to_b, b_to_a;
  [[nodiscard]] double hausdorff() const { return std::max(a_to_b.max, b_to_a.max); }
};

struct CurveSet {
  std::span<const Vec3> positions;
  std::span<const Segment> segments;
};

/// Distances between curve sets a and b, sampled every `spacing` (> 0): each segment is sampled at both ends
/// and at least every `spacing` along it, and a sample stands for the length of curve around it, so the
/// mean and the covered fraction are length-weighted. Deterministic and parallel (SegmentBvh queries). A
/// direction whose source is empty
/// has length 0, max 0 and covered 1; one whose target is empty has max and mean +infinity and covered 0.
CurveDistance curve_distance(const CurveSet& a, const CurveSet& b, double spacing, double tolerance);

/// The mesh's feature edges (kEdgeFeature, each edge once, ascending by halfedge) as vertex pairs. Deleted
/// faces are skipped.
std::vector<Segment> feature_segments(const Mesh& mesh);

}  // namespace evenmesh
