// Benchmarks of engine/geometry/self_intersection: the whole count (broad phase, pair tests, degenerate
// faces) and single-triangle queries of SelfIntersectionIndex, at 1 and 2 threads.
//
// Mesh: bench::generated_scan(1'000'000), an icosphere subdivided 8 times (1,310,720 triangles) with a radial
// bump field and a tangential jitter; closed and free of self-intersections, so every face's candidates are
// its neighbours and the few faces nearby (the common case of a remeshed surface). With the developer mesh
// set present, also igea.ply (268,686 triangles) as it is.
//
// Example: self_intersection_bench --benchmark_min_time=0.5
// Threaded benchmarks use real (wall) time; read real_time, not cpu_time.

#include "bench/support/inputs.h"
#include "engine/core/parallel.h"
#include "engine/geometry/self_intersection.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/mesh/mesh.h"

#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace evenmesh {
namespace {

/// 0: the generated 1.3M-face scan; 1: igea (the generated one again without the developer mesh set).
const Mesh& input(int which) {
  static std::map<int, std::unique_ptr<Mesh>> cache;
  std::unique_ptr<Mesh>& m = cache[which];
  if (!m) {
    const auto dir = bench::shared_data_dir();
    if (which == 1 && dir) {
      m = std::make_unique<Mesh>(build_mesh(read_mesh((*dir / "igea.ply").string()).soup).mesh);
    } else {
      m = std::make_unique<Mesh>(bench::generated_scan(1'000'000));
    }
  }
  return *m;
}

void BM_FindSelfIntersections(benchmark::State& state) {
  const Mesh& mesh = input(int(state.range(0)));
  const int threads = int(state.range(1));
  SelfIntersectionOptions options;
  options.max_listed_pairs = 0;
  std::uint64_t count = 0;
  for (auto _ : state) {
    count = run_with_threads(threads, [&] { return find_self_intersections(mesh, options).count(); });
    benchmark::DoNotOptimize(count);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(mesh.num_faces()));
  state.counters["faces"] = double(mesh.num_faces());
  state.counters["self_intersections"] = double(count);
}

/// One thread, 2^16 queries: every 16th face of the mesh asked again with its own vertex ids and itself
/// ignored (the check a remesher makes for a triangle it is about to create), after building the index once.
void BM_IndexQueries(benchmark::State& state) {
  const Mesh& mesh = input(int(state.range(0)));
  static std::map<int, std::unique_ptr<SelfIntersectionIndex>> indexes;
  std::unique_ptr<SelfIntersectionIndex>& index = indexes[int(state.range(0))];
  if (!index) index = std::make_unique<SelfIntersectionIndex>(mesh);
  constexpr std::uint32_t kQueries = 1u << 16;
  std::size_t hits = 0;
  for (auto _ : state) {
    for (std::uint32_t q = 0; q < kQueries; ++q) {
      const FaceId f((q * 16u) % mesh.face_capacity());
      std::array<Vec3, 3> corners;
      std::array<VertexId, 3> ids;
      for (int k = 0; k < 3; ++k) {
        ids[k] = mesh.face_vertex(f, k);
        corners[k] = mesh.position(ids[k]);
      }
      const FaceId ignored[] = {f};
      hits += index->intersects(corners, ids, ignored);
    }
  }
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(std::int64_t(state.iterations()) * kQueries);
  state.counters["index_MiB"] = double(index->memory_bytes()) / (1024.0 * 1024.0);
}

BENCHMARK(BM_FindSelfIntersections)
    ->ArgNames({"mesh", "threads"})
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_IndexQueries)->ArgNames({"mesh"})->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace evenmesh

BENCHMARK_MAIN();
