// The whole method on real meshes: the interval contract, topology, determinism, errors, cancellation.
#include "engine/core/process_memory.h"
#include "engine/remesh/remesh.h"

#include "engine/core/error.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/topology.h"
#include "engine/stats/edge_stats.h"
#include "engine/stats/quality.h"
#include "tests/support/check.h"
#include "tests/support/files.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace evenmesh {
namespace {

Mesh load(const char* name) { return build_mesh(read_mesh(test::data_dir() / name).soup).mesh; }

/// emin = 0.8 L, emax = 1.2 L with L = fraction of the bounding-box diagonal.
RemeshOptions interval_of(const Mesh& mesh, double fraction) {
  const double l = fraction * test::bbox_diagonal(mesh);
  RemeshOptions o;
  o.emin = 0.8 * l;
  o.emax = 1.2 * l;
  return o;
}

TEST(Remesh, RealClosedMeshMeetsTheIntervalAndKeepsItsGenus) {
  const Mesh input = load("fertility.off");
  RemeshOptions options = interval_of(input, 0.01);
  options.iterations = 30;
  const RemeshResult r = remesh(input, options);
  ASSERT_MESH_VALID(r.mesh);
  EXPECT_FALSE(r.mesh.has_garbage());
  const EdgeLengthStats s = edge_length_stats(r.mesh, options.emin, options.emax);
  EXPECT_EQ(s.bad(), 0u) << "o_iter " << r.stats.o_iter << " o_cpp " << r.stats.o_cpp << " o_enforce "
                         << r.stats.o_enforce;
  EXPECT_EQ(r.stats.o_final, s.bad());
  EXPECT_GE(s.min, options.emin);
  EXPECT_LE(s.max, options.emax);
  EXPECT_EQ(summarize_topology(r.mesh).genus, 4);
  EXPECT_EQ(r.stats.log.size(), 30u);
  EXPECT_GE(r.stats.best_iteration, 1);
  EXPECT_LE(r.stats.o_cpp, r.stats.o_iter);
}

// BestMesh::kRecompute keeps no copy of the best iteration; when a later one was worse it runs the
// iterations up to the best again. fertility at 0.8-1.2 of the mean edge, n = 25, p = 5: the best is
// iteration 21 (measured), so the replay path is taken, through a reference replacement. Both ways of
// calling remesh() (borrowed input, taken-over input) must give the snapshot mode's mesh exactly.
TEST(Remesh, RecomputingTheBestIterationGivesTheSnapshotModesMesh) {
  const Mesh input = load("fertility.off");
  const double mean = mean_edge_length(input);
  RemeshOptions options;
  options.emin = 0.8 * mean;
  options.emax = 1.2 * mean;
  options.iterations = 25;
  options.relax_period = 5;
  options.best_mesh = BestMesh::kSnapshot;
  const RemeshResult kept = remesh(input, options);
  ASSERT_GT(kept.stats.best_iteration, 0);
  ASSERT_LT(kept.stats.best_iteration, options.iterations) << "the case no longer takes the replay path";
  EXPECT_EQ(kept.stats.replayed_iterations, 0);

  options.best_mesh = BestMesh::kRecompute;
  const auto same = [&](const RemeshResult& r) {
    EXPECT_EQ(r.stats.best_iteration, kept.stats.best_iteration);
    EXPECT_EQ(r.stats.replayed_iterations, kept.stats.best_iteration);
    EXPECT_EQ(r.stats.o_iter, kept.stats.o_iter);
    EXPECT_EQ(r.stats.o_final, kept.stats.o_final);
    EXPECT_TRUE(std::ranges::equal(r.mesh.corner_vertices(), kept.mesh.corner_vertices()));
    EXPECT_TRUE(std::ranges::equal(r.mesh.positions(), kept.mesh.positions()));
    EXPECT_MESH_VALID(r.mesh);
  };
  same(remesh(input, options));
  Mesh copy = input;
  same(remesh(std::move(copy), options));
}

TEST(Remesh, BoundaryLoopsSurvive) {
  const Mesh input = load("camelhead.off");
  RemeshOptions options = interval_of(input, 0.01);
  options.iterations = 30;
  const RemeshResult r = remesh(input, options);
  ASSERT_MESH_VALID(r.mesh);
  const TopologySummary t = summarize_topology(r.mesh);
  EXPECT_EQ(t.boundary_loops, 1u);
  EXPECT_EQ(t.genus, 0);
  EXPECT_EQ(r.stats.o_final, edge_length_stats(r.mesh, options.emin, options.emax).bad());
}

using test::file_text;
using test::same_mesh;

TEST(Remesh, IdenticalOutputForAnyThreadCount) {
  // The bundled bunny scan: boundaries, all stages including the enforcement at work.
  const Mesh input = load("bunny.ply");
  RemeshOptions options = interval_of(input, 0.012);
  options.iterations = 12;
  options.threads = 1;
  const RemeshResult one = remesh(input, options);
  EXPECT_GT(one.stats.enforce.rounds, 0) << "the test should reach the enforcement";
  const test::ScratchDir dir;
  write_mesh(dir / "t1.ply", to_soup(one.mesh));
  const std::string reference = file_text(dir / "t1.ply");
  ASSERT_GT(reference.size(), 1000u);
  for (int threads : {2, 3}) {  // 9 threads on 2 cores: cli_remesh_more_threads_than_cores_gives_the_same_mesh
    options.threads = threads;
    const RemeshResult other = remesh(input, options);
    const std::filesystem::path file = dir / ("t" + std::to_string(threads) + ".ply");
    write_mesh(file, to_soup(other.mesh));
    EXPECT_EQ(file_text(file), reference) << "the output file differs with " << threads << " threads";
    EXPECT_TRUE(same_mesh(one.mesh, other.mesh)) << threads << " threads";
  }
}

TEST(Remesh, ConsumingTheInputGivesTheSameOutput) {
  // p = 3 < n: the reference is replaced, so the enforcement works on the input rebuilt from its snapshot.
  const Mesh input = load("fertility.off");
  const double mean = edge_length_stats(input, 0, 1e300).mean;
  RemeshOptions options;
  options.emin = 0.8 * mean;
  options.emax = 1.2 * mean;
  options.iterations = 7;
  options.relax_period = 3;
  const RemeshResult borrowed = remesh(input, options);
  options.keep_input = true;
  Mesh consumed = input;
  const RemeshResult moved = remesh(std::move(consumed), options);
  ASSERT_MESH_VALID(moved.mesh);
  EXPECT_GT(borrowed.stats.enforce.rounds, 0) << "the test should reach the enforcement";
  EXPECT_TRUE(same_mesh(borrowed.mesh, moved.mesh));
  EXPECT_EQ(borrowed.stats.o_final, moved.stats.o_final);
  // keep_input hands the input back, compacted, as it was.
  EXPECT_TRUE(borrowed.input.empty());
  EXPECT_TRUE(same_mesh(input, moved.input.restore()));
}

TEST(Remesh, AnEarlierBestIterationIsRestoredFromItsSnapshot) {
  // Every edge of the input is inside a wide interval: no iteration can have strictly fewer bad edges, so
  // with the input as the initial best the result is the input itself, brought back from its snapshot
  // after the iterations changed the working mesh.
  const Mesh input = test::make_mesh(test::icosphere(3));
  const double mean = edge_length_stats(input, 0, 1e300).mean;
  RemeshOptions options;
  options.emin = 0.4 * mean;
  options.emax = 2.5 * mean;
  options.iterations = 3;
  options.initial_best = InitialBest::kInput;
  options.fit.enabled = false;  // the fit would move the input's vertices off its flat faces
  ASSERT_EQ(edge_length_stats(input, options.emin, options.emax).bad(), 0u);
  const RemeshResult r = remesh(input, options);
  ASSERT_MESH_VALID(r.mesh);
  EXPECT_EQ(r.stats.best_iteration, 0);
  ASSERT_EQ(r.stats.log.size(), 3u);
  EXPECT_TRUE(same_mesh(input, r.mesh));
  // ... while the iterations did change the mesh (what the last iteration would have given).
  options.initial_best = InitialBest::kNone;
  const RemeshResult last = remesh(input, options);
  EXPECT_EQ(last.stats.best_iteration, 1);
  EXPECT_FALSE(same_mesh(input, last.mesh));
}

TEST(Remesh, InvalidParametersAreRefusedBeforeAnyWork) {
  const Mesh input = test::make_mesh(test::icosphere(1));
  auto expect_refused = [&](auto change, const char* what) {
    RemeshOptions o;
    o.emin = 0.1;
    o.emax = 0.2;
    change(o);
    EXPECT_THROW(remesh(input, o), InputError) << what;
  };
  expect_refused([](RemeshOptions& o) { o.emin = 0; }, "emin = 0");
  expect_refused([](RemeshOptions& o) { o.emin = -1; }, "emin < 0");
  expect_refused([](RemeshOptions& o) { o.emax = 0.1; }, "emax = emin");
  expect_refused([](RemeshOptions& o) { o.emax = std::nan(""); }, "NaN");
  expect_refused([](RemeshOptions& o) { o.emin = INFINITY; }, "inf");
  expect_refused([](RemeshOptions& o) { o.rings = 0; }, "k = 0");
  expect_refused([](RemeshOptions& o) { o.rings = kMaxRings + 1; }, "k past its limit");
  expect_refused([](RemeshOptions& o) { o.postprocess.star_rings = kMaxRings + 1; }, "post rings past the limit");
  expect_refused([](RemeshOptions& o) { o.vertex_budget_factor = 0.5; }, "vertex budget factor < 1");
  expect_refused([](RemeshOptions& o) { o.iterations = -1; }, "n < 0");
  expect_refused([](RemeshOptions& o) { o.relax_period = -2; }, "p < 0");
  expect_refused([](RemeshOptions& o) { o.smoothing.lambda = 1.5; }, "lambda > 1");
  expect_refused(
      [](RemeshOptions& o) {
        o.smoothing.fold_damping_start = 60;
        o.smoothing.fold_damping_end = 40;
      },
      "fold damping end < start");
  expect_refused([](RemeshOptions& o) { o.smoothing.fold_damping_start = std::nan(""); }, "fold damping NaN");
  expect_refused([](RemeshOptions& o) { o.fold_guard_angle = -1; }, "fold guard angle < 0");
  expect_refused([](RemeshOptions& o) { o.valence.max_turn_deg = 181; }, "flip fold guard > 180");
  expect_refused([](RemeshOptions& o) { o.stellar.collapse_max_turn_deg = std::nan(""); }, "collapse fold guard NaN");
  try {
    RemeshOptions o;
    o.emin = 0.3;
    o.emax = 0.2;
    (void)remesh(input, o);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("emax must be greater than emin"), std::string::npos) << e.what();
  }
}

