#pragma once
// Interval enforcement: the stage that turns "few edges outside [emin, emax]" into "none", while keeping
// the vertices on the reference surface. Not in the paper. The paper's post-processing minimises an L2
// energy that pulls every edge towards m = (emin + emax)/2; near valence defects its optimum can still leave
// edges outside the interval, and its free pass buys the rest with geometric error. This stage instead
// penalises only violations, so edges already inside cost nothing and the moves go where they are needed:
//
//   phi(l) = (l - hi)^2 for l > hi,  (lo - l)^2 for l < lo,  0 otherwise,
//   lo = emin + margin·(emax - emin),  hi = emax - margin·(emax - emin)   (a safety margin inside the band)
//
// Each round: (1) relaxation: every movable vertex near a bad edge takes Gauss–Newton steps on
// sum over its edges of phi, in its tangent plane, and is projected back onto the reference surface
// (boundary vertices slide along the reference boundary polyline); a move is kept only if it lowers the
// vertex's energy and folds no face. Vertices are coloured (no two neighbours share a colour) and each colour
// runs in parallel. (2) topology: a bad edge that relaxation cannot fix is flipped or collapsed when that
// lowers the energy of the edges it changes (serial, in edge order). Rounds stop when no bad edge is left or
// a round fixes nothing. Deterministic for any thread count.

#include "engine/core/progress.h"
#include "engine/mesh/mesh.h"
#include "engine/remesh/enforce_options.h"
#include "engine/remesh/projection.h"

namespace evenmesh {

/// Enforces [emin, emax] on `mesh` by local moves onto `reference` (normally the input surface). Only
/// positions of non-locked vertices change, plus flips, collapses and splits of bad edges (the mesh may hold
/// deleted elements afterwards; the caller compacts). With `free`, interior vertices move in 3D and are not
/// projected (the last resort after the paper's free pass; boundary vertices still follow the boundary).
/// `checkpoint` is called between rounds and their parallel steps (see engine/core/progress.h); when it
/// throws, the enforcement stops there and the exception propagates (the mesh is valid, possibly with
/// deleted elements).
EnforceStats enforce_interval(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax,
                              const EnforceOptions& options, bool free = false, const Checkpoint& checkpoint = {});

}  // namespace evenmesh
