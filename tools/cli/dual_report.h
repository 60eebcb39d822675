#pragma once
// The parts of the dual report (docs/dual.md) that `evenmesh dual --report` and the Python module's
// `dual()` share: the polygon counts, the bond lengths and the Lennard-Jones summary.

#include "engine/apps/dual.h"
#include "engine/apps/lennard_jones.h"
#include "tools/cli/json_report.h"

#include <string>

namespace evenmesh::cli {

/// "centroid" or "circumcenter"; "omit" or "close" (the option values).
std::string placement_name(DualPlacement p);
std::string boundary_name(DualBoundary b);

/// faces_by_size, pentagons, hexagons, heptagons, other_faces, hexagon_percent.
Json dual_faces_json(const DualStats& stats);

/// count, mean, std, min, max of the bond lengths, multiplied by `factor`.
Json bond_length_json(const DualStats& stats, double factor);

/// epsilon, sigma, cutoff, cutoff_length, no_cutoff, atoms, pairs, min, max, mean.
Json lennard_jones_json(const LennardJonesOptions& options, const LennardJonesResult& result);

}  // namespace evenmesh::cli
