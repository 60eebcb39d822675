// The CGAL peer of `evenmesh remesh`: CGAL::Polygon_mesh_processing::isotropic_remeshing with a single target
// length, so bench/peers/compare.sh can run both remeshers on the same inputs and score both outputs with
// `evenmesh evaluate`. Usage: cgal_remesh [--sharp DEG] IN OUT TARGET_LENGTH [ITERATIONS=10]
//
// The input is read as a polygon soup and repaired/oriented the way CGAL's own examples do, because the
// scans carry unreferenced vertices that read_polygon_mesh refuses. Everything else is CGAL's default:
// nothing protected, default relaxation steps, borders remeshed along themselves. With --sharp DEG, CGAL's
// documented feature handling: PMP::detect_sharp_edges at DEG into an edge_is_constrained_map, passed to
// isotropic_remeshing with protect_constraints(false), so the constrained polylines are split and collapsed
// along themselves (the detection is timed with the remeshing). It prints one JSON line with the timings,
// peak RSS and constrained edge counts (the remeshing alone is timed, as evenmesh's report times it).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/IO/polygon_soup_io.h>

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

long peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;  // KiB on Linux
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  // --sharp DEG may come anywhere; the rest is positional.
  std::vector<std::string> args;
  double sharp_deg = -1;  // < 0: no feature detection
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--sharp" && i + 1 < argc) {
      sharp_deg = std::strtod(argv[++i], nullptr);
      if (!(sharp_deg >= 0 && sharp_deg <= 180)) {
        std::fprintf(stderr, "cgal_remesh: --sharp DEG must be in [0, 180]\n");
        return 2;
      }
    } else {
      args.emplace_back(argv[i]);
    }
  }
  if (args.size() < 3 || args.size() > 4) {
    std::fprintf(stderr, "usage: %s [--sharp DEG] IN OUT TARGET_LENGTH [ITERATIONS=10]\n", argv[0]);
    return 2;
  }
  const std::string in = args[0], out = args[1];
  const double target = std::strtod(args[2].c_str(), nullptr);
  const unsigned iterations = args.size() == 4 ? unsigned(std::strtoul(args[3].c_str(), nullptr, 10)) : 10u;
  if (!(target > 0)) {
    std::fprintf(stderr, "cgal_remesh: TARGET_LENGTH must be > 0\n");
    return 2;
  }

  const auto t_total = Clock::now();
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  if (!CGAL::IO::read_polygon_soup(in, points, polygons) || polygons.empty()) {
    std::fprintf(stderr, "cgal_remesh: cannot read %s\n", in.c_str());
    return 1;
  }
  PMP::repair_polygon_soup(points, polygons);
  PMP::orient_polygon_soup(points, polygons);
  SurfaceMesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  points.clear();
  polygons.clear();
  const double t_read = seconds_since(t_total);
  const std::size_t faces_in = mesh.number_of_faces();

  const auto t0 = Clock::now();
  std::size_t constrained_in = 0, constrained_out = 0;
  if (sharp_deg >= 0) {
    auto eif = mesh.add_property_map<SurfaceMesh::Edge_index, bool>("e:is_constrained", false).first;
    PMP::detect_sharp_edges(mesh, sharp_deg, eif);
    for (auto e : edges(mesh)) constrained_in += get(eif, e) ? 1 : 0;
    PMP::isotropic_remeshing(
        faces(mesh), target, mesh,
        CGAL::parameters::number_of_iterations(iterations).edge_is_constrained_map(eif).protect_constraints(false));
    for (auto e : edges(mesh)) constrained_out += get(eif, e) ? 1 : 0;
  } else {
    PMP::isotropic_remeshing(faces(mesh), target, mesh, CGAL::parameters::number_of_iterations(iterations));
  }
  const double t_remesh = seconds_since(t0);

  const auto t1 = Clock::now();
  if (!CGAL::IO::write_polygon_mesh(out, mesh, CGAL::parameters::stream_precision(17))) {
    std::fprintf(stderr, "cgal_remesh: cannot write %s\n", out.c_str());
    return 1;
  }
  const double t_write = seconds_since(t1);
  // "sharp_deg" is null and the constrained counts 0 without --sharp.
  char sharp[32] = "null";
  if (sharp_deg >= 0) std::snprintf(sharp, sizeof sharp, "%.9g", sharp_deg);
  std::printf(
      "{\"tool\": \"CGAL %s isotropic_remeshing\", \"input_faces\": %zu, \"output_faces\": %zu, "
      "\"target_length\": %.9g, \"iterations\": %u, \"sharp_deg\": %s, \"constrained_edges\": %zu, "
      "\"constrained_edges_out\": %zu, \"read_seconds\": %.3f, \"remesh_seconds\": %.3f, "
      "\"write_seconds\": %.3f, \"total_seconds\": %.3f, \"cpu_seconds\": %.3f, \"peak_rss_bytes\": %ld}\n",
      CGAL_VERSION_STR, faces_in, std::size_t(mesh.number_of_faces()), target, iterations, sharp, constrained_in,
      constrained_out, t_read, t_remesh, t_write, seconds_since(t_total), cpu_seconds(), peak_rss_bytes());
  return 0;
}