// Coordinates near 1e300: every length and area squared overflows, so the input is refused with a message
// that names the coordinates, not an estimate of -9e18 faces.
TEST(Remesh, CoordinatesTooLargeForDoublesAreRefused) {
  TriangleSoup soup = test::icosphere(1);
  for (Vec3& p : soup.positions) p *= 1e300;
  const Mesh input = test::make_mesh(soup);
  RemeshOptions o;
  o.emin = 1e299;
  o.emax = 2e299;
  try {
    (void)remesh(input, o);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("coordinates are too large"), std::string::npos) << e.what();
  }
}

// A run that needs more vertices than its budget stops at the first stage boundary past it, naming the
// stage, and returns nothing: the interval asks for about 4,500 vertices on this sphere of 42 (the
// intermediate interval reaches 500 within a few iterations).
TEST(Remesh, TheVertexBudgetStopsTheRunAtTheStageThatCrossesIt) {
  const Mesh input = test::make_mesh(test::icosphere(1));
  RemeshOptions o;
  o.emin = 0.05;
  o.emax = 0.08;
  o.max_vertices = 500;
  try {
    (void)remesh(input, o);
    ADD_FAILURE() << "the run ended inside its budget";
  } catch (const BudgetExceeded& e) {
    EXPECT_EQ(e.kind, BudgetExceeded::Kind::kVertices);
    EXPECT_EQ(e.stage, "stellar");  // the only stage that adds vertices
    EXPECT_GE(e.iteration, 1);
    EXPECT_GT(e.value, 500u);
    EXPECT_EQ(e.limit, 500u);
    EXPECT_NE(std::string(e.what()).find("vertices after the stellar stage of iteration"), std::string::npos)
        << e.what();
  }
}

