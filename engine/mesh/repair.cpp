#include "engine/mesh/repair.h"

#include "engine/core/disjoint_sets.h"
#include "engine/core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>

namespace evenmesh {
namespace {

double referenced_diagonal(const TriangleSoup& soup, const std::vector<char>& referenced) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  bool any = false;
  for (std::size_t v = 0; v < soup.positions.size(); ++v)
    if (referenced[v]) {
      lo = lo.cwiseMin(soup.positions[v]);
      hi = hi.cwiseMax(soup.positions[v]);
      any = true;
    }
  return any ? (hi - lo).norm() : 0.0;
}

/// Input vertex -> the lowest-index vertex of its weld cluster. Clusters are chains of referenced vertices
/// at most `tolerance` apart (identical positions when it is 0).
std::vector<std::uint32_t> weld_targets(const TriangleSoup& soup, const std::vector<char>& referenced,
                                        double tolerance) {
  const std::size_t nv = soup.positions.size();
  DisjointSets sets(nv);
  std::vector<std::uint32_t> order;
  for (std::uint32_t v = 0; v < nv; ++v)
    if (referenced[v]) order.push_back(v);
  const auto& p = soup.positions;
  if (tolerance == 0) {
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      if (p[a].x() != p[b].x()) return p[a].x() < p[b].x();
      if (p[a].y() != p[b].y()) return p[a].y() < p[b].y();
      if (p[a].z() != p[b].z()) return p[a].z() < p[b].z();
      return a < b;
    });
    for (std::size_t i = 1; i < order.size(); ++i)
      if (p[order[i]] == p[order[i - 1]]) sets.unite(order[i], order[i - 1]);
  } else {
    // A hash grid of cells `tolerance` wide: a pair within the tolerance lies in the same or adjacent cells.
    using Cell = std::array<std::int64_t, 3>;
    auto cell_of = [&](std::uint32_t v) {
      Cell c;
      for (int k = 0; k < 3; ++k) {
        const double q = std::floor(p[v][k] / tolerance);
        if (!(std::abs(q) < 0x1p52))
          throw InputError("the weld tolerance " + std::to_string(tolerance) +
                           " is too small for the coordinates' magnitude");
        c[k] = std::int64_t(q);
      }
      return c;
    };
    struct CellHash {
      std::size_t operator()(const Cell& c) const {
        return std::size_t(std::uint64_t(c[0]) * 73856093u ^ std::uint64_t(c[1]) * 19349663u ^
                           std::uint64_t(c[2]) * 83492791u);
      }
    };
    std::unordered_map<Cell, std::vector<std::uint32_t>, CellHash> grid;
    for (std::uint32_t v : order) grid[cell_of(v)].push_back(v);
    const double tol2 = tolerance * tolerance;
    for (std::uint32_t v : order) {
      const Cell c = cell_of(v);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (std::uint32_t u : it->second)
              if (u > v && (p[u] - p[v]).squaredNorm() <= tol2) sets.unite(u, v);
          }
    }
  }
  std::vector<std::uint32_t> target(nv);
  for (std::uint32_t v = 0; v < nv; ++v) target[v] = sets.find(v);
  return target;
}

/// One halfedge per face corner: halfedge 3f + i runs from corner i of face f to corner i + 1.
struct HalfedgeKey {
  std::uint64_t edge;  // (min vertex << 32) | max vertex
  std::uint32_t h;
};

/// The corner of face h / 3 at vertex v, an end of halfedge h's edge.
std::uint32_t corner_at(const std::vector<Triangle>& tris, std::uint32_t h, std::uint32_t v) {
  return tris[h / 3][h % 3] == v ? h : 3 * (h / 3) + (h % 3 + 1) % 3;
}

/// Joins the corners of glued halfedges h and g that sit at the same vertex.
void join_corners(const std::vector<Triangle>& tris, std::uint32_t h, std::uint32_t g, DisjointSets& corners) {
  for (const std::uint32_t v : {tris[h / 3][h % 3], tris[h / 3][(h % 3 + 1) % 3]})
    corners.unite(corner_at(tris, h, v), corner_at(tris, g, v));
}

void glue(std::vector<std::uint32_t>& glued, std::uint32_t h, std::uint32_t g) {
  glued[h] = g;
  glued[g] = h;
}

