// Mesh file reading and writing on a generated torus of 1,000,000 triangles (500,000 vertices).
// The files are written once into a temporary folder, which is removed at the end.
//
//   io_bench --benchmark_min_time=0.5
//
// Bytes per second are file bytes; items per second are triangles.

#include "engine/io/mesh_io.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using evenmesh::TriangleSoup;

/// A closed torus with nu * nv vertices and 2 * nu * nv triangles.
TriangleSoup torus(int nu, int nv) {
  TriangleSoup s;
  s.positions.reserve(static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv));
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
      s.positions.emplace_back((2.0 + 0.7 * std::cos(v)) * std::cos(u), (2.0 + 0.7 * std::cos(v)) * std::sin(u),
                               0.7 * std::sin(v));
    }
  auto id = [nu, nv](int i, int j) { return static_cast<std::uint32_t>(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return s;
}

std::vector<std::byte> file_bytes(const fs::path& path) {
  std::vector<std::byte> bytes(fs::file_size(path));
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr || std::fread(bytes.data(), 1, bytes.size(), f) != bytes.size()) bytes.clear();
  if (f != nullptr) std::fclose(f);
  return bytes;
}

void count(benchmark::State& state, std::uintmax_t bytes, std::size_t triangles) {
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(bytes));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(triangles));
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  const TriangleSoup soup = torus(1000, 500);
  const fs::path dir = fs::temp_directory_path() / ("evenmesh-io-bench-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path ply = dir / "torus.ply", ply_ascii = dir / "torus-ascii.ply", obj = dir / "torus.obj",
                 off = dir / "torus.off", stl = dir / "torus.stl";
  evenmesh::write_mesh(ply, soup);
  evenmesh::write_mesh(obj, soup);
  evenmesh::write_mesh(off, soup);
  evenmesh::write_mesh(stl, soup);
  evenmesh::WriteOptions ascii;
  ascii.binary = false;
  evenmesh::write_mesh(ply_ascii, soup, ascii);
  const std::size_t nt = soup.triangles.size();

  for (const auto& [name, path] : std::vector<std::pair<std::string, fs::path>>{{"read_mesh/ply_binary", ply},
                                                                                {"read_mesh/ply_ascii", ply_ascii},
                                                                                {"read_mesh/obj", obj},
                                                                                {"read_mesh/off", off},
                                                                                {"read_mesh/stl_binary", stl}}) {
    benchmark::RegisterBenchmark(name.c_str(),
                                 [path = path, nt](benchmark::State& state) {
                                   for (auto _ : state) {
                                     const evenmesh::ReadResult r = evenmesh::read_mesh(path);
                                     benchmark::DoNotOptimize(r.soup.triangles.data());
                                   }
                                   count(state, fs::file_size(path), nt);
                                 })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }

  // Parsing alone, without the file read.
  const std::vector<std::byte> ply_bytes = file_bytes(ply);
  benchmark::RegisterBenchmark("read_mesh_from_memory/ply_binary",
                               [&](benchmark::State& state) {
                                 for (auto _ : state) {
                                   const evenmesh::ReadResult r = evenmesh::read_mesh_from_memory(
                                       ply_bytes, evenmesh::MeshFormat::kPly, "torus.ply");
                                   benchmark::DoNotOptimize(r.soup.triangles.data());
                                 }
                                 count(state, ply_bytes.size(), nt);
                               })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();

  for (const auto& [name, file] : std::vector<std::pair<std::string, std::string>>{
           {"write_mesh/ply_binary", "out.ply"}, {"write_mesh/obj", "out.obj"}, {"write_mesh/stl_binary", "out.stl"}}) {
    const fs::path path = dir / file;
    benchmark::RegisterBenchmark(name.c_str(),
                                 [path, &soup, nt](benchmark::State& state) {
                                   for (auto _ : state) evenmesh::write_mesh(path, soup);
                                   count(state, fs::file_size(path), nt);
                                 })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }

  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  fs::remove_all(dir);
  return 0;
}