// The automatic budget is vertex_budget_factor times the densest mesh the interval allows, so that a run
// that settles never comes near it.
TEST(Remesh, TheAutomaticVertexBudgetLeavesRoomForTheRun) {
  const Mesh input = test::make_mesh(test::icosphere(1));
  RemeshOptions o;
  o.emin = 0.2;
  o.emax = 0.3;
  o.iterations = 5;
  const RemeshResult r = remesh(input, o);
  const double densest = surface_area(input) / (std::sqrt(3.0) / 2 * o.emin * o.emin);
  EXPECT_EQ(r.stats.vertex_budget, std::size_t(o.vertex_budget_factor * densest));
  for (const IterationRecord& rec : r.stats.log) EXPECT_LT(rec.vertices * 4, r.stats.vertex_budget);
}

// A memory budget below what the process already holds stops the run at its first stage.
TEST(Remesh, TheMemoryBudgetStopsTheRun) {
  if (resident_bytes() == 0) GTEST_SKIP() << "this system does not report resident memory";
  const Mesh input = test::make_mesh(test::icosphere(1));
  RemeshOptions o;
  o.emin = 0.05;
  o.emax = 0.08;
  o.max_memory_bytes = 1 << 20;
  try {
    (void)remesh(input, o);
    ADD_FAILURE() << "the run ended inside a 1 MiB budget";
  } catch (const BudgetExceeded& e) {
    EXPECT_EQ(e.kind, BudgetExceeded::Kind::kMemory);
    EXPECT_EQ(e.stage, "setup");
    EXPECT_GT(e.value, e.limit);
  }
}

