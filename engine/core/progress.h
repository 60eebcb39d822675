#pragma once
// Progress reporting and cancellation. The engine never prints; long operations call a ProgressCallback
// from the calling thread (never from a worker) at stage boundaries. Returning false cancels: the operation
// stops at the next boundary and throws evenmesh::Cancelled.

#include <cstddef>
#include <functional>
#include <string_view>

namespace evenmesh {

enum class Stage {
  kSetup,            ///< building the reference index, initial statistics
  kStellar,          ///< split and collapse
  kValence,          ///< valence-correcting flips
  kSmoothing,        ///< tangential low-pass filter
  kProjection,       ///< projection onto the reference surface
  kIteration,        ///< an outer iteration finished (bad_edges is the count against the final interval)
  kPostConstrained,  ///< post-processing, tangent-plane pass
  kEnforce,          ///< interval enforcement
  kPostFree,         ///< post-processing, free pass
  kFit,              ///< the fit to the input
  kMetrics,          ///< output statistics and distances
  kDone,
};

[[nodiscard]] std::string_view stage_name(Stage stage);

struct ProgressEvent {
  Stage stage = Stage::kSetup;
  int iteration = 0;          ///< 1-based outer iteration; 0 outside the iterations
  int iterations = 0;         ///< total outer iterations requested
  std::size_t vertices = 0;   ///< current vertex count of the working mesh
  std::size_t bad_edges = 0;  ///< current number of edges outside [emin, emax] (when known)
  double fraction = 0;        ///< overall progress estimate in [0, 1]
  /// A heartbeat from inside a long stage (the post-processing passes and the enforcement report between
  /// their parallel steps): the stage has not finished, bad_edges is the count at its start. Lets a caller
  /// show that work goes on and cancel within a fraction of a second instead of at the stage's end.
  bool in_progress = false;
  /// In the enforcement's heartbeats: the round under way (1-based), with bad_edges the count the round
  /// before it left; 0 elsewhere.
  int round = 0;
  /// The run has backed off to relaxation: its iterations did not settle on the input, and those after
  /// RemeshStats::relaxed_after_iteration relax (RemeshOptions::on_divergence). Set from the event of the
  /// iteration after that one on, and in every event after the iterations. More iterations would not bring
  /// such a run closer.
  bool backed_off = false;
};

/// Return false to cancel.
using ProgressCallback = std::function<bool(const ProgressEvent&)>;

/// What a long stage calls between its parallel steps, on the calling thread (never from a worker). It
/// reports progress and throws evenmesh::Cancelled to stop the stage; an empty one does nothing.
using Checkpoint = std::function<void()>;

}  // namespace evenmesh
