#pragma once
// StellarOperations (the paper's §3.1, docs/method.md §2.1): split edges longer than the intermediate eimax and
// collapse edges shorter than eimin, traversing a priority list once, marking the vertices each operation
// affected and skipping edges whose two endpoints are marked.
//
// Parallel schedule (deterministic for any thread count). The list is processed in rounds. Each round:
//   A. (parallel) every pending edge is re-measured: gone (deleted or renamed by an earlier operation) or
//      both endpoints marked -> dropped; otherwise its action is split, collapse or nothing.
//   B. (serial, in priority order) greedy independent set: an edge whose footprint (split: the vertices of its
//      faces; collapse: the closed 1-ring of the edge; nothing: its endpoints) touches a vertex locked by an
//      edge already selected in this round is deferred to the next round; otherwise an edge with an action is
//      selected and locks its footprint, and an edge without one is dropped.
//   C. (parallel) the selected operations run; new vertex and face ids come from a prefix sum over the
//      selected splits in priority order. Collapses check legality, placement and guards here.
// Selected operations have disjoint footprints, so they commute; the result equals the serial traversal in
// the order "round 1 in priority order, then round 2, ...", which keeps the priority order except that an
// edge next to a higher-priority operation waits until that operation is done.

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
/// place (the caller compacts). Runs in the caller's task arena.
StellarPassStats stellar_operations(Mesh& mesh, double emin, double emax, const StellarOptions& options,
                                    BoundaryMode boundary);

}  // namespace evenmesh