/// Vertex -> the kept faces around it, as compressed rows.
struct FacesAround {
  std::vector<std::uint32_t> offsets, faces;
  FacesAround(std::size_t nv, const std::vector<Triangle>& tris, const std::vector<char>& keep) : offsets(nv + 1, 0) {
    for (std::size_t f = 0; f < tris.size(); ++f)
      if (keep[f])
        for (std::uint32_t v : tris[f]) ++offsets[v + 1];
    std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
    faces.resize(offsets.back());
    std::vector<std::uint32_t> cursor(offsets.begin(), offsets.end() - 1);
    for (std::uint32_t f = 0; f < tris.size(); ++f)
      if (keep[f])
        for (std::uint32_t v : tris[f]) faces[cursor[v]++] = f;
  }
  [[nodiscard]] std::span<const std::uint32_t> of(std::uint32_t v) const {
    return {faces.data() + offsets[v], faces.data() + offsets[v + 1]};
  }
};

/// Whether gluing halfedges h and g would make two faces that are not glued to each other share an output
/// edge. Gluing joins their corner groups at both ends of the edge; only edges at those ends can then
/// coincide, so it looks at the faces around the two ends, in the joined groups. Two free halfedges that
/// would come to share an edge running opposite ways are no collision: they would form a manifold edge, and
/// are returned in `implied`, to be glued with h and g (they are the two sides of a sheet that closes
/// around both ends of their edge, as in rule 1 of glue_around_edge).
struct GlueCheck {
  const std::vector<Triangle>& tris;
  const FacesAround& around;
  const std::vector<std::uint32_t>& glued;
  DisjointSets& corners;

  struct Entry {
    std::uint32_t w, group_w, group_v_before, group_w_before, h;
    bool operator<(const Entry& o) const {
      return w != o.w ? w < o.w : group_w != o.group_w ? group_w < o.group_w : h < o.h;
    }
  };

  bool operator()(std::uint32_t h, std::uint32_t g, std::vector<std::array<std::uint32_t, 2>>& implied) const {
    implied.clear();
    const std::uint32_t ends[2] = {tris[h / 3][h % 3], tris[h / 3][(h % 3 + 1) % 3]};
    std::uint32_t joined[2][2];
    for (int e = 0; e < 2; ++e)
      joined[e][0] = corners.find(corner_at(tris, h, ends[e])),
      joined[e][1] = corners.find(corner_at(tris, g, ends[e]));
    std::vector<Entry> entries;
    for (int e = 0; e < 2; ++e) {
      const std::uint32_t v = ends[e], other = ends[1 - e];
      auto in_joined = [&](std::uint32_t group, int end) { return group == joined[end][0] || group == joined[end][1]; };
      entries.clear();
      for (std::uint32_t x : around.of(v)) {
        const Triangle& t = tris[x];
        const std::uint32_t i = t[0] == v ? 0 : t[1] == v ? 1 : 2;
        const std::uint32_t group_v = corners.find(3 * x + i);
        if (!in_joined(group_v, e)) continue;
        for (const std::uint32_t hx : {3 * x + i, 3 * x + (i + 2) % 3}) {  // the two halfedges at v
          const std::uint32_t w = t[(hx % 3) == i ? (i + 1) % 3 : (i + 2) % 3];
          const std::uint32_t group_w = corners.find(corner_at(tris, hx, w));
          const std::uint32_t joined_w = w == other && in_joined(group_w, 1 - e) ? joined[1 - e][0] : group_w;
          entries.push_back({w, joined_w, group_v, group_w, hx});
        }
      }
      std::sort(entries.begin(), entries.end());
      for (std::size_t begin = 0; begin < entries.size();) {
        std::size_t end = begin + 1;
        while (end < entries.size() && entries[end].w == entries[begin].w &&
               entries[end].group_w == entries[begin].group_w)
          ++end;
        // A run shares one output edge. New is a run whose members were apart before the join.
        bool is_new = false;
        for (std::size_t k = begin + 1; k < end; ++k)
          is_new |= entries[k].group_v_before != entries[begin].group_v_before ||
                    entries[k].group_w_before != entries[begin].group_w_before;
        if (is_new) {
          const bool pair = end - begin == 2;
          const std::uint32_t x = entries[begin].h, y = entries[begin + 1].h;
          const bool glued_pair = pair && (glued[x] == y || (x == std::min(h, g) && y == std::max(h, g)));
          const bool free_pair = pair && !glued_pair && glued[x] == kInvalidIndex && glued[y] == kInvalidIndex &&
                                 x != h && x != g && y != h && y != g && tris[x / 3][x % 3] != tris[y / 3][y % 3];
          if (free_pair) {
            implied.push_back({std::min(x, y), std::max(x, y)});
          } else if (!glued_pair) {
            return true;
          }
        }
        begin = end;
      }
    }
    return false;
  }
};

