#pragma once
// Interval enforcement (not in the paper): the stage that turns "few edges outside [emin, emax]" into "none"
// while keeping the vertices on the reference surface, by minimising an energy that penalises only the
// violations. Design: docs/method.md §3.2.

#include "engine/core/progress.h"
#include "engine/mesh/mesh.h"
#include "engine/remesh/enforce_options.h"
#include "engine/remesh/projection.h"

#include <cstddef>
#include <functional>

namespace evenmesh {

/// Enforces [emin, emax] on `mesh` by local moves onto `reference` (normally the input surface). Only
/// positions of non-locked vertices change, plus flips, collapses and splits of bad edges (the mesh may hold
/// deleted elements afterwards; the caller compacts). With `free`, interior vertices move in 3D and are not
/// projected (the last resort after the paper's free pass; boundary vertices still follow the boundary).
/// `checkpoint` is called between rounds and their parallel steps (see engine/core/progress.h); when it
/// throws, the enforcement stops there and the exception propagates (the mesh is valid, possibly with
/// deleted elements). `on_round` is told each round's number (1-based) and the bad edges left before it,
/// as the round starts (before its checkpoint): on a mesh far from the interval a round takes minutes.
/// Deterministic for any thread count.
EnforceStats enforce_interval(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax,
                              const EnforceOptions& options, bool free = false, const Checkpoint& checkpoint = {},
                              const std::function<void(int, std::size_t)>& on_round = {});

}  // namespace evenmesh
