#include "engine/stats/edge_stats.h"

#include "engine/core/parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evenmesh {
namespace {

struct Accumulator {
  std::size_t n = 0, short_edges = 0, long_edges = 0;
  double sum = 0, sum2 = 0;
  double min = std::numeric_limits<double>::infinity(), max = -std::numeric_limits<double>::infinity();
};

Accumulator accumulate(const Mesh& mesh, double emin, double emax) {
  return deterministic_reduce<Accumulator>(
      std::uint32_t(0), mesh.halfedge_capacity(), Accumulator{},
      [&](Accumulator& acc, std::uint32_t hi) {
        const HalfedgeId h(hi);
        if (mesh.is_deleted(h) || !mesh.is_edge_representative(h)) return;
        const double len = edge_length(mesh, h);
        ++acc.n;
        acc.sum += len;
        acc.sum2 += len * len;
        acc.min = std::min(acc.min, len);
        acc.max = std::max(acc.max, len);
        acc.short_edges += len < emin;
        acc.long_edges += len > emax;
      },
      [](Accumulator a, const Accumulator& b) {
        a.n += b.n;
        a.short_edges += b.short_edges;
        a.long_edges += b.long_edges;
        a.sum += b.sum;
        a.sum2 += b.sum2;
        a.min = std::min(a.min, b.min);
        a.max = std::max(a.max, b.max);
        return a;
      });
}

}  // namespace

EdgeLengthStats edge_length_stats(const Mesh& mesh, double emin, double emax) {
  const Accumulator acc = accumulate(mesh, emin, emax);
  EdgeLengthStats s;
  s.edges = acc.n;
  if (acc.n == 0) return s;
  s.mean = acc.sum / double(acc.n);
  s.std_dev = std::sqrt(std::max(0.0, acc.sum2 / double(acc.n) - s.mean * s.mean));
  s.min = acc.min;
  s.max = acc.max;
  s.short_edges = acc.short_edges;
  s.long_edges = acc.long_edges;
  return s;
}

double mean_edge_length(const Mesh& mesh) {
  const Accumulator acc = accumulate(mesh, 0, std::numeric_limits<double>::infinity());
  return acc.n ? acc.sum / double(acc.n) : 0.0;
}

std::vector<HalfedgeId> out_of_interval_edges(const Mesh& mesh, double emin, double emax) {
  const std::vector<std::uint32_t> ids =
      parallel_filter(std::uint32_t(0), mesh.halfedge_capacity(), [&](std::uint32_t hi) {
        const HalfedgeId h(hi);
        if (mesh.is_deleted(h) || !mesh.is_edge_representative(h)) return false;
        const double len = edge_length(mesh, h);
        return len < emin || len > emax;
      });
  std::vector<HalfedgeId> out(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) out[i] = HalfedgeId(ids[i]);
  return out;
}

}  // namespace evenmesh
