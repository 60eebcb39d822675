#pragma once
// Inputs of the benchmarks: real scans from the folder EVENMESH_BENCH_DATA names (a mesh set outside the
// repository, for models data/ does not bundle such as igea), generated meshes otherwise, so every
// benchmark runs from a plain clone.

#include "engine/mesh/mesh.h"

#include <filesystem>
#include <optional>
#include <string>

namespace evenmesh::bench {

/// The folder of the developer mesh set, if found.
std::optional<std::filesystem::path> shared_data_dir();

/// A bumpy, irregular sphere-like closed mesh with about `faces` triangles (stand-in for a scan).
Mesh generated_scan(std::size_t faces);

struct BenchInput {
  Mesh mesh;
  std::string name;  ///< file name or "generated"
};

/// igea.ply scaled so its mean edge is 2.25 (protocol P1), or a generated stand-in scaled the same way.
BenchInput p1_igea_or_generated();

}  // namespace evenmesh::bench
