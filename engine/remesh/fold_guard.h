#pragma once
// The fold guard of the iterations: undoes the smoothing and projection moves that folded a face over its
// neighbour. The moves are simultaneous (Jacobi), so it works on edges and restores every moved corner of
// both faces. Design: docs/method.md, "Fidelity to the input" ("Fold guard").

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