/// Glues the faces around an edge {a, b} that more than two faces share, as docs/method.md states.
/// `corners` joins the corners glued so far (across every two-face edge, and the cut edges before this one).
/// 1. Faces whose corners at a and at b are already joined to each other's would share the edge whatever is
///    decided here (their sheet reaches around both ends): two such faces are glued.
/// 2. The others, sorted by their angle around the edge: a face traversing b -> a is glued to the next face
///    counter-clockwise when that one traverses a -> b, so that the wedge between them lies behind both
///    normals and two solids sharing an edge each stay closed; a pair is skipped when gluing it would make
///    two faces that are not glued to each other share an edge (`collides`, see GlueCheck). This runs
///    among the faces of each sheet (`sheets`: faces joined across two-face edges) alone, so that a sheet
///    that meets a fin, a stem or a pocket here stays whole whichever side of it they lie on.
/// 3. Faces of different sheets: the pairs whose two sheets hold the most area first, then the nearest
///    counter-clockwise (with equal areas, the wedge rule again); never two pairs that cross.
/// Faces left without a partner are cut loose: the edge becomes a boundary of their sheet. An edge of k
/// faces costs O(k³) (k is 3 or 4 on real inputs; from 65 faces on, only neighbours in angle order pair up
/// in step 3, O(k²)).
template <class Collides>
void glue_around_edge(const TriangleSoup& soup, const std::vector<Triangle>& tris, std::uint32_t a, std::uint32_t b,
                      std::span<const HalfedgeKey> group, DisjointSets& sheets, const std::vector<double>& sheet_areas,
                      std::vector<std::uint32_t>& glued, DisjointSets& corners, Collides&& collides) {
  const auto sheet_area = [&](std::uint32_t f) { return sheet_areas[sheets.find(f)]; };
  struct Side {
    std::uint32_t ga, gb, h;
    auto operator<=>(const Side&) const = default;
  };
  auto side_of = [&](std::uint32_t h) {
    return Side{corners.find(corner_at(tris, h, a)), corners.find(corner_at(tris, h, b)), h};
  };
  std::vector<Side> sides;
  for (const HalfedgeKey& key : group) sides.push_back(side_of(key.h));
  std::sort(sides.begin(), sides.end());
  std::vector<std::uint32_t> free;
  for (std::size_t begin = 0; begin < sides.size();) {
    std::size_t end = begin + 1;
    while (end < sides.size() && sides[end].ga == sides[begin].ga && sides[end].gb == sides[begin].gb) ++end;
    if (end - begin == 1) free.push_back(sides[begin].h);
    if (end - begin == 2) {
      glue(glued, sides[begin].h, sides[begin + 1].h);
      join_corners(tris, sides[begin].h, sides[begin + 1].h, corners);
    }
    begin = end;
  }
  if (free.size() < 2) return;

  const Vec3& pa = soup.positions[a];
  const Vec3 axis = soup.positions[b] - pa;
  if (!(axis.squaredNorm() > 0)) return;  // no direction to sort around: the free faces are cut loose
  const Vec3 d = axis.normalized();
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(d[i]) < std::abs(d[k])) k = i;
  const Vec3 e1 = d.cross(Vec3::Unit(k)).normalized(), e2 = d.cross(e1);
  struct Around {
    double angle;
    std::uint32_t h;
    bool forward;  // traverses a -> b
  };
  std::vector<Around> around;
  for (std::uint32_t h : free) {
    const Triangle& t = tris[h / 3];
    const Vec3 u = soup.positions[t[(h % 3 + 2) % 3]] - pa;
    around.push_back({std::atan2(u.dot(e2), u.dot(e1)), h, t[h % 3] == a});
  }
  std::sort(around.begin(), around.end(),
            [](const Around& x, const Around& y) { return x.angle != y.angle ? x.angle < y.angle : x.h < y.h; });
  // Glues h and g, and the free pairs that gluing them makes share an edge (GlueCheck).
  std::vector<std::array<std::uint32_t, 2>> implied;
  auto glue_with = [&](std::uint32_t h, std::uint32_t g) {
    glue(glued, h, g);
    join_corners(tris, h, g, corners);
    std::sort(implied.begin(), implied.end());
    implied.erase(std::unique(implied.begin(), implied.end()), implied.end());
    for (const auto& [x, y] : implied)
      if (glued[x] == kInvalidIndex && glued[y] == kInvalidIndex) {
        glue(glued, x, y);
        join_corners(tris, x, y, corners);
      }
  };
  // The wedge rule over a cyclic sequence of the faces around the edge.
  auto glue_wedges = [&](const std::vector<Around>& cycle) {
    const std::size_t n = cycle.size();
    for (std::size_t j = 0; j < n && n >= 2; ++j) {
      const Around& back = cycle[j];
      const Around& next = cycle[(j + 1) % n];
      if (back.forward || !next.forward || glued[back.h] != kInvalidIndex || glued[next.h] != kInvalidIndex) continue;
      if (collides(back.h, next.h, implied)) continue;
      glue_with(back.h, next.h);
    }
  };
  // 2. Each sheet's faces alone (in angle order; sheets by their first face around).
  const std::size_t n = around.size();
  std::vector<char> done(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (done[i]) continue;
    const std::uint32_t sheet = sheets.find(around[i].h / 3);
    std::vector<Around> members;
    for (std::size_t j = i; j < n; ++j)
      if (!done[j] && sheets.find(around[j].h / 3) == sheet) {
        members.push_back(around[j]);
        done[j] = 1;
      }
    if (members.size() < n) glue_wedges(members);
  }
  // 3. Faces of different sheets: the pairs whose sheets hold the most area first, then the nearest
  // counter-clockwise (the wedge rule: with equal areas, adjacent pairs in angle order). A pair is skipped
  // when it would cross a pair glued at this edge (one of the pair's faces strictly inside the other's
  // wedge), which would make the two sheets pass through each other.
  struct Candidate {
    double area;
    std::size_t distance, back;
  };
  std::vector<Candidate> candidates;
  const std::size_t steps = n <= 64 ? n : 2;  // a crowd of faces on one edge: neighbours only
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t step = 1; step < steps; ++step) {
      const Around& back = around[j];
      const Around& next = around[(j + step) % n];
      if (back.forward || !next.forward || glued[back.h] != kInvalidIndex || glued[next.h] != kInvalidIndex) continue;
      candidates.push_back({sheet_area(back.h / 3) + sheet_area(next.h / 3), step, j});
    }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    if (x.area != y.area) return x.area > y.area;
    return x.distance != y.distance ? x.distance < y.distance : x.back < y.back;
  });
  std::vector<std::size_t> partner(n, n);  // index around of the face glued to it at this edge
  for (std::size_t j = 0; j < n; ++j)
    if (glued[around[j].h] != kInvalidIndex)
      for (std::size_t q = 0; q < n; ++q)
        if (around[q].h == glued[around[j].h]) partner[j] = q;
  const auto inside = [&](std::size_t from, std::size_t distance, std::size_t x) {
    const std::size_t offset = (x + n - from) % n;
    return offset > 0 && offset < distance;
  };
  for (const Candidate& c : candidates) {
    const std::size_t j = c.back, m = (c.back + c.distance) % n;
    if (glued[around[j].h] != kInvalidIndex || glued[around[m].h] != kInvalidIndex) continue;
    bool crosses = false;
    for (std::size_t p = 0; p < n && !crosses; ++p)
      if (partner[p] < n) crosses = inside(j, c.distance, p) != inside(j, c.distance, partner[p]);
    if (crosses || collides(around[j].h, around[m].h, implied)) continue;
    glue_with(around[j].h, around[m].h);
    partner[j] = m;
    partner[m] = j;
  }
}

}  // namespace

