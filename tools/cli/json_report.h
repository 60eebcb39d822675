#pragma once
// JSON forms of the engine's statistics. Key names are part of the tool's interface: README.md lists them
// and scripts read them, so change them only with the README.

#include "engine/geometry/self_intersection.h"
#include "engine/mesh/topology.h"
#include "engine/remesh/options.h"
#include "engine/remesh/results.h"
#include "engine/stats/distance.h"
#include "engine/stats/mesh_info.h"
#include "engine/stats/quality.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <span>
#include <string>

namespace evenmesh::cli {

using Json = nlohmann::ordered_json;

Json to_json(const EdgeLengthStats& s);
Json to_json(const TopologySummary& t);
Json to_json(const MeshQuality& q);
Json to_json(const OneSidedDistance& d);
Json to_json(const SurfaceDistance& d, double bbox_diagonal);
Json to_json(const MeshInfo& info);
Json valence_histogram_json(const std::vector<std::size_t>& histogram);
/// {"count": n, "first": [ids]}.
Json defect_json(const DefectCount& d);
Json defects_json(const SoupReport& r);
/// The self-intersections of a mesh against those of the surface it was made from (counts as CGAL's, so a
/// degenerate face counts once): {made_key: N, from_key: N, "created": max(0, made - from),
/// "degenerate_faces": {made_key: n, from_key: n}}; from_first puts the from_key entries first (the remesh
/// report's "input" before "output"), otherwise made_key's come first (evaluate's "mesh" before "reference").
Json self_intersections_json(const SelfIntersections& made, const char* made_key, const SelfIntersections& from,
                             const char* from_key, bool from_first);

/// The report's "interval": the absolute emin and emax, what they were relative to ("absolute", "mean-edge",
/// "bbox-diagonal"), the factors given and the length they multiplied.
Json interval_json(double emin, double emax, const std::string& relative_to, double emin_factor, double emax_factor,
                   double reference_length);
/// The output's entries about the interval: edge_length, short_edges, long_edges, inside_interval_percent.
Json interval_counts_json(const EdgeLengthStats& lengths);
/// The report entries that follow from a run's statistics and options alone, shared by `remesh --report` and
/// the Python module's report (README.md, "remesh --report keys"): o_iter, o_cpp, o_enforce, o_final,
/// best_iteration, replayed_iterations, divergence, fold_guard, features, thin_parts, postprocess,
/// iterations, threads.
Json remesh_stats_json(const RemeshStats& stats, const RemeshOptions& options);
/// The engine's stage times of a run: setup, stellar, valence, smoothing, projection, postprocess (seconds).
Json stage_times_json(const RemeshStats& stats);
/// The first `max_listed` of the edges `bad` of `mesh`: {edge, v0, v1, p0, p1, length, why: short|long}.
Json out_of_interval_json(const Mesh& mesh, std::span<const HalfedgeId> bad, double emin, std::size_t max_listed);

/// The report's text, indented by 2. Bytes that are not UTF-8 (in a path, or in a PLY's property names) are
/// written as U+FFFD instead of failing: JSON holds only UTF-8, and a report must not be lost for one name.
std::string json_text(const Json& json);
/// Writes json_text(json) atomically; IoError on failure.
void write_json(const std::filesystem::path& path, const Json& json);

}  // namespace evenmesh::cli
