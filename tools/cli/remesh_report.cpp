#include "tools/cli/remesh_report.h"

#include "engine/stats/quality.h"
#include "tools/cli/repair_input.h"

namespace evenmesh::cli {

Json remesh_report(const RemeshReportInput& in, const RemeshReportExtras& extras) {
  const RemeshOptions& o = *in.options;
  const Mesh& output = *in.output;
  const EdgeLengthStats lengths = in.output_lengths ? *in.output_lengths : edge_length_stats(output, o.emin, o.emax);
  const std::vector<HalfedgeId> computed_bad =
      in.output_bad_edges ? std::vector<HalfedgeId>() : out_of_interval_edges(output, o.emin, o.emax);
  const std::vector<HalfedgeId>& bad = in.output_bad_edges ? *in.output_bad_edges : computed_bad;
  Json j;
  j["evenmesh_version"] = EVENMESH_VERSION;
  j["command"] = "remesh";
  j["contract_met"] = bad.empty();
  if (!extras.exit_status.is_null()) j["exit_status"] = extras.exit_status;
  Json input = to_json(in.input_topology);
  if (!extras.input.is_null()) input.update(extras.input);
  input["edge_length"] = to_json(in.input_lengths);
  input["out_of_interval_edges"] = in.input_lengths.bad();
  input["area"] = in.input_area;
  j["input"] = input;
  j["repair"] = in.repair ? repair_json(*in.repair) : Json(nullptr);
  j["interval"] = interval_json(o.emin, o.emax, in.relative_to, in.emin_factor, in.emax_factor, in.scale);
  if (!extras.parameters.is_null()) j["parameters"] = extras.parameters;
  Json out = to_json(in.output_topology ? *in.output_topology : summarize_topology(output));
  if (!extras.output.is_null()) out.update(extras.output);
  out.update(interval_counts_json(lengths));
  out.update(to_json(in.output_quality ? *in.output_quality : mesh_quality(output)));
  const double area = in.output_area ? *in.output_area : surface_area(output);
  out["area"] = area;
  j["output"] = out;
  j["area_ratio"] = in.input_area > 0 ? Json(area / in.input_area) : Json(nullptr);
  j["self_intersections"] = in.output_self_intersections && in.input_self_intersections
                                ? self_intersections_json(*in.output_self_intersections, "output",
                                                          *in.input_self_intersections, "input", true)
                                : Json(nullptr);
  j.update(remesh_stats_json(*in.stats, o));
  j["distance"] = in.distance ? to_json(*in.distance, in.bbox_diagonal) : Json(nullptr);
  Json times = extras.times_before.is_null() ? Json::object() : extras.times_before;
  times.update(stage_times_json(*in.stats));
  times["remesh"] = in.remesh_seconds;
  if (!extras.times.is_null()) times.update(extras.times);
  j["time_seconds"] = times;
  if (!extras.peak_rss_bytes.is_null()) j["peak_rss_bytes"] = extras.peak_rss_bytes;
  j["out_of_interval_count"] = bad.size();
  j["out_of_interval_edges"] = out_of_interval_json(output, bad, o.emin, in.listed_edges);
  return j;
}

}  // namespace evenmesh::cli
