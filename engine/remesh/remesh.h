#pragma once
// The interval remesher: remesh() runs the whole method on a mesh, the paper's Algorithm 1 followed by the
// post-processing, the interval enforcement, the fit and the untangling.
// Design: docs/architecture.md, "One run"; docs/method.md.

#include "engine/core/progress.h"
#include "engine/mesh/mesh.h"
#include "engine/remesh/options.h"
#include "engine/remesh/results.h"

namespace evenmesh {

/// Remeshes `input` (a valid 2-manifold Mesh, possibly with boundary). Throws InputError for invalid
/// options (check_options) or an input without faces, Cancelled when the callback asks for it.
///
/// Re-entrant, no global state. Runs on options.threads worker threads in a task arena of its own; the
/// output is identical for every thread count. The progress callback is called from the calling thread
/// between stages; returning false cancels the run (throws Cancelled).
RemeshResult remesh(const Mesh& input, const RemeshOptions& options, const ProgressCallback& progress = {});

/// The same, consuming `input`: it becomes the working mesh instead of being copied. A compact snapshot of
/// it (MeshSnapshot, about 24 bytes per face) holds the first reference surface's data, and is kept after
/// the reference has been replaced only where the run still needs the input surface (the interval
/// enforcement) or options.keep_input asks for it. The output is identical to the copying overload's. For large meshes:
/// saves one whole mesh of peak memory.
RemeshResult remesh(Mesh&& input, const RemeshOptions& options, const ProgressCallback& progress = {});

}  // namespace evenmesh
