#include "bench/support/inputs.h"

#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/stats/edge_stats.h"

#include <cmath>
#include <cstdlib>
#include <map>

namespace evenmesh::bench {

std::optional<std::filesystem::path> shared_data_dir() {
  if (const char* env = std::getenv("EVENMESH_BENCH_DATA")) return std::filesystem::path(env);
  return std::nullopt;
}

Mesh generated_scan(std::size_t faces) {
  // An icosphere subdivided until it has enough faces, with a smooth radial bump field and a tangential
  // jitter so that edge lengths and valences are uneven, like a scan's.
  TriangleSoup s;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  s.positions = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  s.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  while (s.triangles.size() < faces) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto m = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = mid.try_emplace({key.first, key.second}, std::uint32_t(s.positions.size()));
      if (inserted) s.positions.push_back(0.5 * (s.positions[a] + s.positions[b]));
      return it->second;
    };
    std::vector<Triangle> next;
    for (const auto& [a, b, c] : s.triangles) {
      const std::uint32_t ab = m(a, b), bc = m(b, c), ca = m(c, a);
      next.insert(next.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    s.triangles = std::move(next);
  }
  std::uint64_t state = 12345;
  auto uniform = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(state >> 11) * 0x1.0p-53 - 0.5;
  };
  const double h = std::sqrt(4 * 3.14159 / double(s.triangles.size()));
  for (auto& p : s.positions) {
    Vec3 q = p.normalized();
    q *= 1.0 + 0.15 * std::sin(5 * q.x()) * std::cos(4 * q.y()) + 0.05 * std::sin(11 * q.z());
    q += 0.35 * h * Vec3(uniform(), uniform(), uniform());
    p = q;
  }
  return build_mesh(s).mesh;
}

BenchInput p1_igea_or_generated() {
  BenchInput in;
  if (const auto dir = shared_data_dir(); dir && std::filesystem::exists(*dir / "igea.ply")) {
    in.mesh = build_mesh(read_mesh(*dir / "igea.ply").soup).mesh;
    in.name = "igea.ply";
  } else {
    in.mesh = generated_scan(268686);
    in.name = "generated";
  }
  const double scale = 2.25 / mean_edge_length(in.mesh);
  for (Vec3& p : in.mesh.positions()) p *= scale;
  return in;
}

}  // namespace evenmesh::bench
