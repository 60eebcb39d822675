// Area-balanced slabs (tools/mpi/slabs.h).
#include "tools/mpi/slabs.h"

#include "engine/core/error.h"
#include "engine/geometry/triangle.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <numeric>

namespace evenmesh::mpi {

double centroid_coordinate(const TriangleSoup& soup, std::size_t f, int axis) {
  const Triangle& t = soup.triangles[f];
  return (soup.positions[t[0]][axis] + soup.positions[t[1]][axis] + soup.positions[t[2]][axis]) / 3;
}

std::array<double, 6> face_bounds(const TriangleSoup& share) {
  std::array<double, 6> b;
  b.fill(std::numeric_limits<double>::infinity());
  for (const Triangle& t : share.triangles)
    for (const std::uint32_t v : t)
      for (int c = 0; c < 3; ++c) {
        b[std::size_t(c)] = std::min(b[std::size_t(c)], share.positions[v][c]);
        b[std::size_t(c + 3)] = std::min(b[std::size_t(c + 3)], -share.positions[v][c]);
      }
  return b;
}

int longest_axis(const std::array<double, 6>& b) {
  const double x = -b[3] - b[0], y = -b[4] - b[1], z = -b[5] - b[2];
  return x >= y && x >= z ? 0 : (y >= z ? 1 : 2);
}

double area_quantum(double diagonal, std::uint64_t faces) {
  return diagonal * diagonal / (double(std::max<std::uint64_t>(faces, 1)) * 0x1p20);
}

std::vector<std::uint64_t> area_histogram(const TriangleSoup& share, int axis, double low, double high,
                                          double quantum) {
  std::vector<std::uint64_t> bins(kSlabBins, 0);
  const double width = (high - low) / double(kSlabBins);
  for (std::size_t f = 0; f < share.triangles.size(); ++f) {
    const Triangle& t = share.triangles[f];
    const double area = triangle_area(share.positions[t[0]], share.positions[t[1]], share.positions[t[2]]);
    if (!(area > 0) || !(quantum > 0)) continue;
    const double x = centroid_coordinate(share, f, axis);
    const double at = width > 0 ? std::floor((x - low) / width) : 0.0;
    if (!std::isfinite(at)) continue;
    const std::size_t bin = std::size_t(std::clamp(at, 0.0, double(kSlabBins - 1)));
    bins[bin] += std::uint64_t(std::llround(std::min(area / quantum, 0x1p40)));
  }
  return bins;
}

Slabs slabs_from_histogram(int axis, double low, double high, std::span<const std::uint64_t> histogram, int parts) {
  EVENMESH_CHECK(parts >= 1, "at least one part");
  Slabs slabs;
  slabs.axis = axis;
  slabs.low = low;
  slabs.high = high;
  if (parts == 1) return slabs;
  std::uint64_t total = 0;
  for (const std::uint64_t a : histogram) total += a;
  if (total == 0) throw InputError("the input has no face of positive area to partition");
  const double width = (high - low) / double(histogram.size());
  std::uint64_t running = 0;
  std::size_t next = 1;
  for (std::size_t i = 0; i < histogram.size() && next < std::size_t(parts); ++i) {
    const std::uint64_t before = running;
    running += histogram[i];
    while (next < std::size_t(parts) && double(running) >= double(total) * double(next) / parts) {
      const double share = double(total) * double(next) / parts - double(before);
      const double within = histogram[i] > 0 ? std::clamp(share / double(histogram[i]), 0.0, 1.0) : 0.0;
      slabs.cuts.push_back(low + width * (double(i) + within));
      ++next;
    }
  }
  while (slabs.cuts.size() < std::size_t(parts - 1)) slabs.cuts.push_back(slabs.high);
  return slabs;
}

Slabs area_balanced_slabs(const TriangleSoup& soup, int parts) {
  EVENMESH_CHECK(parts >= 1, "at least one part");
  const std::array<double, 6> b = face_bounds(soup);
  const int axis = longest_axis(b);
  const double low = b[std::size_t(axis)], high = -b[std::size_t(axis + 3)];
  if (soup.triangles.empty()) {
    if (parts == 1) return slabs_from_histogram(axis, 0, 0, {}, 1);
    throw InputError("the input has no face of positive area to partition");
  }
  const double diagonal = Vec3(-b[3] - b[0], -b[4] - b[1], -b[5] - b[2]).norm();
  const std::vector<std::uint64_t> histogram =
      area_histogram(soup, axis, low, high, area_quantum(diagonal, soup.triangles.size()));
  return slabs_from_histogram(axis, low, high, histogram, parts);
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
