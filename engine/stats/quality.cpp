#include "engine/stats/quality.h"

#include "engine/core/parallel.h"
#include "engine/geometry/triangle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace evenmesh {

MeshQuality mesh_quality(const Mesh& mesh) {
  MeshQuality q;
  std::vector<int> valence(mesh.vertex_capacity(), -1);
  std::vector<std::uint8_t> interior(mesh.vertex_capacity(), 0);
  parallel_for(
      std::uint32_t(0), mesh.vertex_capacity(),
      [&](std::uint32_t v) {
        const VertexId id(v);
        if (mesh.is_deleted(id)) return;
        valence[v] = mesh.valence(id);
        interior[v] = !mesh.is_isolated(id) && !mesh.is_boundary(id);
      },
      4096);
  std::size_t live = 0, regular = 0, inner = 0, inner_regular = 0;
  for (std::size_t i = 0; i < valence.size(); ++i) {
    const int v = valence[i];
    if (v < 0) continue;
    ++live;
    regular += v == 6;
    inner += interior[i];
    inner_regular += interior[i] && v == 6;
    if (std::size_t(v) >= q.valence_histogram.size()) q.valence_histogram.resize(std::size_t(v) + 1, 0);
    ++q.valence_histogram[std::size_t(v)];
  }
  q.regular_percent = live ? 100.0 * double(regular) / double(live) : 0.0;
  q.interior_regular_percent = inner ? 100.0 * double(inner_regular) / double(inner) : 0.0;

  struct Angles {
    double min = std::numeric_limits<double>::infinity(), max = 0, aspect_sum = 0;
    std::size_t faces = 0;
  };
  const Angles a = deterministic_reduce<Angles>(
      std::uint32_t(0), mesh.face_capacity(), Angles{},
      [&](Angles& acc, std::uint32_t f) {
        if (mesh.is_deleted(FaceId(f))) return;
        const Vec3& p0 = mesh.position(mesh.face_vertex(FaceId(f), 0));
        const Vec3& p1 = mesh.position(mesh.face_vertex(FaceId(f), 1));
        const Vec3& p2 = mesh.position(mesh.face_vertex(FaceId(f), 2));
        const double angles[3] = {corner_angle(p0, p1, p2), corner_angle(p1, p2, p0), corner_angle(p2, p0, p1)};
        for (double x : angles) {
          acc.min = std::min(acc.min, x);
          acc.max = std::max(acc.max, x);
        }
        const double longest = std::max({(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()});
        const double area2 = area_vector2(p0, p1, p2).norm();
        // Shortest altitude = 2·area / longest edge; normalised so that an equilateral triangle scores 1.
        acc.aspect_sum += area2 > 0 ? longest * longest / area2 * (std::sqrt(3.0) / 2) : 1e30;
        ++acc.faces;
      },
      [](Angles x, const Angles& y) {
        x.min = std::min(x.min, y.min);
        x.max = std::max(x.max, y.max);
        x.aspect_sum += y.aspect_sum;
        x.faces += y.faces;
        return x;
      });
  if (a.faces) {
    q.min_angle_deg = a.min * 180 / std::numbers::pi;
    q.max_angle_deg = a.max * 180 / std::numbers::pi;
    q.mean_aspect = a.aspect_sum / double(a.faces);
  }
  return q;
}

double surface_area(const Mesh& mesh) {
  double area = 0;
  for (std::uint32_t f = 0; f < mesh.face_capacity(); ++f) {
    const FaceId face(f);
    if (mesh.is_deleted(face)) continue;
    const Vec3& p0 = mesh.position(mesh.face_vertex(face, 0));
    area += 0.5 *
            (mesh.position(mesh.face_vertex(face, 1)) - p0).cross(mesh.position(mesh.face_vertex(face, 2)) - p0).norm();
  }
  return area;
}

}  // namespace evenmesh
