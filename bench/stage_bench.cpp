// One Google Benchmark per stage of the remesher, on the protocol-P1 igea job (igea scaled to a mean edge of
// 2.25, interval [1.2, 1.8]) after 20 warm-up iterations, so each stage sees the mesh it sees in steady
// state (about 250k vertices). Without the developer mesh set a generated 268k-face stand-in is used.
// Threads are the benchmark argument (a task arena per run); read real_time.
//
//   build/bench/stage_bench --benchmark_min_time=0.5
//   build/bench/stage_bench --benchmark_filter='Job'   # whole jobs A (n = 100) and B (n = 10)

#include "bench/support/inputs.h"
#include "engine/core/parallel.h"
#include "engine/geometry/normals.h"
#include "engine/mesh/reorder.h"
#include "engine/remesh/enforce.h"
#include "engine/remesh/postprocess.h"
#include "engine/remesh/projection.h"
#include "engine/remesh/remesh.h"
#include "engine/remesh/stellar.h"
#include "engine/remesh/valence.h"
#include "engine/smooth/tangential.h"
#include "engine/stats/edge_stats.h"

#include <benchmark/benchmark.h>

#include <memory>

namespace evenmesh {
namespace {

constexpr double kEmin = 1.2, kEmax = 1.8;

struct Fixture {
  bench::BenchInput input;
  Mesh warm;                                    // after 20 iterations, before post-processing
  std::unique_ptr<ReferenceSurface> reference;  // of the input mesh

  Fixture() : input(bench::p1_igea_or_generated()) {
    RemeshOptions o;
    o.emin = kEmin;
    o.emax = kEmax;
    o.iterations = 20;
    o.postprocess.enabled = false;
    o.enforce.enabled = false;
    warm = remesh(input.mesh, o).mesh;
    reference = std::make_unique<ReferenceSurface>(input.mesh);  // the input, as with p = 0
  }
};

Fixture& fixture() {
  static Fixture f;  // built on first use, shared by all benchmarks of this process
  return f;
}

template <class Stage>
void run_stage(benchmark::State& state, Stage&& stage) {
  Fixture& f = fixture();
  const int threads = int(state.range(0));
  for (auto _ : state) {
    state.PauseTiming();
    Mesh mesh = f.warm;
    state.ResumeTiming();
    run_with_threads(threads, [&] { stage(mesh); });
    benchmark::DoNotOptimize(mesh.positions().data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(f.warm.num_faces()));
  state.counters["faces"] = double(f.warm.num_faces());
  state.SetLabel(f.input.name);
}

void BM_Stellar(benchmark::State& state) {
  run_stage(state, [](Mesh& m) { stellar_operations(m, kEmin, kEmax, {}, BoundaryMode::kResample); });
}

void BM_ReorderMorton(benchmark::State& state) {
  run_stage(state, [](Mesh& m) { reorder_morton(m); });
}

void BM_Valence(benchmark::State& state) {
  run_stage(state, [](Mesh& m) { correct_valence(m, {}); });
}

void BM_Smoothing(benchmark::State& state) {
  SmoothingScratch scratch;
  run_stage(state, [&](Mesh& m) { tangential_smoothing(m, 2, {}, scratch); });
}

void BM_Projection(benchmark::State& state) {
  std::vector<Vec3> normals;
  compute_vertex_normals(fixture().warm, NormalWeighting::kAngle, normals);
  run_stage(state, [&](Mesh& m) {
    project_to_reference(m, *fixture().reference, normals, {}, BoundaryMode::kResample, kEmax);
  });
}

/// The same projection warm-started from the face each vertex was projected onto before (the remesher's
/// default): the hints come from one cold projection, as they would from the previous iteration.
void BM_ProjectionWarmStart(benchmark::State& state) {
  std::vector<Vec3> normals;
  compute_vertex_normals(fixture().warm, NormalWeighting::kAngle, normals);
  std::vector<FaceId> hints;
  {
    Mesh m = fixture().warm;
    project_to_reference(m, *fixture().reference, normals, {}, BoundaryMode::kResample, kEmax, &hints);
  }
  run_stage(state, [&](Mesh& m) {
    std::vector<FaceId> h = hints;
    project_to_reference(m, *fixture().reference, normals, {}, BoundaryMode::kResample, kEmax, &h);
  });
}

void BM_ReferenceBuild(benchmark::State& state) {
  run_stage(state, [](Mesh& m) { benchmark::DoNotOptimize(ReferenceSurface(m).memory_bytes()); });
}

void BM_PostTangentPass(benchmark::State& state) {
  run_stage(state, [](Mesh& m) { postprocess_pass(m, PostPassKind::kTangent, kEmin, kEmax, {}); });
}

void BM_Enforce(benchmark::State& state) {
  run_stage(state, [](Mesh& m) { enforce_interval(m, *fixture().reference, kEmin, kEmax, {}); });
}

void BM_EdgeStats(benchmark::State& state) {
  run_stage(state, [](Mesh& m) { benchmark::DoNotOptimize(edge_length_stats(m, kEmin, kEmax).bad()); });
}

/// Job A (n = 100) and job B (n = 10) of the parallel-engine issue, remeshing only (no file I/O).
void BM_Job(benchmark::State& state) {
  Fixture& f = fixture();
  RemeshOptions o;
  o.emin = kEmin;
  o.emax = kEmax;
  o.iterations = int(state.range(0));
  o.threads = int(state.range(1));
  std::size_t bad = 0;
  for (auto _ : state) bad = remesh(f.input.mesh, o).stats.o_final;
  state.counters["o_final"] = double(bad);
  state.SetLabel(f.input.name);
}

BENCHMARK(BM_Stellar)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReorderMorton)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Valence)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Smoothing)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Projection)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProjectionWarmStart)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReferenceBuild)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PostTangentPass)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Enforce)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EdgeStats)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Job)->Args({10, 1})->Args({10, 2})->Args({100, 2})->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace
}  // namespace evenmesh

BENCHMARK_MAIN();
