#include "tests/support/shapes.h"

#include "engine/mesh/build.h"
#include "engine/stats/edge_stats.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace evenmesh::test {

TriangleSoup grid(int nx, int ny, double h, bool alternate) {
  TriangleSoup s;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) s.positions.emplace_back(i * h, j * h, 0.0);
  auto id = [nx](int i, int j) { return std::uint32_t(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (alternate && (i + j) % 2 == 1) {
        s.triangles.push_back({a, b, d});
        s.triangles.push_back({b, c, d});
      } else {
        s.triangles.push_back({a, b, c});
        s.triangles.push_back({a, c, d});
      }
    }
  return s;
}

TriangleSoup jittered_grid(int n, double amount, unsigned seed) {
  TriangleSoup s = grid(n, n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  for (auto& p : s.positions)
    if (p.x() > 0 && p.x() < n && p.y() > 0 && p.y() < n) p += Vec3(u(rng), u(rng), 0);
  return s;
}

TriangleSoup icosphere(int levels, double radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleSoup s;
  s.positions = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  s.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = midpoint.try_emplace({key.first, key.second}, std::uint32_t(s.positions.size()));
      if (inserted) s.positions.push_back(0.5 * (s.positions[a] + s.positions[b]));
      return it->second;
    };
    std::vector<Triangle> next;
    next.reserve(s.triangles.size() * 4);
    for (const auto& [a, b, c] : s.triangles) {
      const std::uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.push_back({a, ab, ca});
      next.push_back({b, bc, ab});
      next.push_back({c, ca, bc});
      next.push_back({ab, bc, ca});
    }
    s.triangles = std::move(next);
  }
  for (auto& p : s.positions) p = radius * p.normalized();
  return s;
}

TriangleSoup jittered_sphere(int levels, double amount, unsigned seed, SphereJitter jitter) {
  TriangleSoup s = icosphere(levels);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  if (jitter == SphereJitter::kOnSphere) {
    for (auto& p : s.positions) p = (p + Vec3(u(rng), u(rng), u(rng))).normalized();
    return s;
  }
  const double scale = 1.0 / mean_edge_length(build_mesh(s).mesh);  // mean edge 1
  for (auto& p : s.positions) p *= scale;
  for (auto& p : s.positions) {
    const Vec3 d(u(rng), u(rng), u(rng));
    p += d;
  }
  return s;
}

Mesh jittered_sphere_mesh(int levels, double amount, unsigned seed, SphereJitter jitter) {
  return build_mesh(jittered_sphere(levels, amount, seed, jitter)).mesh;
}

TriangleSoup torus(int nu, int nv, double major_radius, double minor_radius) {
  TriangleSoup s;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
      s.positions.emplace_back((major_radius + minor_radius * std::cos(v)) * std::cos(u),
                               (major_radius + minor_radius * std::cos(v)) * std::sin(u), minor_radius * std::sin(v));
    }
  auto id = [nu, nv](int i, int j) { return std::uint32_t(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return s;
}

TriangleSoup tube(int nu, int nv, double radius, double height) {
  TriangleSoup s;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * std::numbers::pi * i / nu;
      s.positions.emplace_back(radius * std::cos(u), radius * std::sin(u), height * j / nv);
    }
  auto id = [nu](int i, int j) { return std::uint32_t(j * nu + (i + nu) % nu); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return s;
}

TriangleSoup fan_capped_cylinder(int segments, double radius, double height) {
  TriangleSoup s;
  const auto n = std::uint32_t(segments);
  for (int level = 0; level < 2; ++level)
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * std::numbers::pi * i / segments;
      s.positions.emplace_back(radius * std::cos(a), radius * std::sin(a), level * height);
    }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    s.triangles.push_back({i, j, n + j});
    s.triangles.push_back({i, n + j, n + i});
  }
  for (std::uint32_t i = 1; i + 1 < n; ++i) {
    s.triangles.push_back({0, i + 1, i});          // bottom, facing -z
    s.triangles.push_back({n, n + i, n + i + 1});  // top, facing +z
  }
  return s;
}

TriangleSoup box(double sx, double sy, double sz, double cell) {
  TriangleSoup s;
  std::map<std::array<long long, 3>, std::uint32_t> index;  // shared corners by their grid coordinates
  const double size[3] = {sx, sy, sz};
  int cells[3];
  for (int k = 0; k < 3; ++k) cells[k] = std::max(1, int(std::lround(size[k] / cell)));
  const auto vertex = [&](const std::array<long long, 3>& g) {
    const auto [it, fresh] = index.try_emplace(g, std::uint32_t(s.positions.size()));
    if (fresh)
      s.positions.emplace_back(sx * double(g[0]) / cells[0], sy * double(g[1]) / cells[1],
                               sz * double(g[2]) / cells[2]);
    return it->second;
  };
  // Side `axis` at `high` (0 or cells[axis]): u and v are the other two axes, in the order that makes
  // u x v point along +axis; the side at 0 is wound the other way.
  for (int axis = 0; axis < 3; ++axis)
    for (int high = 0; high < 2; ++high) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < cells[u]; ++i)
        for (int j = 0; j < cells[v]; ++j) {
          std::uint32_t q[4];
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int c = 0; c < 4; ++c) {
            std::array<long long, 3> g{};
            g[axis] = high ? cells[axis] : 0;
            g[u] = i + di[c];
            g[v] = j + dj[c];
            q[c] = vertex(g);
          }
          if (high) {
            s.triangles.push_back({q[0], q[1], q[2]});
            s.triangles.push_back({q[0], q[2], q[3]});
          } else {
            s.triangles.push_back({q[0], q[2], q[1]});
            s.triangles.push_back({q[0], q[3], q[2]});
          }
        }
    }
  return s;
}

std::filesystem::path data_dir() { return EVENMESH_DATA_DIR; }

}  // namespace evenmesh::test