bool too_small_for_interval(double area, double boundary_length, double emin, double emax) {
  if (boundary_length == 0) return area < std::sqrt(3.0) * emin * emin;
  if (boundary_length < 3 * emin) return true;
  const double half = 0.5 * emax;
  const double min_width = half < emin ? std::sqrt(emin * emin - half * half) : 0.0;
  return 2 * area / boundary_length < min_width;
}

std::size_t count_components_too_small(const Mesh& mesh, double emin, double emax) {
  const std::uint32_t nf = mesh.face_capacity();
  DisjointSets components(nf);
  std::vector<double> area(nf, 0.0), boundary(nf, 0.0);  // by the component's root face
  for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi) {
    const HalfedgeId h(hi);
    if (mesh.is_deleted(h)) continue;
    const HalfedgeId o = mesh.opposite(h);
    if (o.valid() && hi < o.idx()) components.unite(Mesh::face(h).idx(), Mesh::face(o).idx());
  }
  for (std::uint32_t f = 0; f < nf; ++f) {
    if (mesh.is_deleted(FaceId(f))) continue;
    const std::uint32_t root = components.find(f);
    const Vec3 &p0 = mesh.position(mesh.face_vertex(FaceId(f), 0)), &p1 = mesh.position(mesh.face_vertex(FaceId(f), 1)),
               &p2 = mesh.position(mesh.face_vertex(FaceId(f), 2));
    area[root] += 0.5 * (p1 - p0).cross(p2 - p0).norm();
    for (int k = 0; k < 3; ++k) {
      const HalfedgeId h = Mesh::halfedge(FaceId(f), k);
      if (!mesh.opposite(h).valid())
        boundary[root] += (mesh.position(mesh.to_vertex(h)) - mesh.position(mesh.from_vertex(h))).norm();
    }
  }
  std::size_t count = 0;
  for (std::uint32_t f = 0; f < nf; ++f)
    if (!mesh.is_deleted(FaceId(f)) && components.find(f) == f)
      count += too_small_for_interval(area[f], boundary[f], emin, emax);
  return count;
}

