#pragma once
// CorrectValency (docs/method.md §2.2; the Botsch–Kobbelt rule as in pmp-library's Remeshing::flip_edges):
// flip an interior edge (a, b) with opposite vertices (c, d) when that lowers the valence deviation
// sum over {a, b, c, d} of dev(val(x) - opt(x)), opt = 6 inside and 4 on the boundary, dev = square (or
// absolute value), the flip is legal and (optionally) keeps the geometry. Sweeps over all edges in index order,
// at most options.max_sweeps, until a sweep flips nothing.
//
// Parallel schedule, in rounds: (A, parallel) the round's edges are evaluated with the current valences;
// (B, serial, edge order) among the improving ones, an edge whose quad {a, b, c, d} touches a quad already
// selected in this round waits, the others are selected and lock their quads; (C, parallel) the selected flips
// run and update the valences. The first round evaluates every interior edge, each later round only the edges
// whose quad touches a quad flipped in the round before (nothing else can have changed its verdict). Rounds
// continue until no improving flip is left, at most 16 · max_sweeps of them. Deterministic for any thread
// count. Compared with the serial sweeps, an edge is re-examined as soon as its neighbourhood changed rather
// than at its next turn in edge order.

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
