#pragma once
// User-given features for the remesh command: feature edges and corners from files (--features, --corners)
// or from the input file itself (OBJ `l` lines, a PLY `edge` element), as RemeshOptions::features takes them.

#include "engine/mesh/mesh.h"
#include "engine/remesh/features.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace evenmesh::cli {

/// Reads whitespace-separated vertex indices (0-based, in the input file's vertex order; `#` starts a
/// comment) from `path`, `per_entry` per line: 2 for an edge list, 1 for a corner list. Throws InputError
/// naming the file and line for anything else.
std::vector<std::array<std::uint32_t, 2>> read_index_file(const std::filesystem::path& path, int per_entry);

/// Adds `edges` (pairs of input-file vertex indices; `vertex_map` maps them to mesh vertices, as
/// BuildResult::vertex_map does) to features.edges. Throws InputError naming `what` and the pair when an
/// index is out of range or the two vertices share no edge of `mesh`.
void add_feature_edges(FeatureOptions& features, const Mesh& mesh, std::span<const std::uint32_t> vertex_map,
                       std::span<const std::array<std::uint32_t, 2>> edges, const std::string& what);

/// Adds the given input-file vertices (the first entry of each) to features.corners, which the remesh
/// keeps in place.
void add_corners(FeatureOptions& features, std::span<const std::uint32_t> vertex_map,
                 std::span<const std::array<std::uint32_t, 2>> corners, const std::string& what);

}  // namespace evenmesh::cli
