#include "engine/stats/distance.h"

#include "engine/core/parallel.h"
#include "engine/geometry/bvh.h"
#include "engine/geometry/triangle.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace evenmesh {
namespace {

/// The two kinds of surface the distance is measured between, as the sampler reads them.
struct MeshSurface {
  const Mesh& mesh;
  [[nodiscard]] std::uint32_t face_slots() const { return mesh.face_capacity(); }
  [[nodiscard]] bool live_face(std::uint32_t f) const { return !mesh.is_deleted(FaceId(f)); }
  [[nodiscard]] const Vec3& corner(std::uint32_t f, int i) const {
    return mesh.position(mesh.face_vertex(FaceId(f), i));
  }
  [[nodiscard]] std::uint32_t vertex_slots() const { return mesh.vertex_capacity(); }
  [[nodiscard]] bool live_vertex(std::uint32_t v) const { return !mesh.is_deleted(VertexId(v)); }
  [[nodiscard]] const Vec3& vertex(std::uint32_t v) const { return mesh.position(VertexId(v)); }
};
struct SoupSurface {
  const TriangleSoup& soup;
  [[nodiscard]] std::uint32_t face_slots() const { return std::uint32_t(soup.triangles.size()); }
  [[nodiscard]] bool live_face(std::uint32_t) const { return true; }
  [[nodiscard]] const Vec3& corner(std::uint32_t f, int i) const {
    return soup.positions[soup.triangles[f][std::size_t(i)]];
  }
  [[nodiscard]] std::uint32_t vertex_slots() const { return std::uint32_t(soup.positions.size()); }
  [[nodiscard]] bool live_vertex(std::uint32_t) const { return true; }
  [[nodiscard]] const Vec3& vertex(std::uint32_t v) const { return soup.positions[v]; }
};

/// Every vertex of the surface plus area-weighted random points on its faces. A mesh and the soup of its
/// snapshot give the same points.
template <class Surface>
std::vector<Vec3> sample_surface(const Surface& surface, const DistanceOptions& options) {
  std::vector<Vec3> points;
  std::vector<std::uint32_t> faces;
  std::vector<double> cumulative;
  double total = 0;
  // Exact sizes up front: grown by push_back, these arrays were the largest part of the report's peak memory.
  std::size_t live_faces = 0, live_vertices = 0;
  for (std::uint32_t f = 0; f < surface.face_slots(); ++f) live_faces += surface.live_face(f);
  for (std::uint32_t v = 0; v < surface.vertex_slots(); ++v) live_vertices += surface.live_vertex(v);
  faces.reserve(live_faces);
  cumulative.reserve(live_faces);
  points.reserve(live_vertices + options.samples_per_direction);
  for (std::uint32_t f = 0; f < surface.face_slots(); ++f) {
    if (!surface.live_face(f)) continue;
    total += triangle_area(surface.corner(f, 0), surface.corner(f, 1), surface.corner(f, 2));
    faces.push_back(f);
    cumulative.push_back(total);
  }
  for (std::uint32_t v = 0; v < surface.vertex_slots(); ++v)
    if (surface.live_vertex(v)) points.push_back(surface.vertex(v));
  if (faces.empty() || total <= 0) return points;
  // Sample i draws from its own generator seeded with (seed, i), so the samples do not depend on how the
  // loop is split between threads. splitmix64 and the arithmetic below are fully specified, so they are the
  // same everywhere (std::uniform_real_distribution is implementation-defined, hence the manual map).
  const std::size_t first = points.size(), n = options.samples_per_direction;
  points.resize(first + n);
  parallel_for(
      std::size_t(0), n,
      [&](std::size_t i) {
        std::uint64_t state = options.seed ^ (0x9E3779B97F4A7C15ULL * (i + 1));
        auto next = [&] {
          std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
          z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
          z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
          return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
        };
        const double r = next() * total;
        const std::size_t k =
            std::size_t(std::lower_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin());
        const std::uint32_t f = faces[std::min(k, faces.size() - 1)];
        double u = next(), w = next();
        if (u + w > 1) {
          u = 1 - u;
          w = 1 - w;
        }
        const Vec3& p0 = surface.corner(f, 0);
        points[first + i] = p0 + u * (surface.corner(f, 1) - p0) + w * (surface.corner(f, 2) - p0);
      },
      4096);
  return points;
}

OneSidedDistance measure(const std::vector<Vec3>& points, const TriangleBvh& bvh) {
  struct Acc {
    double max = 0, sum = 0, sum2 = 0;
    std::size_t argmax = 0;  // index of the first sample at `max`
  };
  // In fixed-size blocks, so the hits of all points never exist at once (peak memory); the block size and
  // the fixed reduction keep the result independent of the thread count.
  constexpr std::size_t kBlock = 1 << 16;
  std::vector<ClosestHit> hits;
  Acc total;
  for (std::size_t begin = 0; begin < points.size(); begin += kBlock) {
    const std::size_t n = std::min(kBlock, points.size() - begin);
    hits.resize(n);
    bvh.closest_points(std::span<const Vec3>(points).subspan(begin, n), hits);
    const Acc acc = deterministic_reduce<Acc>(
        std::size_t(0), n, Acc{},
        [&](Acc& a, std::size_t i) {
          const double d = hits[i].distance;
          if (d > a.max) {
            a.max = d;
            a.argmax = begin + i;
          }
          a.sum += d;
          a.sum2 += d * d;
        },
        [](Acc x, const Acc& y) {
          // The reduction's order is fixed and y follows x, so the first of equal maxima stays.
          if (y.max > x.max) {
            x.max = y.max;
            x.argmax = y.argmax;
          }
          x.sum += y.sum;
          x.sum2 += y.sum2;
          return x;
        });
    if (acc.max > total.max) {
      total.max = acc.max;
      total.argmax = acc.argmax;
    }
    total.sum += acc.sum;
    total.sum2 += acc.sum2;
  }
  OneSidedDistance out;
  out.samples = points.size();
  if (!points.empty()) {
    out.max = total.max;
    out.max_at = points[total.argmax];
    out.mean = total.sum / double(points.size());
    out.rms = std::sqrt(total.sum2 / double(points.size()));
  }
  return out;
}

}  // namespace

OneSidedDistance one_sided_distance(const Mesh& from, const Mesh& to, const DistanceOptions& options) {
  const TriangleBvh bvh = TriangleBvh::from_mesh(to);
  return measure(sample_surface(MeshSurface{from}, options), bvh);
}

SurfaceDistance surface_distance(const Mesh& a, const std::shared_ptr<const TriangleSoup>& b,
                                 const DistanceOptions& options) {
  SurfaceDistance d;
  {
    const TriangleBvh bvh(b);  // shares the soup: no copy of it
    d.a_to_b = measure(sample_surface(MeshSurface{a}, options), bvh);
  }
  const TriangleBvh bvh = TriangleBvh::from_mesh(a);
  d.b_to_a = measure(sample_surface(SoupSurface{*b}, options), bvh);
  return d;
}

SurfaceDistance surface_distance(const Mesh& a, const Mesh& b, const DistanceOptions& options) {
  SurfaceDistance d;
  d.a_to_b = one_sided_distance(a, b, options);
  d.b_to_a = one_sided_distance(b, a, options);
  return d;
}

}  // namespace evenmesh
