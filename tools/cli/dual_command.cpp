// `evenmesh dual IN -o OUT [--lj] [--xyz FILE] [--report FILE]`: the dual ("carbon") polygon mesh of a
// triangle mesh (docs/method.md §5), optionally with the per-atom Lennard-Jones potential of its vertices
// (§4.9) and an XYZ atom export. docs/dual.md documents the options and the report keys.
#include "engine/apps/dual.h"
#include "engine/apps/lennard_jones.h"
#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/io/mesh_io.h"
#include "engine/io/xyz.h"
#include "engine/mesh/build.h"
#include "engine/mesh/topology.h"
#include "engine/stats/edge_stats.h"
#include "tools/cli/app.h"
#include "tools/cli/commands.h"
#include "tools/cli/dual_report.h"
#include "tools/cli/repair_input.h"
#include "tools/cli/json_report.h"
#include "tools/cli/process_info.h"
#include "tools/cli/terminal.h"
#include "tools/cli/validators.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace evenmesh::cli {
namespace {

/// Name of the PLY vertex property that carries the potential.
constexpr const char* kPotentialProperty = "lj_potential";

struct DualArgs {
  std::string input, output, report, xyz, scale_reference;
  DualOptions dual;
  bool lj = false;
  LennardJonesOptions lj_options;
  double scale = std::nan("");  // explicit factor; NaN: from the reference mesh's mean edge
  double reference_edge = kPaperMeanEdge;
  int threads = 0;
  bool ascii = false;
  bool quiet = false;
};

/// How primal coordinates become the length unit of epsilon and sigma (see docs/dual.md, "Length scale").
struct Scale {
  double factor = 1;
  std::string mode;            // "explicit" or "reference-mean-edge"
  std::string reference_path;  // the mesh whose mean edge defines the unit (empty for "explicit")
  double reference_mean_edge = 0;
};

Mesh read_manifold(const std::string& path) {
  const ReadResult read = read_mesh(path);  // the soup is dropped once the mesh is built
  return build_or_suggest_repair(read.soup, path).mesh;
}

Scale resolve_scale(const DualArgs& args, double input_mean_edge) {
  Scale s;
  if (!std::isnan(args.scale)) {
    s.mode = "explicit";
    s.factor = args.scale;
    return s;
  }
  s.mode = "reference-mean-edge";
  s.reference_path = args.scale_reference.empty() ? args.input : args.scale_reference;
  s.reference_mean_edge =
      args.scale_reference.empty() ? input_mean_edge : mean_edge_length(read_manifold(args.scale_reference));
  if (!(s.reference_mean_edge > 0) || !std::isfinite(s.reference_mean_edge))
    throw InputError(s.reference_path +
                     ": the mean edge length is zero, so it cannot set the length scale; give --scale");
  s.factor = args.reference_edge / s.reference_mean_edge;
  if (!std::isfinite(s.factor) || !(s.factor > 0))
    throw InputError("the length scale factor is not a finite number > 0");
  return s;
}

int run_dual(const DualArgs& args) {
  const auto t_total = Clock::now();
  // Validate what can be validated before reading anything.
  const MeshFormat format = format_from_path(args.output);
  if (format == MeshFormat::kStl)
    throw InputError(args.output + ": STL holds only triangles; write the dual as .obj, .ply or .off");
  if (args.lj) check_options(args.lj_options);
  if (!std::isnan(args.scale) && (!std::isfinite(args.scale) || args.scale <= 0))
    throw InputError("--scale must be a finite number > 0");
  if (!std::isfinite(args.reference_edge) || args.reference_edge <= 0)
    throw InputError("--reference-edge must be a finite number > 0");
  check_writable(args.output, "output");
  check_writable(args.report, "report");
  check_writable(args.xyz, "XYZ file");

  auto t = Clock::now();
  const Mesh mesh = read_manifold(args.input);
  const double t_read = seconds_since(t);
  const TopologySummary topology = summarize_topology(mesh);
  const double input_mean = mean_edge_length(mesh);
  const Scale scale = resolve_scale(args, input_mean);

  DualMesh dual;
  LennardJonesResult lj;
  std::vector<Vec3> atoms;  // dual vertices in the scaled unit (for the potential and the XYZ file)
  double t_dual = 0, t_lj = 0;
  int threads = 0;
  run_with_threads(args.threads, [&] {
    threads = current_concurrency();
    t = Clock::now();
    dual = make_dual(mesh, args.dual);
    t_dual = seconds_since(t);
    if (!args.lj && args.xyz.empty()) return;
    atoms.resize(dual.soup.positions.size());
    parallel_for(std::size_t(0), atoms.size(),
                 [&](std::size_t i) { atoms[i] = scale.factor * dual.soup.positions[i]; });
    if (args.lj) {
      t = Clock::now();
      lj = lennard_jones(atoms, args.lj_options);
      t_lj = seconds_since(t);
    }
  });

  // Ctrl-C before this point ends the process at once (nothing has been written). From here on it only sets
  // a flag, checked between files, so that no file is cut short; files already written stay (complete).
  install_interrupt_handler();
  const auto stop_if_interrupted = [&] {
    if (!interrupted()) return false;
    std::fprintf(stderr, "evenmesh: interrupted; the remaining files were not written\n");
    return true;
  };
  t = Clock::now();
  WriteOptions write_options;
  write_options.binary = !args.ascii;
  std::vector<float> potential;
  if (args.lj) {
    // float, like the coordinates: ample for colouring and checking (the report keeps the doubles' range).
    potential.assign(lj.potential.begin(), lj.potential.end());
    write_options.vertex_properties = {{kPotentialProperty, potential}};
  }
  write_mesh(args.output, dual.soup, write_options);
  if (stop_if_interrupted()) return kExitInterrupted;
  if (!args.xyz.empty()) {
    char factor[64];
    std::snprintf(factor, sizeof factor, "%.9g", scale.factor);
    const std::string comment = "evenmesh dual of " + std::filesystem::path(args.input).filename().string() + ": " +
                                std::to_string(atoms.size()) + " atoms, coordinates scaled by " + factor + " (" +
                                scale.mode + ")";
    write_xyz(args.xyz, atoms, comment);
    if (stop_if_interrupted()) return kExitInterrupted;
  }
  const double t_write = seconds_since(t);

  const DualStats& st = dual.stats;
  const Json faces = dual_faces_json(st);
  if (!args.report.empty()) {
    Json j;
    j["evenmesh_version"] = EVENMESH_VERSION;
    j["command"] = "dual";
    Json in = to_json(topology);
    in["path"] = args.input;
    in["mean_edge"] = input_mean;
    j["input"] = in;
    j["options"] = Json{{"placement", placement_name(args.dual.placement)},
                        {"boundary", boundary_name(args.dual.boundary)},
                        {"lj", args.lj},
                        {"threads_requested", args.threads}};
    j["scale"] = Json{{"factor", scale.factor},
                      {"mode", scale.mode},
                      {"reference_path", scale.reference_path},
                      {"reference_mean_edge", scale.reference_mean_edge},
                      {"reference_edge", scale.mode == "explicit" ? Json(nullptr) : Json(args.reference_edge)},
                      {"input_mean_edge_scaled", scale.factor * input_mean}};
    Json out = Json{{"path", args.output},
                    {"format", std::string(format_name(format))},
                    {"vertices", dual.soup.positions.size()},
                    {"faces", st.faces},
                    {"bonds", st.bonds}};
    out.update(faces);
    out["bond_length"] = bond_length_json(st, 1.0);
    out["bond_length_scaled"] = bond_length_json(st, scale.factor);
    j["output"] = out;
    if (args.lj) {
      j["lj"] = lennard_jones_json(args.lj_options, lj);
      j["lj"]["ply_property"] = format == MeshFormat::kPly ? Json(kPotentialProperty) : Json(nullptr);
    } else {
      j["lj"] = nullptr;
    }
    j["xyz"] = args.xyz.empty() ? Json(nullptr) : Json(args.xyz);
    j["time_seconds"] = Json{
        {"read", t_read},      {"dual", t_dual}, {"lj", t_lj}, {"write", t_write}, {"total", seconds_since(t_total)},
        {"cpu", cpu_seconds()}};
    j["threads"] = threads;
    j["peak_rss_bytes"] = peak_rss_bytes();
    write_json(args.report, j);
  }

  if (!args.quiet) {
    std::fprintf(stderr, "evenmesh: %s: %zu vertices, %zu faces, mean edge %.6g\n", args.input.c_str(),
                 topology.vertices, topology.faces, input_mean);
    std::fprintf(stderr,
                 "evenmesh: dual (%s, boundary %s): %zu vertices, %zu faces (%zu pentagons, %zu hexagons, "
                 "%zu heptagons, %zu others; %.2f%% hexagons), %zu bonds\n",
                 placement_name(args.dual.placement).c_str(), boundary_name(args.dual.boundary).c_str(),
                 dual.soup.positions.size(), st.faces, faces["pentagons"].get<std::size_t>(),
                 faces["hexagons"].get<std::size_t>(), faces["heptagons"].get<std::size_t>(),
                 faces["other_faces"].get<std::size_t>(), faces["hexagon_percent"].get<double>(), st.bonds);
    std::fprintf(stderr, "evenmesh: bond length mean %.6g std %.6g (min %.6g, max %.6g)\n", st.bond_mean, st.bond_std,
                 st.bond_min, st.bond_max);
    if (args.lj || !args.xyz.empty()) {
      std::fprintf(stderr, "evenmesh: length scale x%.6g (", scale.factor);
      if (scale.mode == "explicit")
        std::fprintf(stderr, "--scale");
      else
        std::fprintf(stderr, "mean edge %.6g of %s -> %g", scale.reference_mean_edge, scale.reference_path.c_str(),
                     args.reference_edge);
      std::fprintf(stderr, "): scaled bond length mean %.6g\n", scale.factor * st.bond_mean);
    }
    if (args.lj) {
      char cutoff[64] = "no cutoff";
      if (!args.lj_options.no_cutoff) std::snprintf(cutoff, sizeof cutoff, "cutoff %g sigma", args.lj_options.cutoff);
      std::fprintf(stderr,
                   "evenmesh: Lennard-Jones (epsilon %g, sigma %g, %s): per atom min %.6g, max %.6g, mean %.6g "
                   "over %zu pairs\n",
                   args.lj_options.epsilon, args.lj_options.sigma, cutoff, lj.min, lj.max, lj.mean, lj.pairs);
    }
    std::fprintf(stderr, "evenmesh: wrote %s", args.output.c_str());
    if (!args.xyz.empty()) std::fprintf(stderr, ", atoms %s", args.xyz.c_str());
    if (!args.report.empty()) std::fprintf(stderr, ", report %s", args.report.c_str());
    std::fprintf(stderr, "\n");
  }
  return kExitOk;
}

}  // namespace

