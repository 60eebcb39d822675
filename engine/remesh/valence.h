#pragma once
// CorrectValency (ALGORITHM.md §4.3; the Botsch–Kobbelt rule as in pmp-library's Remeshing::flip_edges):
// flip an interior edge (a, b) with opposite vertices (c, d) when that lowers the valence deviation
// sum over {a, b, c, d} of dev(val(x) - opt(x)), opt = 6 inside and 4 on the boundary, dev = square (or
// absolute value), the flip is legal and (optionally) keeps the geometry. Sweeps over all edges in index order,
// at most options.max_sweeps, until a sweep flips nothing.
//
// Parallel schedule: each sweep runs in rounds like the stellar operations: (A, parallel) every pending edge
// is evaluated with the current valences; (B, serial, index order) an edge whose quad {a, b, c, d} touches a
// vertex locked in this round is deferred, otherwise an improving flip is selected and locks its quad, and a
// non-improving edge is dropped for this sweep; (C, parallel) the selected flips run and update valences.
// Deterministic for any thread count.

#include "engine/mesh/mesh.h"
#include "engine/remesh/options.h"

namespace evenmesh {

struct ValencePassStats {
  std::size_t flips = 0;
  int sweeps = 0;
  std::size_t rounds = 0;
};

ValencePassStats correct_valence(Mesh& mesh, const ValenceOptions& options);

}  // namespace evenmesh