namespace {

struct Attempt {
  RepairResult result;
  std::vector<std::uint32_t> face_origin;  // output face -> input face
};

/// One repair, leaving out the input faces marked in `excluded`.
Attempt repair_once(const TriangleSoup& soup, const RepairOptions& options, const std::vector<char>& excluded) {
  Attempt attempt;
  RepairResult& result = attempt.result;
  RepairReport& report = result.report;
  const std::size_t nv = soup.positions.size(), nf = soup.triangles.size();

  std::vector<char> referenced(nv, 0);
  for (const Triangle& t : soup.triangles)
    for (std::uint32_t v : t) referenced[v] = 1;
  const double diagonal = referenced_diagonal(soup, referenced);

  // Welding.
  if (options.weld_tolerance >= 0) {
    result.weld_target = weld_targets(soup, referenced, options.weld_tolerance * diagonal);
  } else {
    result.weld_target.resize(nv);
    std::iota(result.weld_target.begin(), result.weld_target.end(), 0u);
  }
  for (std::uint32_t v = 0; v < nv; ++v) report.welded_vertices += result.weld_target[v] != v;
  std::vector<Triangle> tris(nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) tris[f][i] = result.weld_target[soup.triangles[f][i]];

  // Faces with a repeated vertex, then later copies of a vertex set.
  std::vector<char> keep(nf, 1);
  for (std::uint32_t f = 0; f < nf; ++f) {
    if (excluded[f]) {
      keep[f] = 0;
      report.dropped_faces.add(f);
      continue;
    }
    const auto& [a, b, c] = tris[f];
    if (a == b || b == c || c == a) {
      keep[f] = 0;
      report.repeated_index_faces.add(f);
    }
  }
  {
    std::vector<std::pair<Triangle, std::uint32_t>> sorted;
    sorted.reserve(nf);
    for (std::uint32_t f = 0; f < nf; ++f)
      if (keep[f]) {
        Triangle t = tris[f];
        std::sort(t.begin(), t.end());
        sorted.push_back({t, f});
      }
    std::sort(sorted.begin(), sorted.end());
    std::vector<std::uint32_t> duplicates;
    for (std::size_t i = 1; i < sorted.size(); ++i)
      if (sorted[i].first == sorted[i - 1].first) duplicates.push_back(sorted[i].second);
    std::sort(duplicates.begin(), duplicates.end());
    for (std::uint32_t f : duplicates) {
      keep[f] = 0;
      report.duplicate_faces.add(f);
    }
  }

  // Gluing: every edge of two faces is glued, then the edges of more than two are cut into sheets.
  std::vector<std::uint32_t> glued(3 * nf, kInvalidIndex);
  std::vector<HalfedgeKey> keys;
  keys.reserve(3 * nf);
  for (std::uint32_t f = 0; f < nf; ++f)
    if (keep[f])
      for (std::uint32_t i = 0; i < 3; ++i) {
        const std::uint32_t a = tris[f][i], b = tris[f][(i + 1) % 3];
        keys.push_back({std::uint64_t(std::min(a, b)) << 32 | std::max(a, b), 3 * f + i});
      }
  std::sort(keys.begin(), keys.end(),
            [](const HalfedgeKey& x, const HalfedgeKey& y) { return x.edge != y.edge ? x.edge < y.edge : x.h < y.h; });
  std::vector<std::span<const HalfedgeKey>> crowded;  // edges of more than two faces
  {
    DisjointSets corners(3 * nf);
    DisjointSets sheets(nf);  // faces joined across two-face edges
    for (std::size_t begin = 0; begin < keys.size();) {
      std::size_t end = begin + 1;
      while (end < keys.size() && keys[end].edge == keys[begin].edge) ++end;
      if (end - begin == 2) {
        glue(glued, keys[begin].h, keys[begin + 1].h);
        join_corners(tris, keys[begin].h, keys[begin + 1].h, corners);
        sheets.unite(keys[begin].h / 3, keys[begin + 1].h / 3);
      } else if (end - begin > 2) {
        crowded.emplace_back(keys.data() + begin, end - begin);
      }
      begin = end;
    }
    std::vector<double> sheet_areas(nf, 0.0);  // by the sheet's root face
    for (std::uint32_t f = 0; f < nf; ++f)
      if (keep[f]) {
        const Vec3 &p0 = soup.positions[tris[f][0]], &p1 = soup.positions[tris[f][1]], &p2 = soup.positions[tris[f][2]];
        sheet_areas[sheets.find(f)] += 0.5 * (p1 - p0).cross(p2 - p0).norm();
      }
    std::vector<std::uint32_t> cut_first_faces;
    const FacesAround around(nv, tris, keep);
    const GlueCheck collides{tris, around, glued, corners};
    for (const std::span<const HalfedgeKey> group : crowded) {
      glue_around_edge(soup, tris, std::uint32_t(group[0].edge >> 32), std::uint32_t(group[0].edge & 0xffffffffu),
                       group, sheets, sheet_areas, glued, corners, collides);
      cut_first_faces.push_back(group[0].h / 3);  // the group is sorted by halfedge: its first face is lowest
      for (const HalfedgeKey& key : group) report.detached_face_sides += glued[key.h] == kInvalidIndex;
    }
    std::sort(cut_first_faces.begin(), cut_first_faces.end());
    for (std::uint32_t f : cut_first_faces) report.cut_edges.add(f);
  }

  // Orientation: breadth-first over the glued edges from each component's first face, which keeps its
  // orientation. A glued edge that would need its faces both ways (a Moebius band) is cut.
  auto same_direction = [&](std::uint32_t h, std::uint32_t g) { return tris[h / 3][h % 3] == tris[g / 3][g % 3]; };
  std::vector<char> flipped(nf, 0), visited(nf, 0);
  std::vector<std::uint32_t> queue;
  std::vector<std::uint32_t> orientation_cut_faces;
  for (std::uint32_t seed = 0; seed < nf; ++seed) {
    if (!keep[seed] || visited[seed]) continue;
    visited[seed] = 1;
    queue.assign(1, seed);
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      const std::uint32_t f = queue[qi];
      for (std::uint32_t i = 0; i < 3; ++i) {
        const std::uint32_t h = 3 * f + i, g = glued[h];
        if (g == kInvalidIndex) continue;
        const std::uint32_t fg = g / 3;
        const char need = char(flipped[f] ^ char(same_direction(h, g)));
        if (!visited[fg]) {
          visited[fg] = 1;
          flipped[fg] = need;
          queue.push_back(fg);
        } else if (flipped[fg] != need) {
          glued[h] = glued[g] = kInvalidIndex;
          orientation_cut_faces.push_back(std::min(f, fg));
        }
      }
    }
  }
  std::sort(orientation_cut_faces.begin(), orientation_cut_faces.end());
  for (std::uint32_t f : orientation_cut_faces) report.orientation_cuts.add(f);

