#include "tools/cli/dual_report.h"

namespace evenmesh::cli {

std::string placement_name(DualPlacement p) { return p == DualPlacement::kCentroid ? "centroid" : "circumcenter"; }
std::string boundary_name(DualBoundary b) { return b == DualBoundary::kOmit ? "omit" : "close"; }

Json dual_faces_json(const DualStats& stats) {
  const auto count = [&](int k) {
    const auto it = stats.faces_by_size.find(k);
    return it == stats.faces_by_size.end() ? std::size_t(0) : it->second;
  };
  Json by_size = Json::object();
  for (const auto& [size, n] : stats.faces_by_size) by_size[std::to_string(size)] = n;
  const std::size_t others = stats.faces - count(5) - count(6) - count(7);
  return Json{{"faces_by_size", by_size},
              {"pentagons", count(5)},
              {"hexagons", count(6)},
              {"heptagons", count(7)},
              {"other_faces", others},
              {"hexagon_percent", stats.faces ? 100.0 * double(count(6)) / double(stats.faces) : 0.0}};
}

Json bond_length_json(const DualStats& stats, double factor) {
  return Json{{"count", stats.bonds},
              {"mean", factor * stats.bond_mean},
              {"std", factor * stats.bond_std},
              {"min", factor * stats.bond_min},
              {"max", factor * stats.bond_max}};
}

Json lennard_jones_json(const LennardJonesOptions& o, const LennardJonesResult& lj) {
  return Json{{"epsilon", o.epsilon},
              {"sigma", o.sigma},
              {"cutoff", o.no_cutoff ? Json(nullptr) : Json(o.cutoff)},
              {"cutoff_length", o.no_cutoff ? Json(nullptr) : Json(o.cutoff * o.sigma)},
              {"no_cutoff", o.no_cutoff},
              {"atoms", lj.potential.size()},
              {"pairs", lj.pairs},
              {"min", lj.min},
              {"max", lj.max},
              {"mean", lj.mean}};
}

}  // namespace evenmesh::cli