TEST(Remesh, TheCallbackCancels) {
  const Mesh input = test::make_mesh(test::icosphere(3));
  RemeshOptions options;
  options.emin = 0.05;
  options.emax = 0.08;
  int calls = 0, last_iteration = 0;
  EXPECT_THROW(remesh(input, options,
                      [&](const ProgressEvent& e) {
                        ++calls;
                        last_iteration = e.iteration;
                        return e.iteration < 2;
                      }),
               Cancelled);
  EXPECT_EQ(last_iteration, 2);
  EXPECT_GT(calls, 2);
}

// The post-processing and the enforcement report heartbeats from inside (between colour classes and
// rounds), so a caller sees progress and can cancel there instead of waiting for the stage to end.
TEST(Remesh, PostProcessingReportsHeartbeatsAndCancelsInside) {
  const Mesh input = test::make_mesh(test::icosphere(1));
  RemeshOptions options;
  options.emin = 0.2;
  options.emax = 0.32;
  options.iterations = 0;  // every edge of the input is outside: long passes
  std::vector<ProgressEvent> events;
  (void)remesh(input, options, [&](const ProgressEvent& e) {
    events.push_back(e);
    return true;
  });
  const auto heartbeats =
      std::count_if(events.begin(), events.end(), [](const ProgressEvent& e) { return e.in_progress; });
  EXPECT_GT(heartbeats, 2);
  for (const ProgressEvent& e : events) {
    if (!e.in_progress) continue;
    EXPECT_TRUE(e.stage == Stage::kPostConstrained || e.stage == Stage::kEnforce || e.stage == Stage::kPostFree ||
                e.stage == Stage::kFit);
    EXPECT_GE(e.fraction, 0.95);
  }

  Stage cancelled_in = Stage::kDone;
  bool finished_a_pass = false;
  EXPECT_THROW(remesh(input, options,
                      [&](const ProgressEvent& e) {
                        if (e.stage == Stage::kPostConstrained && !e.in_progress) finished_a_pass = true;
                        if (!e.in_progress) return true;
                        cancelled_in = e.stage;
                        return false;
                      }),
               Cancelled);
  EXPECT_EQ(cancelled_in, Stage::kPostConstrained);
  EXPECT_FALSE(finished_a_pass);  // stopped inside the first pass, not at its end
}

