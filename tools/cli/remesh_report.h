#pragma once
// The report of a remesh run (README.md, "remesh --report keys"), built once for `evenmesh remesh --report`
// and for the Python module's `remesh()`. The command line adds what only it knows (paths, its parameters,
// its exit status, the file's coordinates, whole-process times and memory) through RemeshReportExtras, in
// their places, so that both reports have the same keys in the same order.

#include "engine/geometry/self_intersection.h"
#include "engine/mesh/repair.h"
#include "engine/remesh/results.h"
#include "engine/stats/distance.h"
#include "engine/stats/edge_stats.h"
#include "engine/stats/quality.h"
#include "engine/mesh/topology.h"
#include "tools/cli/json_report.h"

#include <string>

namespace evenmesh::cli {

/// What a run's report is made of.
struct RemeshReportInput {
  const RemeshStats* stats = nullptr;
  const Mesh* output = nullptr;            ///< compacted
  const RemeshOptions* options = nullptr;  ///< with the absolute emin and emax of the run
  std::string relative_to = "absolute";
  double emin_factor = 0, emax_factor = 0, scale = 1;  ///< the interval as given, and the length it multiplied
  TopologySummary input_topology;
  EdgeLengthStats input_lengths;  ///< of the input against the interval
  double input_area = 0;
  const RepairReport* repair = nullptr;  ///< null without a repair
  /// The sampled distance and self-intersection counts; null when they were not measured (the keys are
  /// then null).
  const SurfaceDistance* distance = nullptr;
  double bbox_diagonal = 0;  ///< of the input, for the relative distances
  const SelfIntersections* input_self_intersections = nullptr;
  const SelfIntersections* output_self_intersections = nullptr;
  double remesh_seconds = 0;
  std::size_t listed_edges = 1000;  ///< out-of-interval edges listed
  /// Of the output, when the caller has them already (else computed here).
  const EdgeLengthStats* output_lengths = nullptr;
  const std::vector<HalfedgeId>* output_bad_edges = nullptr;  ///< out_of_interval_edges() of the output
  const TopologySummary* output_topology = nullptr;
  const MeshQuality* output_quality = nullptr;
  const double* output_area = nullptr;
};

/// The command line's own entries; a null Json leaves its key out.
struct RemeshReportExtras {
  Json exit_status;  ///< after contract_met
  Json input;        ///< merged into "input" after its topology
  Json parameters;   ///< after "interval"
  Json output;       ///< merged into "output" after its topology
  Json times;        ///< merged into "time_seconds" (read and build before the stages, the rest after)
  Json times_before;
  Json peak_rss_bytes;  ///< after "time_seconds"
};

Json remesh_report(const RemeshReportInput& in, const RemeshReportExtras& extras = {});

}  // namespace evenmesh::cli
