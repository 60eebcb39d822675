// The `evenmesh` Python module: numpy arrays in and out, the GIL released while the engine works.
//
// Arrays: V is float64 (n, 3), F is int32 (m, 3). C-contiguous inputs of those types are read in place
// (the engine's SoupView), others are converted once by numpy. Outputs are numpy arrays over the engine's
// own buffers, owned by a capsule: no copy after the remesh. Errors: ValueError (bad parameters, shapes,
// indices, non-finite coordinates), evenmesh.MeshError (a ValueError: not an oriented 2-manifold, with
// the defect counts in .defects), OSError (files), KeyboardInterrupt (Ctrl-C during a run),
// evenmesh.Cancelled (the progress callback returned False).

#include "engine/apps/dual.h"
#include "engine/apps/lennard_jones.h"
#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/geometry/self_intersection.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/mesh/repair.h"
#include "engine/remesh/remesh.h"
#include "engine/stats/distance.h"
#include "engine/stats/edge_stats.h"
#include "engine/stats/mesh_info.h"
#include "engine/stats/quality.h"
#include "tools/cli/dual_report.h"
#include "tools/cli/json_report.h"
#include "tools/cli/remesh_report.h"
#include "tools/cli/repair_input.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace py = pybind11;

namespace evenmesh::python {
namespace {

using PositionArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using FaceArray = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>;

/// The module's exception types, set up in the module body. Handles, not objects: the module's attributes
/// hold the references, and nothing may be released after the interpreter has finalised.
py::handle mesh_error;       ///< evenmesh.MeshError: not an oriented 2-manifold (TopologyError)
py::handle cancelled_error;  ///< evenmesh.Cancelled: the progress callback returned False

/// Checks shapes, finiteness and index ranges, and views the arrays as a soup without copying them.
SoupView view_arrays(const PositionArray& V, const FaceArray& F) {
  if (V.ndim() != 2 || V.shape(1) != 3)
    throw py::value_error("V must be an array of shape (n, 3), got " + std::to_string(V.ndim()) + " dimensions" +
                          (V.ndim() == 2 ? " and " + std::to_string(V.shape(1)) + " columns" : std::string()));
  if (F.ndim() != 2 || F.shape(1) != 3)
    throw py::value_error("F must be an array of shape (m, 3) of vertex indices, got " + std::to_string(F.ndim()) +
                          " dimensions" +
                          (F.ndim() == 2 ? " and " + std::to_string(F.shape(1)) + " columns" : std::string()));
  const auto n = std::size_t(V.shape(0)), m = std::size_t(F.shape(0));
  if (n >= std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw py::value_error("V has " + std::to_string(n) + " rows; at most 2^31 - 2 vertices are supported");
  const double* p = V.data();
  for (std::size_t i = 0; i < 3 * n; ++i)
    if (!std::isfinite(p[i]))
      throw py::value_error("V[" + std::to_string(i / 3) + "] has a coordinate that is not a finite number");
  const std::int32_t* f = F.data();
  for (std::size_t i = 0; i < 3 * m; ++i)
    if (f[i] < 0 || std::size_t(f[i]) >= n)
      throw py::value_error("F[" + std::to_string(i / 3) + "] has vertex index " + std::to_string(f[i]) +
                            ", out of range for " + std::to_string(n) + " vertices");
  // Vec3 is three doubles and Triangle three 32-bit indices (static_asserts below and in soup.h); the
  // indices were checked to be non-negative, so reading them as unsigned gives the same values.
  return SoupView(std::span<const Vec3>(reinterpret_cast<const Vec3*>(p), n),
                  std::span<const Triangle>(reinterpret_cast<const Triangle*>(f), m));
}
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 views a row of V");

/// A soup of its own for the engine calls that take one (the repair, describe_mesh()).
TriangleSoup copy_of(SoupView view) {
  TriangleSoup soup;
  soup.positions.assign(view.positions.begin(), view.positions.end());
  soup.triangles.assign(view.triangles.begin(), view.triangles.end());
  return soup;
}

/// A numpy array over `values`, which the array's capsule then owns: no copy.
template <class Scalar, class T>
py::array owned_array(std::vector<T>&& values, std::size_t columns) {
  static_assert(sizeof(T) == 3 * sizeof(Scalar));
  auto* holder = new std::vector<T>(std::move(values));
  py::capsule owner(holder, [](void* h) { delete static_cast<std::vector<T>*>(h); });
  const auto rows = py::ssize_t(holder->size());
  return py::array_t<Scalar>({rows, py::ssize_t(columns)},
                             {py::ssize_t(columns * sizeof(Scalar)), py::ssize_t(sizeof(Scalar))},
                             reinterpret_cast<const Scalar*>(holder->data()), owner);
}

py::tuple arrays_of(TriangleSoup&& soup) {
  return py::make_tuple(owned_array<double>(std::move(soup.positions), 3),
                        owned_array<std::int32_t>(std::move(soup.triangles), 3));
}

/// Python's json.loads of the report text: the dict has exactly the keys the CLI's JSON has.
py::object to_python(const cli::Json& json) { return py::module_::import("json").attr("loads")(cli::json_text(json)); }

/// Raises MeshError with the soup's defect counts attached, or re-raises other engine errors.
[[noreturn]] void raise_topology_error(const TopologyError& e, const SoupReport* report) {
  py::object error = mesh_error(e.what());
  if (report) error.attr("defects") = to_python(cli::defects_json(*report));
  PyErr_SetObject(mesh_error.ptr(), error.ptr());
  throw py::error_already_set();
}

py::tuple read_file(const std::string& path) {
  ReadResult r;
  {
    py::gil_scoped_release release;
    r = read_mesh(path);
  }
  return arrays_of(std::move(r.soup));
}

void write_file(const std::string& path, const PositionArray& V, const FaceArray& F, bool binary) {
  const SoupView soup = view_arrays(V, F);
  WriteOptions options;
  options.binary = binary;
  py::gil_scoped_release release;
  write_mesh(path, soup.positions, soup.triangles, options);
}

py::object describe(const PositionArray& V, const FaceArray& F) {
  const SoupView view = view_arrays(V, F);
  cli::Json j;
  {
    py::gil_scoped_release release;
    j = cli::to_json(describe_mesh(copy_of(view)));
  }
  return to_python(j);
}

/// The engine's progress callback, on the calling thread with the GIL released: takes the GIL to check for
/// Ctrl-C and to call the user's callback. A Python error there (KeyboardInterrupt included) is left set and
/// cancels the run; remesh() raises it once the engine has unwound.
class Progress {
 public:
  explicit Progress(py::object callback) : callback_(std::move(callback)) {}

  bool operator()(const ProgressEvent& e) {
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) {
      python_error_ = true;
      return false;
    }
    if (callback_.is_none()) return true;
    try {
      py::dict event;
      event["stage"] = std::string(stage_name(e.stage));
      event["iteration"] = e.iteration;
      event["iterations"] = e.iterations;
      event["vertices"] = e.vertices;
      event["bad_edges"] = e.bad_edges;
      event["fraction"] = e.fraction;
      event["in_progress"] = e.in_progress;
      event["round"] = e.round;
      event["backed_off"] = e.backed_off;
      const py::object answer = callback_(event);
      if (!answer.is_none() && !answer.cast<bool>()) return false;
      return true;
    } catch (py::error_already_set& error) {
      error.restore();
      python_error_ = true;
      return false;
    }
  }

  [[nodiscard]] bool python_error() const { return python_error_; }

 private:
  py::object callback_;
  bool python_error_ = false;
};

/// The report's sampled distances and self-intersection counts (the CLI's `distance` and
/// `self_intersections`), or none of them (null in the report) when the caller turned them off.
struct Metrics {
  bool computed = false;
  SurfaceDistance distance;
  SelfIntersections input_si, output_si;
  double bbox_diagonal = 0, seconds = 0;
};

py::tuple remesh_arrays(const PositionArray& V, const FaceArray& F, double emin, double emax,
                        std::optional<std::string> relative_to, int iterations, int max_extra_iterations,
                        int rings, int relax_period, int threads, std::optional<double> feature_angle, bool repair,
                        bool keep_narrow_components, double free_max_offset, bool valence_sectors,
                        std::size_t max_vertices, std::size_t distance_samples, py::object progress) {
  const SoupView view = view_arrays(V, F);
  if (!std::isfinite(emin) || !std::isfinite(emax)) throw py::value_error("emin and emax must be finite numbers");
  if (emin <= 0) throw py::value_error("emin must be > 0");
  if (emax <= emin) throw py::value_error("emax must be greater than emin");
  if (!(free_max_offset >= 0) || !std::isfinite(free_max_offset))
    throw py::value_error("free_max_offset must be a finite number >= 0");
  const char* relative_name = "absolute";
  if (relative_to) {
    if (*relative_to == "mean-edge")
      relative_name = "mean-edge";
    else if (*relative_to == "bbox-diagonal")
      relative_name = "bbox-diagonal";
    else
      throw py::value_error("relative_to must be None, 'mean-edge' or 'bbox-diagonal', got '" + *relative_to + "'");
  }
  RemeshOptions o;
  o.iterations = iterations;
  o.max_extra_iterations = max_extra_iterations;
  o.rings = rings;
  o.relax_period = relax_period;
  o.threads = threads;
  o.max_vertices = max_vertices;
  o.features.detect = feature_angle.has_value();
  if (feature_angle) o.features.angle = *feature_angle;
  o.enforce.free_max_offset = free_max_offset;
  o.valence.sector_targets = valence_sectors;

  Progress report_progress(std::move(progress));
  std::optional<RepairResult> repaired;
  SoupReport soup_report;
  TriangleSoup out_soup;
  RemeshResult result;
  TopologySummary input_topology;
  EdgeLengthStats input_lengths;
  const cli::RelativeTo relative = std::string_view(relative_name) == "mean-edge"       ? cli::RelativeTo::kMeanEdge
                                   : std::string_view(relative_name) == "bbox-diagonal" ? cli::RelativeTo::kBboxDiagonal
                                                                                        : cli::RelativeTo::kAbsolute;
  Metrics metrics;
  metrics.computed = distance_samples > 0;
  double scale = 1, input_area = 0, seconds = 0;
  try {
    py::gil_scoped_release release;
    BuildResult built;
    if (repair) {
      // As `evenmesh remesh --repair`: the interval relative to the repaired input, then the components
      // too small for it dropped (unless kept).
      cli::RepairArgs args;
      args.enabled = true;
      args.keep_narrow = keep_narrow_components;
      cli::InputMesh in = cli::build_input_for_interval(copy_of(view), "the arrays", args,
                                                        cli::IntervalArgs{emin, emax, relative}, scale);
      built = std::move(in.built);
      repaired = std::move(in.repair);
      repaired->soup = {};
    } else {
      built = build_mesh(view);
      scale = cli::relative_scale(built, relative);
    }
    Mesh& input = built.mesh;
    input_topology = summarize_topology(input);
    input_area = surface_area(input);
    metrics.bbox_diagonal = built.report.soup.bbox_diagonal;
    o.emin = emin * scale;
    o.emax = emax * scale;
    check_options(o);
    input_lengths = edge_length_stats(input, o.emin, o.emax);
    SelfIntersectionOptions si_options;
    si_options.max_listed_pairs = 0;
    if (metrics.computed) {
      const auto t0 = std::chrono::steady_clock::now();
      metrics.input_si = find_self_intersections(input, si_options);
      metrics.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      o.keep_input = true;  // the distance is measured against the input, as the CLI does
    }
    const auto t0 = std::chrono::steady_clock::now();
    result = remesh(std::move(input), o, [&](const ProgressEvent& e) { return report_progress(e); });
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (metrics.computed) {
      const auto t1 = std::chrono::steady_clock::now();
      DistanceOptions distance_options;
      distance_options.samples_per_direction = distance_samples;
      metrics.distance = surface_distance(result.mesh, result.input.soup(), distance_options);
      result.input = MeshSnapshot();
      metrics.output_si = find_self_intersections(result.mesh, si_options);
      metrics.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    }
  } catch (const Cancelled&) {
    if (report_progress.python_error()) throw py::error_already_set();
    PyErr_SetString(cancelled_error.ptr(), "the progress callback cancelled the run");
    throw py::error_already_set();
  } catch (const TopologyError& e) {
    // The defects for MeshError: analysed again only on this path (build_mesh() keeps no report when it refuses).
    if (!repair) soup_report = analyze_soup(view);
    raise_topology_error(e, repair ? nullptr : &soup_report);
  }
  cli::RemeshReportInput in;
  in.stats = &result.stats;
  in.output = &result.mesh;
  in.options = &o;
  in.relative_to = relative_name;
  in.emin_factor = emin;
  in.emax_factor = emax;
  in.scale = scale;
  in.input_topology = input_topology;
  in.input_lengths = input_lengths;
  in.input_area = input_area;
  in.repair = repaired ? &repaired->report : nullptr;
  if (metrics.computed) {
    in.distance = &metrics.distance;
    in.input_self_intersections = &metrics.input_si;
    in.output_self_intersections = &metrics.output_si;
  }
  in.bbox_diagonal = metrics.bbox_diagonal;
  in.remesh_seconds = seconds;
  cli::RemeshReportExtras extras;
  if (metrics.computed) extras.times = cli::Json{{"metrics", metrics.seconds}};
  const cli::Json report = cli::remesh_report(in, extras);
  {
    py::gil_scoped_release release;
    out_soup = to_soup(result.mesh);
    result = RemeshResult();  // the arrays below are the one copy of the output
  }
  py::tuple arrays = arrays_of(std::move(out_soup));
  return py::make_tuple(arrays[0], arrays[1], to_python(report));
}

/// A numpy array of one column over `values`, owned by its capsule.
template <class T>
py::array owned_vector(std::vector<T>&& values) {
  auto* holder = new std::vector<T>(std::move(values));
  py::capsule owner(holder, [](void* h) { delete static_cast<std::vector<T>*>(h); });
  return py::array_t<T>({py::ssize_t(holder->size())}, {py::ssize_t(sizeof(T))}, holder->data(), owner);
}

py::tuple dual_arrays(const PositionArray& V, const FaceArray& F, const std::string& placement,
                      const std::string& boundary, bool lj, double epsilon, double sigma, double cutoff, bool no_cutoff,
                      std::optional<double> scale, std::optional<double> reference_mean_edge, double reference_edge,
                      int threads) {
  const SoupView view = view_arrays(V, F);
  DualOptions options;
  if (placement == "circumcenter")
    options.placement = DualPlacement::kCircumcenter;
  else if (placement != "centroid")
    throw py::value_error("placement must be 'centroid' or 'circumcenter', got '" + placement + "'");
  if (boundary == "close")
    options.boundary = DualBoundary::kCloseWithMidpoints;
  else if (boundary != "omit")
    throw py::value_error("boundary must be 'omit' or 'close', got '" + boundary + "'");
  LennardJonesOptions lj_options;
  lj_options.epsilon = epsilon;
  lj_options.sigma = sigma;
  lj_options.cutoff = cutoff;
  lj_options.no_cutoff = no_cutoff;
  if (lj) check_options(lj_options);
  if (scale && !(std::isfinite(*scale) && *scale > 0)) throw py::value_error("scale must be a finite number > 0");
  if (reference_mean_edge && !(std::isfinite(*reference_mean_edge) && *reference_mean_edge > 0))
    throw py::value_error("reference_mean_edge must be a finite number > 0");
  if (!(std::isfinite(reference_edge) && reference_edge > 0))
    throw py::value_error("reference_edge must be a finite number > 0");
  if (threads < 0) throw py::value_error("threads must be >= 0, got " + std::to_string(threads));

  DualMesh dual;
  LennardJonesResult potential;
  TopologySummary topology;
  double input_mean = 0, factor = 1, used_mean = 0;
  int used_threads = 0;
  try {
    py::gil_scoped_release release;
    const Mesh mesh = build_mesh(view).mesh;
    topology = summarize_topology(mesh);
    input_mean = mean_edge_length(mesh);
    // docs/dual.md, "Length scale": the paper's units, from the reference's mean edge (the input's unless given).
    used_mean = reference_mean_edge ? *reference_mean_edge : input_mean;
    if (!scale && !(used_mean > 0 && std::isfinite(used_mean)))
      throw InputError("the mean edge length is zero, so it cannot set the length scale; give scale=");
    factor = scale ? *scale : reference_edge / used_mean;
    run_with_threads(threads, [&] {
      used_threads = current_concurrency();
      dual = make_dual(mesh, options);
      if (!lj) return;
      std::vector<Vec3> atoms(dual.soup.positions.size());
      parallel_for(std::size_t(0), atoms.size(), [&](std::size_t i) { atoms[i] = factor * dual.soup.positions[i]; });
      potential = lennard_jones(atoms, lj_options);
    });
  } catch (const TopologyError& e) {
    const SoupReport soup_report = analyze_soup(view);
    raise_topology_error(e, &soup_report);
  }

  const DualStats& st = dual.stats;
  cli::Json j;
  j["evenmesh_version"] = EVENMESH_VERSION;
  j["command"] = "dual";
  cli::Json in = cli::to_json(topology);
  in["mean_edge"] = input_mean;
  j["input"] = in;
  j["options"] = cli::Json{{"placement", cli::placement_name(options.placement)},
                           {"boundary", cli::boundary_name(options.boundary)},
                           {"lj", lj},
                           {"threads_requested", threads}};
  j["scale"] = cli::Json{{"factor", factor},
                         {"mode", scale ? "explicit" : "reference-mean-edge"},
                         {"reference_mean_edge", scale ? cli::Json(nullptr) : cli::Json(used_mean)},
                         {"reference_edge", scale ? cli::Json(nullptr) : cli::Json(reference_edge)},
                         {"input_mean_edge_scaled", factor * input_mean}};
  cli::Json out = cli::Json{{"vertices", dual.soup.positions.size()}, {"faces", st.faces}, {"bonds", st.bonds}};
  out.update(cli::dual_faces_json(st));
  out["bond_length"] = cli::bond_length_json(st, 1.0);
  out["bond_length_scaled"] = cli::bond_length_json(st, factor);
  j["output"] = out;
  j["lj"] = lj ? cli::lennard_jones_json(lj_options, potential) : cli::Json(nullptr);
  j["threads"] = used_threads;
  py::dict report = to_python(j);
  if (lj) report["lj"]["potential"] = owned_vector(std::move(potential.potential));

  py::array positions = owned_array<double>(std::move(dual.soup.positions), 3);
  std::vector<std::int64_t> offsets(dual.soup.offsets.begin(), dual.soup.offsets.end());
  py::array indices = owned_vector(std::move(dual.soup.indices));
  py::array primal = owned_vector(std::move(dual.primal_vertex));
  report["primal_vertex"] = primal;
  return py::make_tuple(positions, py::make_tuple(owned_vector(std::move(offsets)), indices), report);
}

}  // namespace
}  // namespace evenmesh::python

