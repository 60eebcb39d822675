// The CGAL peer of `evenmesh remesh`: CGAL::Polygon_mesh_processing::isotropic_remeshing with a single target
// length, so bench/peers/compare.sh can run both remeshers on the same inputs and score both outputs with
// `evenmesh evaluate`. Usage: cgal_remesh IN OUT TARGET_LENGTH [ITERATIONS=10]
//
// The input is read as a polygon soup and repaired/oriented the way CGAL's own examples do, because the
// scans carry unreferenced vertices that read_polygon_mesh refuses. Everything else is CGAL's default:
// nothing protected, default relaxation steps, borders remeshed along themselves. It prints one JSON line
// with the timings and peak RSS (the remeshing alone is timed, as evenmesh's report times it).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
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
  if (argc < 4 || argc > 5) {
    std::fprintf(stderr, "usage: %s IN OUT TARGET_LENGTH [ITERATIONS=10]\n", argv[0]);
    return 2;
  }
  const std::string in = argv[1], out = argv[2];
  const double target = std::strtod(argv[3], nullptr);
  const unsigned iterations = argc == 5 ? unsigned(std::strtoul(argv[4], nullptr, 10)) : 10u;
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
  PMP::isotropic_remeshing(faces(mesh), target, mesh, CGAL::parameters::number_of_iterations(iterations));
  const double t_remesh = seconds_since(t0);

  const auto t1 = Clock::now();
  if (!CGAL::IO::write_polygon_mesh(out, mesh, CGAL::parameters::stream_precision(17))) {
    std::fprintf(stderr, "cgal_remesh: cannot write %s\n", out.c_str());
    return 1;
  }
  const double t_write = seconds_since(t1);
  std::printf("{\"tool\": \"CGAL %s isotropic_remeshing\", \"input_faces\": %zu, \"output_faces\": %zu, "
              "\"target_length\": %.9g, \"iterations\": %u, \"read_seconds\": %.3f, \"remesh_seconds\": %.3f, "
              "\"write_seconds\": %.3f, \"total_seconds\": %.3f, \"cpu_seconds\": %.3f, \"peak_rss_bytes\": %ld}\n",
              CGAL_VERSION_STR, faces_in, std::size_t(mesh.number_of_faces()), target, iterations, t_read, t_remesh,
              t_write, seconds_since(t_total), cpu_seconds(), peak_rss_bytes());
  return 0;
}
