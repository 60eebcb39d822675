#pragma once
// Global topology (boundary loops, components, Euler characteristic, genus) and local neighbourhoods
// (k-rings of a vertex, n-th stars of an edge) of a Mesh.

#include "engine/mesh/adjacency.h"
#include "engine/mesh/mesh.h"

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

namespace evenmesh {

/// Each boundary loop as its boundary halfedges in order (following the face orientation). Loops are
/// listed by their smallest halfedge id. O(F).
std::vector<std::vector<HalfedgeId>> boundary_loops(const Mesh& mesh);

/// Component label per face slot (kInvalidIndex for deleted faces); labels are 0..count-1 in order of each
/// component's smallest face. Faces are connected through shared edges (on a manifold mesh this equals
/// connection through shared vertices). O(F).
std::vector<std::uint32_t> face_components(const Mesh& mesh, std::uint32_t* count = nullptr);

struct TopologySummary {
  std::size_t vertices = 0, faces = 0, edges = 0, boundary_edges = 0, boundary_loops = 0, components = 0;
  long long euler_characteristic = 0;  ///< V - E + F
  long long genus = 0;                 ///< sum over components of (2 - chi - b) / 2 (holes capped)
};
TopologySummary summarize_topology(const Mesh& mesh);

/// The neighbours of v across its feature edges (kEdgeFeature): the first two are stored in `ends`, and the
/// count of all is returned (a vertex inside a feature curve has exactly two).
int feature_neighbors(const Mesh& mesh, VertexId v, VertexId (&ends)[2]);

/// The neighbours of boundary vertex v along its boundary loop: the head of its outgoing boundary halfedge
/// (halfedge(v)) and the tail of its incoming one, which precedes the last outgoing halfedge of its fan.
/// Precondition: mesh.is_boundary(v).
void boundary_neighbors(const Mesh& mesh, VertexId v, VertexId& previous, VertexId& next);

/// A set of element ids (VertexId, FaceId, ...) over a mark per slot: insert is one load and one store, and
/// clear is O(1) (a new generation; the marks are wiped once every 2^32 - 1 clears). It costs 4 bytes per
/// slot, so it is meant as scratch for many small sets over one mesh (the smoothing's 2-ring sums, per
/// thread; the crossing checks' neighbourhoods), where hashing (SmallVertexSet) was most of the work; size it
/// with reserve() before use.
template <class IdType>
class MarkedIdSet {
 public:
  /// Room for ids below n (keeps the marks when already that large).
  void reserve(std::uint32_t n) {
    if (marks_.size() < n) marks_.resize(n, 0);
  }
  /// Inserts id (below the reserved size); returns false if it was already present.
  bool insert(IdType id) {
    std::uint32_t& mark = marks_[id.idx()];
    if (mark == generation_) return false;
    mark = generation_;
    return true;
  }
  void clear() {
    if (++generation_ == 0) {
      std::fill(marks_.begin(), marks_.end(), 0u);
      generation_ = 1;
    }
  }

 private:
  std::vector<std::uint32_t> marks_;
  std::uint32_t generation_ = 1;
};
using MarkedVertexSet = MarkedIdSet<VertexId>;
using MarkedFaceSet = MarkedIdSet<FaceId>;

/// A set of vertex ids with O(1) insert and lookup, cleared in O(size): open addressing over a power-of-two
/// table, grown on demand. Meant as per-thread scratch for neighbourhood gathering (no allocation once warm).
class SmallVertexSet {
 public:
  SmallVertexSet() { table_.assign(std::size_t(1) << bits_, kInvalidIndex); }
  /// Inserts v; returns false if it was already present.
  bool insert(VertexId v) {
    if (2 * (used_.size() + 1) > table_.size()) grow();
    const std::size_t mask = table_.size() - 1;
    for (std::size_t s = slot(v.idx());; s = (s + 1) & mask) {
      if (table_[s] == v.idx()) return false;
      if (table_[s] == kInvalidIndex) {
        table_[s] = v.idx();
        used_.push_back(std::uint32_t(s));
        return true;
      }
    }
  }
  [[nodiscard]] bool contains(VertexId v) const {
    const std::size_t mask = table_.size() - 1;
    for (std::size_t s = slot(v.idx());; s = (s + 1) & mask) {
      if (table_[s] == v.idx()) return true;
      if (table_[s] == kInvalidIndex) return false;
    }
  }
  void clear() {
    for (std::uint32_t s : used_) table_[s] = kInvalidIndex;
    used_.clear();
  }
  [[nodiscard]] std::size_t size() const { return used_.size(); }

 private:
  /// Fibonacci hashing: the high bits of the product, so ids that differ only in high bits (neighbours in
  /// a Morton-ordered mesh differ in low ones) still spread.
  [[nodiscard]] std::size_t slot(std::uint32_t v) const {
    return std::size_t((std::uint64_t(v) * 0x9E3779B97F4A7C15ULL) >> (64 - bits_));
  }
  void grow();
  int bits_ = 6;
  std::vector<std::uint32_t> table_;
  std::vector<std::uint32_t> used_;  // slots in use, for O(size) clear
};

/// Breadth-first neighbourhoods with reusable scratch. Results are in BFS order, which is deterministic
/// (neighbours are visited counter-clockwise from each vertex's stored halfedge).
class NeighborhoodCollector {
 public:
  struct Entry {
    VertexId vertex;
    int ring;  ///< graph distance from the seed set (seeds have ring 0)
  };

  /// The k-ring of v: every vertex at graph distance 1..k, with its distance. v itself is excluded.
  /// The span is valid until the next call.
  std::span<const Entry> k_ring(const Mesh& mesh, VertexId v, int k);
  /// The same from precomputed rows (same order, same result), several times faster for many rings.
  std::span<const Entry> k_ring(const VertexAdjacency& adjacency, VertexId v, int k);

  /// The n-th star of edge h (docs/method.md §3.1): S1 = the vertices of the one or two faces on the edge,
  /// S(r+1) = S(r) plus all neighbours of S(r). Entries of S1 have ring 0.
  const std::vector<Entry>& edge_star(const Mesh& mesh, HalfedgeId h, int n);

  /// The most recent result.
  [[nodiscard]] const std::vector<Entry>& entries() const { return entries_; }

 private:
  bool mark(VertexId v) { return seen_.insert(v); }
  void reset_marks() { seen_.clear(); }
  template <class Neighbors>
  void expand(Neighbors&& for_each_neighbor, int rings);
  std::vector<Entry> entries_;
  SmallVertexSet seen_;
};

}  // namespace evenmesh