  // Components across the glued edges, and the small ones dropped.
  DisjointSets components(nf);
  for (std::uint32_t h = 0; h < 3 * nf; ++h)
    if (glued[h] != kInvalidIndex) components.unite(h / 3, glued[h] / 3);
  if (options.min_component_faces > 1) {
    std::vector<std::uint32_t> size(nf, 0);
    for (std::uint32_t f = 0; f < nf; ++f)
      if (keep[f]) ++size[components.find(f)];
    for (std::uint32_t f = 0; f < nf; ++f)
      if (keep[f] && size[f] > 0 && size[f] < options.min_component_faces) {
        ++report.dropped_components;
        report.dropped_component_faces += size[f];
      }
    for (std::uint32_t f = 0; f < nf; ++f)
      if (keep[f] && size[components.find(f)] < options.min_component_faces) keep[f] = 0;
  }
  if (options.interval_emin > 0 && options.interval_emax >= options.interval_emin) {
    std::vector<double> area(nf, 0.0), boundary(nf, 0.0);  // by the component's root face
    for (std::uint32_t f = 0; f < nf; ++f) {
      if (!keep[f]) continue;
      const std::uint32_t root = components.find(f);
      const Vec3 &p0 = soup.positions[tris[f][0]], &p1 = soup.positions[tris[f][1]], &p2 = soup.positions[tris[f][2]];
      area[root] += 0.5 * (p1 - p0).cross(p2 - p0).norm();
      for (std::uint32_t i = 0; i < 3; ++i)
        if (glued[3 * f + i] == kInvalidIndex)
          boundary[root] += (soup.positions[tris[f][(i + 1) % 3]] - soup.positions[tris[f][i]]).norm();
    }
    std::vector<char> narrow(nf, 0);
    for (std::uint32_t f = 0; f < nf; ++f)
      if (keep[f] && components.find(f) == f)
        narrow[f] = too_small_for_interval(area[f], boundary[f], options.interval_emin, options.interval_emax);
    std::vector<char> counted(nf, 0);
    for (std::uint32_t f = 0; f < nf; ++f) {  // ascending: each component is named by its lowest face
      if (!keep[f]) continue;
      const std::uint32_t root = components.find(f);
      if (!narrow[root]) continue;
      if (!counted[root]) report.narrow_components.add(f);
      counted[root] = 1;
      ++report.narrow_component_faces;
      keep[f] = 0;
    }
  }

