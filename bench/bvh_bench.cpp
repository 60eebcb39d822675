// Benchmarks of TriangleBvh: build time, closest-point queries in random order versus Morton-sorted batches,
// and hinted versus unhinted queries, at 1 and 2 threads.
//
// Meshes: class-I geodesic icospheres of frequency n (20·n² triangles): n = 64 gives 81,920 triangles,
// n = 224 gives 1,003,520. Queries: 2^18 per iteration.
//   shell: random directions at radius U[0.9, 1.1] (mean distance 0.05, as the Hausdorff sampling queries)
//   near:  random directions at radius 1 + U[-0.002, 0.002] (a remeshed surface being projected back)
// Hints: the face found for the query point moved by a quarter of the mean edge length in a random
// direction (a vertex that moved a little since its last projection).
//
// Example: bvh_bench --benchmark_min_time=0.05
// Threaded benchmarks use real (wall) time; read real_time, not cpu_time.

#include "engine/core/parallel.h"
#include "engine/geometry/bvh.h"
#include "engine/mesh/soup.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <span>
#include <utility>
#include <vector>

namespace evenmesh {
namespace {

constexpr std::size_t kQueries = std::size_t(1) << 18;

/// Class-I geodesic sphere: every icosahedron face cut into n² triangles, vertices pushed to the unit sphere.
TriangleSoup geodesic_sphere(int n) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const std::vector<Vec3> corners = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                     {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  const std::vector<Triangle> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  TriangleSoup s;
  s.positions = corners;
  // Vertices along each icosahedron edge, from its smaller to its larger corner (n + 1 entries).
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edges;
  auto edge_vertex = [&](std::uint32_t a, std::uint32_t b, int k) {
    const auto key = std::minmax(a, b);
    std::vector<std::uint32_t>& run = edges[{key.first, key.second}];
    if (run.empty()) {
      run.push_back(key.first);
      for (int i = 1; i < n; ++i) {
        run.push_back(std::uint32_t(s.positions.size()));
        s.positions.push_back(corners[key.first] + (corners[key.second] - corners[key.first]) * (double(i) / n));
      }
      run.push_back(key.second);
    }
    return a == key.first ? run[std::size_t(k)] : run[std::size_t(n - k)];
  };
  std::vector<std::uint32_t> local;
  for (const auto& [a, b, c] : faces) {
    // local[(j * (n + 1)) + i] is the vertex at a + (b - a)·i/n + (c - a)·j/n, i + j <= n.
    local.assign(std::size_t((n + 1) * (n + 1)), kInvalidIndex);
    auto at = [&](int i, int j) -> std::uint32_t& { return local[std::size_t(j * (n + 1) + i)]; };
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i + j <= n; ++i) {
        if (j == 0) {
          at(i, j) = edge_vertex(a, b, i);
        } else if (i == 0) {
          at(i, j) = edge_vertex(a, c, j);
        } else if (i + j == n) {
          at(i, j) = edge_vertex(b, c, j);
        } else {
          at(i, j) = std::uint32_t(s.positions.size());
          s.positions.push_back(corners[a] + (corners[b] - corners[a]) * (double(i) / n) +
                                (corners[c] - corners[a]) * (double(j) / n));
        }
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i + j < n; ++i) {
        s.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j + 1 < n) s.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  for (Vec3& p : s.positions) p.normalize();
  return s;
}

Vec3 random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  while (true) {
    const Vec3 d(g(rng), g(rng), g(rng));
    if (d.norm() > 1e-6) return d.normalized();
  }
}

struct Fixture {
  TriangleSoup mesh;
  std::unique_ptr<TriangleBvh> bvh;
  std::vector<Vec3> shell, near;
  std::vector<FaceId> shell_hints, near_hints;
};

std::vector<FaceId> make_hints(const TriangleBvh& bvh, const std::vector<Vec3>& queries, double step,
                               std::mt19937_64& rng) {
  std::vector<Vec3> moved(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) moved[i] = queries[i] + random_direction(rng) * step;
  std::vector<ClosestHit> hits(queries.size());
  bvh.closest_points(moved, hits);
  std::vector<FaceId> hints(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) hints[i] = hits[i].face;
  return hints;
}

const Fixture& fixture(int n) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  std::unique_ptr<Fixture>& f = cache[n];
  if (f) return *f;
  f = std::make_unique<Fixture>();
  f->mesh = geodesic_sphere(n);
  f->bvh = std::make_unique<TriangleBvh>(f->mesh.positions, f->mesh.triangles);
  std::mt19937_64 rng(20240601u + std::uint64_t(n));
  std::uniform_real_distribution<double> shell(0.9, 1.1), near(-0.002, 0.002);
  for (std::size_t i = 0; i < kQueries; ++i) f->shell.push_back(random_direction(rng) * shell(rng));
  for (std::size_t i = 0; i < kQueries; ++i) f->near.push_back(random_direction(rng) * (1.0 + near(rng)));
  const double area = 4 * std::numbers::pi / double(f->mesh.triangles.size());
  const double edge = std::sqrt(4 * area / std::sqrt(3.0));
  f->shell_hints = make_hints(*f->bvh, f->shell, 0.25 * edge, rng);
  f->near_hints = make_hints(*f->bvh, f->near, 0.25 * edge, rng);
  return *f;
}