void register_dual(CLI::App& app, int& status) {
  auto a = std::make_shared<DualArgs>();
  CLI::App* cmd = app.add_subcommand("dual",
                                     "The dual polygon (hexagonal) mesh of a triangle mesh, optionally with "
                                     "the Lennard-Jones potential of its vertices as atoms");
  cmd->footer(
      "Length scale: epsilon and sigma are in the paper's units, where the Egea model has a mean edge of 2.25\n"
      "(remeshed into [1.2, 1.8]). As docs/method.md §6 [A21] recommends, the dual vertices are multiplied by\n"
      "2.25 / (mean edge of the input) before the potential is evaluated and the XYZ file is written, so every\n"
      "mesh is compared at the same nominal density. --scale-reference ORIGINAL uses another mesh's mean edge\n"
      "instead (the same physical unit for a remeshed mesh and its original; bonds below sigma if the remeshing\n"
      "shrank the edges). --scale F sets the factor directly (1: raw coordinates). The dual mesh file keeps the\n"
      "input's coordinates. docs/dual.md explains this and lists the report keys.");
  cmd->add_option("input", a->input, "Input triangle mesh (.obj, .ply, .off, .stl); must be a 2-manifold")->required();
  cmd->add_option("-o,--output", a->output,
                  "Output polygon mesh (.obj, .ply, .off); with --lj a PLY gets a vertex "
                  "property lj_potential")
      ->required();
  cmd->add_option("--placement", a->dual.placement, "[A19] dual vertex of a triangle: centroid or circumcenter")
      ->transform(choice(std::map<std::string, DualPlacement>{{"centroid", DualPlacement::kCentroid},
                                                              {"circumcenter", DualPlacement::kCircumcenter}}))
      ->default_str("centroid");
  cmd->add_option("--boundary", a->dual.boundary,
                  "boundary vertices: omit (no dual face) or close (faces closed "
                  "by edge midpoints and the vertex)")
      ->transform(choice(std::map<std::string, DualBoundary>{{"omit", DualBoundary::kOmit},
                                                             {"close", DualBoundary::kCloseWithMidpoints}}))
      ->default_str("omit");
  cmd->add_option("--report", a->report, "Write a JSON report (keys in docs/dual.md)");
  cmd->add_option("--xyz", a->xyz, "Write the dual vertices as carbon atoms (XYZ format, scaled unit)");
  cmd->add_option("-t,--threads", a->threads, "Worker threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxThreads));
  cmd->add_flag("--ascii", a->ascii, "ASCII PLY instead of binary");
  cmd->add_flag("-q,--quiet", a->quiet, "No summary on stderr");

  const std::string g = "Lennard-Jones (docs/method.md §5)";
  CLI::Option* lj = cmd->add_flag("--lj", a->lj,
                                  "Evaluate the per-atom potential U_i = sum_j V(r_ij) of the dual "
                                  "vertices")
                        ->group(g);
  // The potential's parameters without --lj would be silently ignored: make that a usage error.
  cmd->add_option("--epsilon", a->lj_options.epsilon, "well depth")->capture_default_str()->group(g)->needs(lj);
  cmd->add_option("--sigma", a->lj_options.sigma, "zero of V (scaled length unit)")
      ->capture_default_str()
      ->group(g)
      ->needs(lj);
  cmd->add_option("--cutoff", a->lj_options.cutoff, "[A20] pairs closer than cutoff * sigma count")
      ->capture_default_str()
      ->group(g)
      ->needs(lj);
  cmd->add_flag("--no-cutoff", a->lj_options.no_cutoff, "every pair counts (O(atoms^2), for checking)")
      ->group(g)
      ->needs(lj);
  const std::string gs = "Length scale (see below)";
  CLI::Option* reference = cmd->add_option("--scale-reference", a->scale_reference,
                                           "[A21] mesh whose mean edge defines the unit (default: the input), e.g. "
                                           "the original of a remeshed input")
                               ->group(gs);
  cmd->add_option("--reference-edge", a->reference_edge, "[A21] the reference's mean edge in the scaled unit")
      ->capture_default_str()
      ->group(gs);
  cmd->add_option("--scale", a->scale, "multiply coordinates by this factor instead")->group(gs)->excludes(reference);
  cmd->callback([a, &status] { status = run_dual(*a); });
}

}  // namespace evenmesh::cli