  // Vertex copies: the corners of a vertex joined across glued edges share a copy; each such group is one
  // output vertex. Output vertices are ordered by input vertex, then by the group's first corner.
  DisjointSets corners(3 * nf);
  for (std::uint32_t h = 0; h < 3 * nf; ++h)
    if (glued[h] != kInvalidIndex && glued[h] > h && keep[h / 3]) join_corners(tris, h, glued[h], corners);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> groups;  // (input vertex, root corner)
  for (std::uint32_t c = 0; c < 3 * nf; ++c)
    if (keep[c / 3] && corners.find(c) == c) groups.push_back({tris[c / 3][c % 3], c});
  std::sort(groups.begin(), groups.end());
  std::vector<std::uint32_t> id_of_root(3 * nf, kInvalidIndex);
  result.vertex_origin.reserve(groups.size());
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const auto [v, root] = groups[k];
    id_of_root[root] = std::uint32_t(k);
    result.vertex_origin.push_back(v);
    if (k > 0 && groups[k - 1].first == v) ++report.added_vertices;
  }
  for (std::size_t k = 1; k < groups.size(); ++k)
    if (groups[k].first == groups[k - 1].first && (k < 2 || groups[k - 2].first != groups[k].first))
      report.split_vertices.add(groups[k].first);

  // The output soup.
  result.soup.positions.reserve(result.vertex_origin.size());
  for (std::uint32_t v : result.vertex_origin) result.soup.positions.push_back(soup.positions[v]);
  std::size_t referenced_before = 0;
  for (char r : referenced) referenced_before += r != 0;
  report.dropped_unreferenced_vertices = nv - referenced_before;
  const double area_floor = 1e-12 * diagonal * diagonal;
  for (std::uint32_t f = 0; f < nf; ++f) {
    if (!keep[f]) continue;
    Triangle t;
    for (std::uint32_t i = 0; i < 3; ++i) t[i] = id_of_root[corners.find(3 * f + i)];
    if (flipped[f]) {
      std::swap(t[1], t[2]);
      ++report.flipped_faces;
    }
    const auto& q = result.soup.positions;
    if (0.5 * (q[t[1]] - q[t[0]]).cross(q[t[2]] - q[t[0]]).norm() <= area_floor) report.zero_area_faces.add(f);
    result.soup.triangles.push_back(t);
    attempt.face_origin.push_back(f);
  }
  return attempt;
}

/// Output faces to leave out in another attempt: on each edge of the output that more than two faces share,
/// or two faces traverse the same way, all but the lowest face. (That happens only where the faces cut
/// loose at an edge are joined again to the kept ones around both of its ends.) Empty when the output is an
/// oriented manifold.
std::vector<std::uint32_t> faces_on_bad_edges(const TriangleSoup& soup) {
  std::vector<HalfedgeKey> keys;
  keys.reserve(3 * soup.triangles.size());
  for (std::uint32_t f = 0; f < soup.triangles.size(); ++f)
    for (std::uint32_t i = 0; i < 3; ++i) {
      const std::uint32_t a = soup.triangles[f][i], b = soup.triangles[f][(i + 1) % 3];
      keys.push_back({std::uint64_t(std::min(a, b)) << 32 | std::max(a, b), 3 * f + i});
    }
  std::sort(keys.begin(), keys.end(),
            [](const HalfedgeKey& x, const HalfedgeKey& y) { return x.edge != y.edge ? x.edge < y.edge : x.h < y.h; });
  std::vector<std::uint32_t> bad;
  for (std::size_t begin = 0; begin < keys.size();) {
    std::size_t end = begin + 1;
    while (end < keys.size() && keys[end].edge == keys[begin].edge) ++end;
    const auto from = [&](std::size_t k) { return soup.triangles[keys[k].h / 3][keys[k].h % 3]; };
    const bool same_way = end - begin == 2 && from(begin) == from(begin + 1);
    if (end - begin > 2 || same_way)
      for (std::size_t k = begin + 1; k < end; ++k) bad.push_back(keys[k].h / 3);
    begin = end;
  }
  std::sort(bad.begin(), bad.end());
  bad.erase(std::unique(bad.begin(), bad.end()), bad.end());
  return bad;
}

}  // namespace