void BM_Build(benchmark::State& state) {
  const Fixture& f = fixture(int(state.range(0)));
  const int threads = int(state.range(1));
  EmbreeMemory memory;
  std::size_t ours = 0;
  for (auto _ : state) {
    run_with_threads(threads, [&] {
      const TriangleBvh bvh(f.mesh.positions, f.mesh.triangles);
      memory = bvh.embree_memory();
      ours = bvh.memory_bytes();
      benchmark::DoNotOptimize(&bvh);
    });
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(f.mesh.triangles.size()));
  state.counters["triangles"] = double(f.mesh.triangles.size());
  state.counters["embree_MB"] = double(memory.current_bytes) / 1e6;
  state.counters["embree_peak_MB"] = double(memory.peak_bytes) / 1e6;
  state.counters["ours_MB"] = double(ours) / 1e6;
}

/// Device + empty scene: the fixed cost of any TriangleBvh.
void BM_BuildEmpty(benchmark::State& state) {
  const std::vector<Vec3> positions;
  for (auto _ : state) {
    const TriangleBvh bvh(positions, std::span<const Triangle>());
    benchmark::DoNotOptimize(&bvh);
  }
}

/// One thread, single queries in the (random) generation order; range(1): 1 = hinted.
void BM_SingleRandom(benchmark::State& state, bool near) {
  const Fixture& f = fixture(int(state.range(0)));
  const bool hinted = state.range(1) != 0;
  const std::vector<Vec3>& q = near ? f.near : f.shell;
  const std::vector<FaceId>& hints = near ? f.near_hints : f.shell_hints;
  double sum = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < q.size(); ++i)
      sum += hinted ? f.bvh->closest_point(q[i], hints[i]).distance : f.bvh->closest_point(q[i]).distance;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(q.size()));
}

/// Morton-sorted parallel batch; range(1): threads, range(2): 1 = hinted.
void BM_Batch(benchmark::State& state, bool near) {
  const Fixture& f = fixture(int(state.range(0)));
  const int threads = int(state.range(1));
  const bool hinted = state.range(2) != 0;
  const std::vector<Vec3>& q = near ? f.near : f.shell;
  const std::vector<FaceId>& hints = near ? f.near_hints : f.shell_hints;
  std::vector<ClosestHit> out(q.size());
  for (auto _ : state) {
    run_with_threads(threads, [&] {
      f.bvh->closest_points(q, out, hinted ? std::span<const FaceId>(hints) : std::span<const FaceId>());
    });
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(q.size()));
}

/// One thread, the projection's normal rays: from each point near the sphere along its radial direction, both
/// ways, bounded by 0.01 (a few edge lengths), in the (random) generation order.
void BM_NearNormalRays(benchmark::State& state) {
  const Fixture& f = fixture(int(state.range(0)));
  std::size_t hits = 0;
  for (auto _ : state) {
    for (const Vec3& p : f.near) {
      const Vec3 n = p.normalized();
      hits += f.bvh->intersect(p, n, 0.0, 0.01).has_value();
      hits += f.bvh->intersect(p, -n, 0.0, 0.01).has_value();
    }
  }
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(2 * f.near.size()));
  state.counters["hit_fraction"] = double(hits) / double(2 * f.near.size() * state.iterations());
}

void BM_ShellSingleRandom(benchmark::State& state) { BM_SingleRandom(state, false); }
void BM_NearSingleRandom(benchmark::State& state) { BM_SingleRandom(state, true); }
void BM_ShellBatchMorton(benchmark::State& state) { BM_Batch(state, false); }
void BM_NearBatchMorton(benchmark::State& state) { BM_Batch(state, true); }

BENCHMARK(BM_BuildEmpty)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Build)
    ->ArgNames({"n", "threads"})
    ->Args({64, 1})
    ->Args({64, 2})
    ->Args({224, 1})
    ->Args({224, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ShellSingleRandom)
    ->ArgNames({"n", "hinted"})
    ->ArgsProduct({{64, 224}, {0, 1}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellBatchMorton)
    ->ArgNames({"n", "threads", "hinted"})
    ->ArgsProduct({{64, 224}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_NearSingleRandom)
    ->ArgNames({"n", "hinted"})
    ->ArgsProduct({{64, 224}, {0, 1}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NearBatchMorton)
    ->ArgNames({"n", "threads", "hinted"})
    ->ArgsProduct({{64, 224}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_NearNormalRays)->ArgNames({"n"})->Arg(64)->Arg(224)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace evenmesh

BENCHMARK_MAIN();