// The enforcement's heartbeats say which round is under way and what the round before left: on a mesh far
// from the interval a round takes minutes, and a log must show that the rounds go on.
TEST(Remesh, TheEnforcementsHeartbeatsCountItsRounds) {
  const Mesh input = test::make_mesh(test::icosphere(1));
  RemeshOptions options;
  options.emin = 0.2;
  options.emax = 0.32;
  options.iterations = 0;
  std::vector<ProgressEvent> rounds;
  const RemeshResult result = remesh(input, options, [&](const ProgressEvent& e) {
    if (e.stage == Stage::kEnforce && e.in_progress) rounds.push_back(e);
    if (e.stage != Stage::kEnforce) {
      EXPECT_EQ(e.round, 0);
    }
    return true;
  });
  ASSERT_FALSE(rounds.empty());
  EXPECT_EQ(rounds.front().round, 1);
  EXPECT_EQ(rounds.front().bad_edges, result.stats.o_cpp);  // round 1 starts from what the tangent pass left
  int last = 0;
  for (const ProgressEvent& e : rounds) {
    // Within one enforcement run the rounds count up by one (heartbeats inside a round repeat its number);
    // a later run (a retry, the free mode) starts again at 1.
    EXPECT_TRUE(e.round == last || e.round == last + 1 || e.round == 1) << e.round << " after " << last;
    EXPECT_GT(e.bad_edges, 0u);  // a round runs only while edges are left outside
    last = e.round;
  }
  const auto by_round = [](const ProgressEvent& a, const ProgressEvent& b) { return a.round < b.round; };
  EXPECT_GT(std::max_element(rounds.begin(), rounds.end(), by_round)->round, 1);
  EXPECT_EQ(result.stats.o_final, 0u);
}

// Too few iterations for a coarse input: the iterations go on while the mesh is still refining
// (RemeshOptions::max_extra_iterations), and what they give is what asking for that many would give.
TEST(Remesh, ATooShortRunGoesOnWhileTheMeshIsRefining) {
  const Mesh input = test::make_mesh(test::icosphere(1));  // edges about 0.55
  RemeshOptions options;
  options.emin = 0.16;
  options.emax = 0.24;
  options.iterations = 2;
  const RemeshResult extended = remesh(input, options);
  const int extra = extended.stats.extra_iterations;
  EXPECT_GT(extra, 0);
  EXPECT_LE(extra, options.max_extra_iterations);
  EXPECT_EQ(extended.stats.log.size(), std::size_t(options.iterations + extra));
  EXPECT_EQ(extended.stats.o_final, 0u);
  // The first iterations leave most edges outside: each one up to the last ran because of it.
  const EdgeLengthStats& second = extended.stats.log[1].lengths;
  EXPECT_GE(4 * second.bad(), second.edges);

  RemeshOptions exact = options;
  exact.iterations = options.iterations + extra;
  exact.max_extra_iterations = 0;
  const RemeshResult asked = remesh(input, exact);
  EXPECT_EQ(asked.stats.extra_iterations, 0);
  EXPECT_EQ(asked.stats.best_iteration, extended.stats.best_iteration);
  ASSERT_EQ(asked.mesh.num_vertices(), extended.mesh.num_vertices());
  EXPECT_TRUE(std::equal(asked.mesh.positions().begin(), asked.mesh.positions().end(),
                         extended.mesh.positions().begin()));

  RemeshOptions capped = options;
  capped.max_extra_iterations = 1;
  const RemeshResult one = remesh(input, capped);
  EXPECT_EQ(one.stats.extra_iterations, 1);
  EXPECT_EQ(one.stats.log.size(), std::size_t(options.iterations + 1));

  capped.max_extra_iterations = 0;
  const RemeshResult none = remesh(input, capped);
  EXPECT_EQ(none.stats.extra_iterations, 0);
  EXPECT_EQ(none.stats.log.size(), std::size_t(options.iterations));
}

TEST(Remesh, ZeroIterationsPostProcessesTheInput) {
  const Mesh input = test::make_mesh(test::icosphere(2));  // edges about 0.3
  RemeshOptions options;
  options.emin = 0.27;
  options.emax = 0.34;
  options.iterations = 0;
  const RemeshResult r = remesh(input, options);
  EXPECT_TRUE(r.stats.log.empty());
  EXPECT_EQ(r.stats.best_iteration, 0);
  ASSERT_MESH_VALID(r.mesh);
}

}  // namespace
}  // namespace evenmesh