RepairResult repair_soup(const TriangleSoup& soup, const RepairOptions& options) {
  EVENMESH_CHECK(std::all_of(soup.triangles.begin(), soup.triangles.end(),
                             [&](const Triangle& t) {
                               return std::max({t[0], t[1], t[2]}) < soup.positions.size();
                             }),
                 "soup index out of range");
  if (!std::isfinite(options.weld_tolerance)) throw InputError("the weld tolerance must be a finite number");
  // Each further attempt leaves out at least one more face, so this ends; on real inputs the first attempt
  // is the last.
  std::vector<char> excluded(soup.triangles.size(), 0);
  for (;;) {
    Attempt attempt = repair_once(soup, options, excluded);
    const std::vector<std::uint32_t> bad = faces_on_bad_edges(attempt.result.soup);
    if (bad.empty()) {
      if (attempt.result.soup.triangles.empty()) {
        const RepairReport& r = attempt.result.report;
        if (r.narrow_components.count > 0)
          throw InputError("no faces are left after the repair: every component (" +
                           std::to_string(r.narrow_components.count) + ") is too small for the interval [" +
                           std::to_string(options.interval_emin) + ", " + std::to_string(options.interval_emax) + "]");
        throw InputError("no faces are left after the repair");
      }
      return std::move(attempt.result);
    }
    for (std::uint32_t f : bad) excluded[attempt.face_origin[f]] = 1;
  }
}

std::vector<std::uint32_t> repaired_copies(const RepairResult& repair, std::uint32_t input_vertex) {
  std::vector<std::uint32_t> copies;
  if (input_vertex >= repair.weld_target.size()) return copies;
  const std::uint32_t v = repair.weld_target[input_vertex];
  // vertex_origin is sorted (output vertices are ordered by the input vertex they copy).
  const auto range = std::equal_range(repair.vertex_origin.begin(), repair.vertex_origin.end(), v);
  for (auto it = range.first; it != range.second; ++it)
    copies.push_back(std::uint32_t(it - repair.vertex_origin.begin()));
  return copies;
}

std::vector<std::array<std::uint32_t, 2>> map_edges_through_repair(
    const RepairResult& repair, std::span<const std::array<std::uint32_t, 2>> input_edges) {
  // Repaired edges (low id first) by the pair of input vertices they join, for the pairs asked for.
  auto origin_key = [](std::uint32_t a, std::uint32_t b) {
    return std::uint64_t(std::min(a, b)) << 32 | std::max(a, b);
  };
  std::unordered_map<std::uint64_t, std::vector<std::array<std::uint32_t, 2>>> by_origin;
  for (const auto& [i, j] : input_edges)
    if (i < repair.weld_target.size() && j < repair.weld_target.size())
      by_origin[origin_key(repair.weld_target[i], repair.weld_target[j])];
  for (const Triangle& t : repair.soup.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = std::min(t[k], t[(k + 1) % 3]), b = std::max(t[k], t[(k + 1) % 3]);
      const auto it = by_origin.find(origin_key(repair.vertex_origin[a], repair.vertex_origin[b]));
      if (it != by_origin.end()) it->second.push_back({a, b});
    }
  for (auto& [key, list] : by_origin) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  std::vector<std::array<std::uint32_t, 2>> mapped;
  for (const auto& [i, j] : input_edges) {
    const std::vector<std::uint32_t> ci = repaired_copies(repair, i), cj = repaired_copies(repair, j);
    if (ci.empty() || cj.empty()) {
      mapped.push_back({ci.empty() ? kInvalidIndex : ci[0], cj.empty() ? kInvalidIndex : cj[0]});
      continue;
    }
    const auto it = by_origin.find(origin_key(repair.weld_target[i], repair.weld_target[j]));
    if (it == by_origin.end() || it->second.empty() || repair.weld_target[i] == repair.weld_target[j]) {
      mapped.push_back({ci[0], cj[0]});
      continue;
    }
    for (const auto& e : it->second) mapped.push_back(e);
  }
  return mapped;
}

}  // namespace evenmesh
