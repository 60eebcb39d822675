#pragma once
// The fold guard of the iterations (docs/method.md, "Fidelity to the input"): the smoothing and the
// projection move every vertex at once, and where the surface turns sharply (a crease, the rim of a hole,
// a coarse input whose edges are still several times emax long) some of those moves fold a face over its
// neighbour. Such a fold is a
// self-intersection in the making, and the next stellar pass and flips build on it. The guard undoes the
// moves that made one, the way CGAL's relaxation cancels a move that inverts a face of the vertex's star,
// but for simultaneous (Jacobi) moves: it works on edges, and restores every moved corner of the two faces.

#include "engine/mesh/mesh.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

namespace evenmesh {

/// Undoes the moves from `before` (the positions before the stage, one per vertex slot of `mesh`; the
/// topology has not changed since) that folded an interior edge: its two faces' normals at an angle of
/// more than max_turn_deg now, and of at most that before. Every corner of both faces that moved goes back
/// to its position in `before` and is reported to on_restore (to restore what the caller keeps per vertex);
/// the rounds repeat while such an edge is left, at most max_rounds times (`before` itself folds no new
/// edge, so the rounds converge). Deterministic for any thread count. Returns the number of restores.
std::size_t undo_folding_moves(Mesh& mesh, std::span<const Vec3> before, double max_turn_deg, int max_rounds,
                               const std::function<void(std::uint32_t)>& on_restore = {});

}  // namespace evenmesh