PYBIND11_MODULE(evenmesh, m) {
  using namespace evenmesh;
  using namespace evenmesh::python;
  namespace py = pybind11;
  m.doc() = "evenmesh: parallel remeshing with every edge length inside [emin, emax].";
  m.attr("__version__") = EVENMESH_VERSION;

  mesh_error = py::exception<TopologyError>(m, "MeshError", PyExc_ValueError).release();
  mesh_error.attr("__doc__") =
      "The mesh is not an oriented 2-manifold (non-manifold edges or vertices, a non-orientable surface). "
      "`.defects` holds the counts and first ids of each defect; remesh(..., repair=True) makes it one.";
  mesh_error.attr("defects") = py::none();
  cancelled_error = py::exception<Cancelled>(m, "Cancelled").release();
  cancelled_error.attr("__doc__") = "The progress callback returned False; nothing was returned.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const BudgetExceeded& e) {
      PyErr_SetString(PyExc_MemoryError, e.what());
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  m.def("read", &read_file, py::arg("path"),
        "read(path) -> (V, F)\n\nReads an OBJ, PLY, OFF or STL file: V float64 (n, 3), F int32 (m, 3). "
        "Polygons are split into fans. OSError for a missing or malformed file.");
  m.def("write", &write_file, py::arg("path"), py::arg("V"), py::arg("F"), py::kw_only(), py::arg("binary") = true,
        "write(path, V, F, *, binary=True)\n\nWrites a triangle mesh; the format follows the extension. The file "
        "is written under a temporary name and renamed, so a failure never leaves half a file.");
  m.def("info", &describe, py::arg("V"), py::arg("F"),
        "info(V, F) -> dict\n\nDescribes a mesh with the keys of `evenmesh info --json`: counts, defects, "
        "topology, edge lengths, valences. Never raises for a non-manifold mesh: it is described.");
  m.def("remesh", &remesh_arrays, py::arg("V"), py::arg("F"), py::kw_only(), py::arg("emin"), py::arg("emax"),
        py::arg("relative_to") = py::none(), py::arg("iterations") = 100, py::arg("max_extra_iterations") = 50,
        py::arg("rings") = 2,
        py::arg("relax_period") = 0, py::arg("threads") = 0, py::arg("feature_angle") = 60.0,
        py::arg("repair") = false, py::arg("keep_narrow_components") = false,
        py::arg("free_max_offset") = EnforceOptions().free_max_offset, py::arg("valence_sectors") = false,
        py::arg("max_vertices") = 0, py::arg("distance_samples") = 100000, py::arg("progress") = py::none(),
        "remesh(V, F, *, emin, emax, relative_to=None, iterations=100, max_extra_iterations=50, rings=2,\n"
        "       relax_period=0, threads=0, feature_angle=60.0, repair=False, keep_narrow_components=False,\n"
        "       free_max_offset=0.25, valence_sectors=False, max_vertices=0, distance_samples=100000,\n"
        "       progress=None) -> (V, F, report)\n\n"
        "Remeshes so that every edge length lies in [emin, emax], as `evenmesh remesh` does with the same\n"
        "options. relative_to: None (absolute lengths), 'mean-edge' or 'bbox-diagonal' (emin and emax are\n"
        "factors of that length of the input). max_extra_iterations: iterations past `iterations` while the\n"
        "mesh is still refining (as --max-extra-iterations; 0: exactly `iterations`). feature_angle: keep\n"
        "creases sharper than this many degrees (None: detect none).\n"
        "repair: make a non-manifold input an oriented 2-manifold first (else MeshError), dropping the\n"
        "components too small for the interval unless keep_narrow_components. free_max_offset: as\n"
        "--free-max-offset (the last-resort free mode keeps vertices within this many emin of the input;\n"
        "0: unbounded). valence_sectors: as --valence-sectors (crease vertices' faces judged side by side).\n"
        "max_vertices: the\n"
        "vertex budget (0: automatic; MemoryError past it). progress(event) is called between stages with a\n"
        "dict (stage, iteration, iterations, vertices, bad_edges, fraction, in_progress, round, backed_off); returning False\n"
        "cancels (evenmesh.Cancelled). The GIL is released while the engine works; Ctrl-C cancels\n"
        "(KeyboardInterrupt). report: a dict with the keys of the CLI's JSON report (README.md) but those\n"
        "naming files, exit_status, parameters and peak_rss_bytes. distance_samples: surface samples per\n"
        "direction for report['distance'] (Hausdorff and mean distance to the input); 0 skips the distance and\n"
        "the self-intersection counts (both None), which cost about a BVH build and a query per sample.");
  m.def("dual", &dual_arrays, py::arg("V"), py::arg("F"), py::kw_only(), py::arg("placement") = "centroid",
        py::arg("boundary") = "omit", py::arg("lj") = false, py::arg("epsilon") = LennardJonesOptions().epsilon,
        py::arg("sigma") = LennardJonesOptions().sigma, py::arg("cutoff") = LennardJonesOptions().cutoff,
        py::arg("no_cutoff") = false, py::arg("scale") = py::none(), py::arg("reference_mean_edge") = py::none(),
        py::arg("reference_edge") = kPaperMeanEdge, py::arg("threads") = 0,
        "dual(V, F, *, placement='centroid', boundary='omit', lj=False, epsilon=10.1, sigma=0.9, cutoff=2.5,\n"
        "     no_cutoff=False, scale=None, reference_mean_edge=None, reference_edge=2.25, threads=0)\n"
        "    -> (V, (offsets, indices), report)\n\n"
        "The dual polygon (hexagonal) mesh, as `evenmesh dual` builds it (docs/dual.md): one vertex per face\n"
        "(its centroid or circumcenter), one polygon per interior vertex (boundary='close' closes the boundary\n"
        "ones with edge midpoints). Polygon k is indices[offsets[k]:offsets[k+1]] (offsets int64, indices\n"
        "uint32); report['primal_vertex'][k] is the input vertex it comes from. lj=True adds the per-atom\n"
        "Lennard-Jones potential of the dual vertices as report['lj']['potential'] (float64, one per vertex),\n"
        "with the coordinates scaled first by `scale`, else by reference_edge / reference_mean_edge (default:\n"
        "the input's mean edge), the paper's units. report: the keys of `evenmesh dual --report` but paths,\n"
        "times and peak_rss_bytes. MeshError for a non-manifold input.");
}
