#include "tools/cli/feature_input.h"

#include "engine/core/error.h"

#include <charconv>
#include <fstream>
#include <sstream>
#include <string>

namespace evenmesh::cli {

std::vector<std::array<std::uint32_t, 2>> read_index_file(const std::filesystem::path& path, int per_entry) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open");
  std::vector<std::array<std::uint32_t, 2>> entries;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream tokens(line);
    std::string token;
    std::array<std::uint32_t, 2> entry{0, 0};
    int count = 0;
    while (tokens >> token) {
      std::uint64_t value = 0;
      const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
      if (ec != std::errc() || end != token.data() + token.size() || value >= kInvalidIndex)
        throw InputError(path.string() + ":" + std::to_string(number) + ": invalid vertex index '" + token + "'");
      if (count == per_entry)
        throw InputError(path.string() + ":" + std::to_string(number) + ": expected " + std::to_string(per_entry) +
                         " vertex " + (per_entry == 1 ? "index" : "indices") + " per line");
      entry[std::size_t(count++)] = std::uint32_t(value);
    }
    if (count == 0) continue;
    if (count != per_entry)
      throw InputError(path.string() + ":" + std::to_string(number) + ": expected " + std::to_string(per_entry) +
                       " vertex " + (per_entry == 1 ? "index" : "indices") + " per line");
    entries.push_back(entry);
  }
  return entries;
}

namespace {
VertexId mapped(std::span<const std::uint32_t> vertex_map, std::uint32_t index, const std::string& what) {
  if (index >= vertex_map.size())
    throw InputError(what + ": vertex index " + std::to_string(index) + " out of range (the input has " +
                     std::to_string(vertex_map.size()) + " vertices)");
  if (vertex_map[index] == kInvalidIndex)
    throw InputError(what + ": vertex " + std::to_string(index) + " is on no face of the input");
  return VertexId(vertex_map[index]);
}
}  // namespace

void add_feature_edges(FeatureOptions& features, const Mesh& mesh, std::span<const std::uint32_t> vertex_map,
                       std::span<const std::array<std::uint32_t, 2>> edges, const std::string& what) {
  for (const auto& [i, j] : edges) {
    const VertexId a = mapped(vertex_map, i, what), b = mapped(vertex_map, j, what);
    if (!mesh.find_edge(a, b).valid())
      throw InputError(what + ": feature edge " + std::to_string(i) + " " + std::to_string(j) +
                       " is not an edge of the input mesh");
    features.edges.push_back({a, b});
  }
}

void add_corners(FeatureOptions& features, std::span<const std::uint32_t> vertex_map,
                 std::span<const std::array<std::uint32_t, 2>> corners, const std::string& what) {
  for (const auto& entry : corners) features.corners.push_back(mapped(vertex_map, entry[0], what));
}

}  // namespace evenmesh::cli
