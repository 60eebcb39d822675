#include "engine/stats/mesh_info.h"

#include "engine/core/error.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace evenmesh {

MeshInfo describe_mesh(const TriangleSoup& soup) {
  MeshInfo info;
  try {
    BuildResult built = build_mesh(soup);
    info.manifold = true;
    info.soup = built.report.soup;
    info.build = built.report;
    info.topology = summarize_topology(built.mesh);
  } catch (const InputError& e) {
    info.soup = analyze_soup(soup);
    info.build_error = e.what();
  }

  // Unique undirected edges of the faces without a repeated index.
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * soup.triangles.size());
  for (const Triangle& t : soup.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = t[i], b = t[(i + 1) % 3];
      edges.push_back(std::uint64_t(std::min(a, b)) << 32 | std::max(a, b));
    }
  }
  tbb::parallel_sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  EdgeLengthStats& s = info.edge_lengths;
  std::vector<std::uint32_t> degree(soup.positions.size(), 0);
  double sum = 0, sum2 = 0;
  s.min = std::numeric_limits<double>::infinity();
  s.max = 0;
  for (std::uint64_t e : edges) {
    const auto a = std::uint32_t(e >> 32), b = std::uint32_t(e & 0xffffffffu);
    ++degree[a];
    ++degree[b];
    const double len = (soup.positions[a] - soup.positions[b]).norm();
    sum += len;
    sum2 += len * len;
    s.min = std::min(s.min, len);
    s.max = std::max(s.max, len);
  }
  s.edges = edges.size();
  if (s.edges) {
    s.mean = sum / double(s.edges);
    s.std_dev = std::sqrt(std::max(0.0, sum2 / double(s.edges) - s.mean * s.mean));
  } else {
    s.min = 0;
  }
  for (std::uint32_t d : degree) {
    if (d == 0) continue;
    if (d >= info.valence_histogram.size()) info.valence_histogram.resize(d + 1, 0);
    ++info.valence_histogram[d];
  }
  return info;
}

}  // namespace evenmesh
