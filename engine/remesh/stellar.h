#pragma once
// StellarOperations (the paper's §3.1): split edges longer than the intermediate eimax and collapse edges
// shorter than eimin, traversing a priority list once, marking the vertices each operation affected and
// skipping edges whose two endpoints are marked. Design: docs/method.md §2.1 and §4.

#include "engine/mesh/mesh.h"
#include "engine/remesh/options.h"

namespace evenmesh {

struct StellarPassStats {
  double mean_edge = 0;  ///< mi, the mean edge length at the start of the pass
  double center = 0;     ///< c = min(2·mi, m)
  double eimin = 0, eimax = 0;
  std::size_t candidates = 0;  ///< edges in the priority list
  std::size_t splits = 0, collapses = 0;
  std::size_t rejected_collapses = 0;  ///< illegal or guarded collapses (they mark nothing)
  std::size_t rounds = 0;
};

/// One StellarOperations call on `mesh` for the final interval [emin, emax]. Leaves deleted elements in
/// place (the caller compacts). Runs in the caller's task arena, in rounds of a parallel schedule whose
/// result is the same for any thread count (docs/method.md §4). `mean_hint` (optional, > 0): the mesh's
/// mean edge length as the caller measured it, up to rounding; where it puts 2·mi clearly above m, the
/// centre is m whatever the last bits of mi, and the pass skips measuring it (a pass over every edge).
StellarPassStats stellar_operations(Mesh& mesh, double emin, double emax, const StellarOptions& options,
                                    BoundaryMode boundary, double mean_hint = -1);

}  // namespace evenmesh
