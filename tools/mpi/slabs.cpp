// Area-balanced slabs (tools/mpi/slabs.h).
#include "tools/mpi/slabs.h"

#include "engine/core/error.h"
#include "engine/geometry/triangle.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace evenmesh::mpi {

double centroid_coordinate(const TriangleSoup& soup, std::size_t f, int axis) {
  const Triangle& t = soup.triangles[f];
  return (soup.positions[t[0]][axis] + soup.positions[t[1]][axis] + soup.positions[t[2]][axis]) / 3;
}

Slabs area_balanced_slabs(const TriangleSoup& soup, int parts) {
  EVENMESH_CHECK(parts >= 1, "at least one part");
  Slabs slabs;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Triangle& t : soup.triangles)
    for (const std::uint32_t v : t) lo = lo.cwiseMin(soup.positions[v]), hi = hi.cwiseMax(soup.positions[v]);
  const Vec3 size = hi - lo;
  slabs.axis = size[0] >= size[1] && size[0] >= size[2] ? 0 : (size[1] >= size[2] ? 1 : 2);
  slabs.low = lo[slabs.axis];
  slabs.high = hi[slabs.axis];
  if (parts == 1) return slabs;

  const std::size_t n = soup.triangles.size();
  std::vector<double> coordinate(n), area(n);
  double total = 0;
  for (std::size_t f = 0; f < n; ++f) {
    const Triangle& t = soup.triangles[f];
    coordinate[f] = centroid_coordinate(soup, f, slabs.axis);
    area[f] = triangle_area(soup.positions[t[0]], soup.positions[t[1]], soup.positions[t[2]]);
    total += area[f];
  }
  if (!(total > 0)) throw InputError("the input has no face of positive area to partition");
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  // Ties by face index: the same order on every rank.
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return coordinate[a] != coordinate[b] ? coordinate[a] < coordinate[b] : a < b;
  });
  double running = 0;
  std::size_t next = 1;
  for (std::size_t i = 0; i < n && next < std::size_t(parts); ++i) {
    running += area[order[i]];
    while (next < std::size_t(parts) && running >= total * double(next) / parts) {
      // The cut lies between this face's centroid and the next one's, so that this face is below it.
      const double here = coordinate[order[i]];
      const double after = i + 1 < n ? coordinate[order[i + 1]] : here;
      slabs.cuts.push_back(0.5 * (here + after));
      ++next;
    }
  }
  while (slabs.cuts.size() < std::size_t(parts - 1)) slabs.cuts.push_back(slabs.high);
  return slabs;
}

int slab_of(const Slabs& slabs, double x) {
  return int(std::upper_bound(slabs.cuts.begin(), slabs.cuts.end(), x) - slabs.cuts.begin());
}

double thinnest_slab(const Slabs& slabs) {
  if (slabs.cuts.empty()) return std::numeric_limits<double>::infinity();
  double thinnest = std::min(slabs.cuts.front() - slabs.low, slabs.high - slabs.cuts.back());
  for (std::size_t i = 1; i < slabs.cuts.size(); ++i) thinnest = std::min(thinnest, slabs.cuts[i] - slabs.cuts[i - 1]);
  return thinnest;
}

}  // namespace evenmesh::mpi
