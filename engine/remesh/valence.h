#pragma once
// CorrectValency (the paper's valence-correcting flips; the Botsch–Kobbelt rule as in pmp-library's
// Remeshing::flip_edges): edge flips that bring vertices towards valence 6 (4 on the boundary).
// Design: docs/method.md §2.2 and §4.

#include "engine/mesh/mesh.h"
#include "engine/remesh/options.h"

namespace evenmesh {

struct ValencePassStats {
  std::size_t flips = 0;
  int sweeps = 0;
  std::size_t rounds = 0;
};

/// Flips each interior edge (a, b) with opposite vertices (c, d) when that lowers the valence deviation
/// sum over {a, b, c, d} of dev(val(x) - opt(x)) (opt = 6 inside, 4 on the boundary; dev = absolute value or
/// square, options.rule), the flip is legal and it passes the guards `options` asks for. The serial model
/// sweeps all edges in index order, at most options.max_sweeps times, until a sweep flips nothing; the
/// stage runs it as rounds of a parallel schedule, at most 16 · max_sweeps of them, whose result is the same
/// for any thread count (docs/method.md §4).
ValencePassStats correct_valence(Mesh& mesh, const ValenceOptions& options);

}  // namespace evenmesh
