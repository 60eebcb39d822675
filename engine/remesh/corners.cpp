#include "engine/remesh/corners.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

namespace evenmesh {

std::vector<VertexId> boundary_corners(const Mesh& mesh, double min_turn_deg, double spacing) {
  std::vector<VertexId> corners;
  std::vector<std::uint8_t> seen(mesh.halfedge_capacity(), 0);
  const double min_turn = min_turn_deg * std::numbers::pi / 180;
  for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi) {
    const HalfedgeId h0(hi);
    if (seen[hi] || mesh.is_deleted(h0) || !mesh.is_boundary(h0)) continue;
    // Walk the loop: from the boundary halfedge into vertex v, the next one leaves v.
    std::vector<HalfedgeId> loop;
    HalfedgeId h = h0;
    do {
      seen[h.idx()] = 1;
      loop.push_back(h);
      // The next boundary halfedge leaves to_vertex(h): rotate around it to the halfedge without a twin.
      HalfedgeId g = Mesh::next(h);
      while (!mesh.is_boundary(g)) g = Mesh::next(mesh.opposite(g));
      h = g;
    } while (h != h0 && loop.size() <= mesh.halfedge_capacity());
    const std::size_t n = loop.size();
    std::vector<double> arc(n + 1, 0.0);  // arc[i]: length along the loop to the start of loop[i]
    for (std::size_t i = 0; i < n; ++i)
      arc[i + 1] = arc[i] + (mesh.position(mesh.to_vertex(loop[i])) - mesh.position(mesh.from_vertex(loop[i]))).norm();
    const double total = arc[n];
    if (total < 3 * spacing) continue;
    struct Candidate {
      double turn;
      std::size_t at;  // vertex from_vertex(loop[at])
    };
    std::vector<Candidate> candidates;
    for (std::size_t i = 0; i < n; ++i) {
      const HalfedgeId in = loop[(i + n - 1) % n], out = loop[i];
      const Vec3 a = mesh.position(mesh.to_vertex(in)) - mesh.position(mesh.from_vertex(in));
      const Vec3 b = mesh.position(mesh.to_vertex(out)) - mesh.position(mesh.from_vertex(out));
      const double den = a.norm() * b.norm();
      if (!(den > 0)) continue;
      const double turn = std::acos(std::clamp(a.dot(b) / den, -1.0, 1.0));
      if (turn > min_turn) candidates.push_back({turn, i});
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& x, const Candidate& y) { return x.turn > y.turn; });
    std::set<double> taken;  // arc positions of the loop's corners
    const auto far_enough = [&](double s) {
      if (taken.empty()) return true;
      auto it = taken.lower_bound(s);
      const auto gap = [&](double t) {
        const double d = std::abs(s - t);
        return std::min(d, total - d);
      };
      if (it != taken.end() && gap(*it) < spacing) return false;
      if (gap(*taken.begin()) < spacing || gap(*taken.rbegin()) < spacing) return false;
      if (it != taken.begin() && gap(*std::prev(it)) < spacing) return false;
      return true;
    };
    for (const Candidate& c : candidates)
      if (far_enough(arc[c.at])) {
        taken.insert(arc[c.at]);
        corners.push_back(mesh.from_vertex(loop[c.at]));
      }
  }
  std::sort(corners.begin(), corners.end());
  return corners;
}

}  // namespace evenmesh
