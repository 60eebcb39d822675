// The fit: vertices moved off the input surface so that the output straddles it (engine/remesh/fit.h).
#include "engine/remesh/fit.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/geometry/bvh.h"
#include "engine/geometry/triangle.h"
#include "engine/remesh/local_intersections.h"
#include "engine/remesh/projection.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <numbers>
#include <vector>

namespace evenmesh {

namespace {

using Mat3 = Eigen::Matrix3d;

/// Halvings of a vertex's move before it is dropped.
constexpr int kHalvings = 8;
/// No edge of a moved vertex's faces may fold past this angle unless it was folded before: the fold
/// guard's angle of the iterations (RemeshOptions::fold_guard_angle).
constexpr double kFoldAngleDeg = 90;

/// What the samples on one output face contribute to the quadratic, all along the face's normal n_f:
/// with u the normal components (n_f·d) of the displacements of the face's three corners,
///   E_f(u) = uᵀ S u − 2 qᵀ u + const,   S = Σ b bᵀ,   q = Σ r b,
/// summed over the face's samples (barycentric b on the face, r the signed gap along n_f).
struct FaceTerms {
  std::array<float, 6> s{};  // S00 S01 S02 S11 S12 S22 (single precision: 36 bytes per face, not 72)
  std::array<float, 3> q{};

  void add(const Vec3& b, double r) {
    s[0] += float(b[0] * b[0]), s[1] += float(b[0] * b[1]), s[2] += float(b[0] * b[2]);
    s[3] += float(b[1] * b[1]), s[4] += float(b[1] * b[2]), s[5] += float(b[2] * b[2]);
    q[0] += float(r * b[0]), q[1] += float(r * b[1]), q[2] += float(r * b[2]);
  }
  [[nodiscard]] static int index(int i, int j) {
    static constexpr int kIndex[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    return kIndex[i][j];
  }
  [[nodiscard]] double entry(int i, int j) const { return s[index(i, j)]; }
  /// Row i of S u.
  [[nodiscard]] double times_row(int i, const std::array<double, 3>& u) const {
    return double(s[index(i, 0)]) * u[0] + double(s[index(i, 1)]) * u[1] + double(s[index(i, 2)]) * u[2];
  }
};

/// Barycentric coordinates of the three samples on each output face: near each corner, inside the face.
const std::array<Vec3, 3> kOutputPattern = {Vec3(2.0 / 3, 1.0 / 6, 1.0 / 6), Vec3(1.0 / 6, 2.0 / 3, 1.0 / 6),
                                            Vec3(1.0 / 6, 1.0 / 6, 2.0 / 3)};

/// The j-th of the k² centroids of a k×k subdivision of triangle abc, row by row: row i holds the
/// upward sub-triangles (i, 0 .. k-i-1) with the downward ones between them.
Vec3 lattice_point(const Vec3& a, const Vec3& b, const Vec3& c, std::uint32_t k, std::uint32_t j) {
  std::uint32_t row = 0;
  while (j >= 2 * (k - row) - 1) j -= 2 * (k - row) - 1, ++row;
  const std::uint32_t column = j / 2;
  const double shift = j % 2 == 0 ? 1.0 / 3 : 2.0 / 3;
  const double u = (row + shift) / k, w = (column + shift) / k;
  return a + u * (b - a) + w * (c - a);
}

/// The input's samples, fixed for the stage and computed when asked (they are not stored): its vertices
/// (all of them when the output has at least as many, else an evenly spread share in index order), then,
/// on each face, the centroids of a k×k subdivision with k² close to the face's expected count. Faces
/// expecting less than one sample get their centroid by systematic sampling in index order (a running
/// sum of the expected counts).
class InputSamples {
 public:
  InputSamples(const TriangleBvh& input, double per_area, std::size_t output_vertices) : input_(input) {
    const std::span<const Vec3> p = input.positions();
    const std::span<const Triangle> t = input.triangles();
    std::vector<double> expected(t.size());
    parallel_for(std::size_t(0), t.size(),
                 [&](std::size_t f) { expected[f] = per_area * triangle_area(p[t[f][0]], p[t[f][1]], p[t[f][2]]); });
    std::vector<std::uint32_t> count(t.size());
    double running = 0;
    for (std::size_t f = 0; f < t.size(); ++f) {
      if (expected[f] >= 1) {
        const double k = std::min(1024.0, std::max(1.0, std::round(std::sqrt(expected[f]))));
        count[f] = std::uint32_t(k * k);
      } else {
        const double next = running + expected[f];
        count[f] = std::floor(next) > std::floor(running) ? 1 : 0;
        running = next;
      }
    }
    on_faces_ = exclusive_scan(count, face_offset_);
    std::vector<std::uint32_t> first_face(p.size(), kInvalidIndex);
    for (std::size_t f = t.size(); f-- > 0;)
      for (const std::uint32_t v : t[f]) first_face[v] = std::uint32_t(f);
    const double rate = std::min(1.0, double(output_vertices) / double(std::max<std::size_t>(1, p.size())));
    running = 0;
    for (std::size_t v = 0; v < p.size(); ++v) {
      const double next = running + rate;
      if (std::floor(next) > std::floor(running) && first_face[v] != kInvalidIndex) {
        vertices_.push_back(std::uint32_t(v));
        vertex_faces_.push_back(first_face[v]);
      }
      running = next;
    }
  }

  [[nodiscard]] std::size_t size() const { return vertices_.size() + on_faces_; }
  /// The input face sample i lies on (for a vertex: the first face that uses it).
  [[nodiscard]] std::uint32_t face(std::size_t i) const {
    return i < vertices_.size() ? vertex_faces_[i] : face_of_face_sample(i - vertices_.size());
  }
  [[nodiscard]] Vec3 point(std::size_t i) const {
    const std::span<const Vec3> p = input_.positions();
    if (i < vertices_.size()) return p[vertices_[i]];
    i -= vertices_.size();
    const std::uint32_t f = face_of_face_sample(i);
    const Triangle& t = input_.triangles()[f];
    const std::uint32_t count = face_offset_[f + 1] - face_offset_[f];
    const auto k = std::uint32_t(std::lround(std::sqrt(double(count))));
    return lattice_point(p[t[0]], p[t[1]], p[t[2]], k, std::uint32_t(i) - face_offset_[f]);
  }

 private:
  /// The face of the i-th sample on faces: the last face whose offset is at most i (a search, where a
  /// table of the samples' faces would hold 4 bytes per sample, more than the rest of this class).
  [[nodiscard]] std::uint32_t face_of_face_sample(std::size_t i) const {
    const auto it = std::upper_bound(face_offset_.begin(), face_offset_.end(), std::uint32_t(i));
    return std::uint32_t(it - face_offset_.begin() - 1);
  }

  const TriangleBvh& input_;
  std::vector<std::uint32_t> vertices_, vertex_faces_;
  std::vector<std::uint32_t> face_offset_;  // per input face (and one past the last): its first sample on faces
  std::uint32_t on_faces_ = 0;              // samples on faces
};

class Fit {
 public:
  Fit(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax, const FitOptions& options)
      : mesh_(mesh),
        reference_(reference),
        emin_(emin),
        emax_(emax),
        options_(options),
        nv_(mesh.vertex_capacity()),
        nf_(mesh.face_capacity()) {}

  /// The intersecting pairs as the last round left them (with the guard), moved out.
  [[nodiscard]] std::vector<FacePair> take_crossings() { return std::move(crossings_); }

  FitStats run(const Checkpoint& checkpoint) {
    FitStats stats;
    const std::vector<Vec3> start(mesh_.positions().begin(), mesh_.positions().end());
    mark_fixed();
    const double area = deterministic_reduce(
        std::uint32_t(0), nf_, 0.0, [&](double& acc, std::uint32_t f) { acc += 0.5 * face_vector(FaceId(f)).norm(); },
        [](double a, double b) { return a + b; });
    if (!(area > 0)) return stats;
    const InputSamples samples(reference_.triangles(), options_.samples_per_face * nf_ / area, nv_);
    stats.input_samples = samples.size();
    stats.output_samples = std::size_t(3) * nf_;
    if (checkpoint) checkpoint();

    for (int round = 0; round < options_.rounds; ++round) {
      const double gap = pair_samples(samples);
      if (round == 0) stats.sample_distance_before = gap;
      stats.sample_distance_last = gap;
      if (checkpoint) checkpoint();
      solve();
      if (checkpoint) checkpoint();
      stats.held_moves += apply(stats.crossing_drops);
      ++stats.rounds;
    }

    double sum = 0;
    for (std::uint32_t v = 0; v < nv_; ++v) {
      const double d = (mesh_.positions()[v] - start[v]).norm();
      if (d == 0) continue;
      ++stats.moved_vertices;
      sum += d;
      stats.max_move = std::max(stats.max_move, d);
    }
    stats.mean_move = stats.moved_vertices ? sum / double(stats.moved_vertices) : 0;
    return stats;
  }

 private:
  [[nodiscard]] Vec3 face_vector(FaceId f) const {
    const std::span<const Vec3> p = mesh_.positions();
    return area_vector2(p[mesh_.face_vertex(f, 0).idx()], p[mesh_.face_vertex(f, 1).idx()],
                        p[mesh_.face_vertex(f, 2).idx()]);
  }
  [[nodiscard]] double length(HalfedgeId h) const {
    return (mesh_.position(mesh_.to_vertex(h)) - mesh_.position(mesh_.from_vertex(h))).norm();
  }
  [[nodiscard]] bool inside(double l) const { return l >= emin_ && l <= emax_; }

  /// Curve, locked and isolated vertices stay, and so do both ends of an edge outside the interval (the
  /// stage must not make such an edge worse, and it has no way to make it better) and the neighbours of
  /// a feature vertex (the faces along a kept crease lie on the input's flat sides already; lifting their
  /// far corners off them bent the sides of a remeshed cube, which a second remesh then followed).
  void mark_fixed() {
    fixed_.assign(nv_, 0);
    parallel_for(std::uint32_t(0), nv_, [&](std::uint32_t vi) {
      const VertexId v(vi);
      if (mesh_.is_deleted(v) || mesh_.is_isolated(v) || mesh_.on_curve(v) ||
          (mesh_.vertex_flags(v) & kVertexLocked) != 0) {
        fixed_[vi] = 1;
        return;
      }
      mesh_.for_each_outgoing(v, [&](HalfedgeId h) {
        if (!inside(length(h)) || (mesh_.vertex_flags(mesh_.to_vertex(h)) & kVertexFeature) != 0) fixed_[vi] = 1;
      });
    });
  }

  /// Pairs every sample with its closest point on the other surface and folds the pairs into the faces'
  /// terms. Returns the mean distance of the pairs.
  ///
  /// Each sample walks on the other surface from a face near it (ReferenceSurface::closest_point_near: a
  /// local minimum, several times cheaper than a BVH query, and on the sheet the sample came from); the
  /// BVH answers where a walk gives up. An output sample starts from the input face of its corner, found
  /// by walking from last round's (by the BVH in the first round); an input sample from the output face it
  /// was paired with last round (in the first, from an output face paired with its input face).
  double pair_samples(const InputSamples& input) {
    // Built first, so that its build's own peak does not come on top of the faces' terms.
    const ReferenceSurface output(mesh_);
    normal_.resize(nf_);
    parallel_for(std::uint32_t(0), nf_, [&](std::uint32_t f) {
      const Vec3 n = face_vector(FaceId(f));
      const double len = n.norm();
      normal_[f] = len > 0 ? Vec3(n / len) : Vec3::Zero();
    });
    terms_.assign(nf_, FaceTerms{});
    const std::span<const Vec3> p = mesh_.positions();
    const bool first_round = vertex_hints_.empty();
    vertex_hints_.resize(nv_);
    parallel_for(
        std::uint32_t(0), nv_,
        [&](std::uint32_t v) {
          ClosestHit h = first_round ? ClosestHit{} : reference_.closest_point_near(p[v], vertex_hints_[v]);
          if (!h.valid()) h = reference_.triangles().closest_point(p[v]);
          vertex_hints_[v] = h.face;
        },
        256);

    // Output to input: three points on each output face. The first round also notes, for each input face,
    // the smallest output face that a sample found it from (a minimum: the same for any schedule).
    std::vector<std::uint32_t> face_of_input(input_hints_.empty() ? reference_.triangles().triangles().size() : 0,
                                             kInvalidIndex);
    double gap = deterministic_reduce(
        std::uint32_t(0), nf_, 0.0,
        [&](double& acc, std::uint32_t f) {
          const FaceId face(f);
          for (int k = 0; k < 3; ++k) {
            const Vec3 q = kOutputPattern[k][0] * p[mesh_.face_vertex(face, 0).idx()] +
                           kOutputPattern[k][1] * p[mesh_.face_vertex(face, 1).idx()] +
                           kOutputPattern[k][2] * p[mesh_.face_vertex(face, 2).idx()];
            const FaceId start = vertex_hints_[mesh_.face_vertex(face, k).idx()];
            ClosestHit h = reference_.closest_point_near(q, start);
            if (!h.valid()) h = reference_.triangles().closest_point(q, start);
            terms_[f].add(kOutputPattern[k], (h.point - q).dot(normal_[f]));
            acc += h.distance;
            if (!face_of_input.empty()) {
              std::atomic_ref<std::uint32_t> slot(face_of_input[h.face.idx()]);
              std::uint32_t seen = slot.load(std::memory_order_relaxed);
              while (f < seen && !slot.compare_exchange_weak(seen, f, std::memory_order_relaxed)) {
              }
            }
          }
        },
        [](double a, double b) { return a + b; }, 256);
    if (input_hints_.empty()) {
      input_hints_.resize(input.size());
      parallel_for(std::size_t(0), input.size(),
                   [&](std::size_t i) { input_hints_[i] = FaceId(face_of_input[input.face(i)]); });
    }
    face_of_input = std::vector<std::uint32_t>();

    // Input to output, in chunks: paired in parallel, then folded into the faces' terms serially in
    // sample order, so that each face's sums have a fixed order.
    constexpr std::size_t kChunk = std::size_t(1) << 16;
    std::vector<ClosestHit> hits;
    for (std::size_t begin = 0; begin < input.size(); begin += kChunk) {
      const std::size_t end = std::min(input.size(), begin + kChunk);
      hits.resize(end - begin);
      parallel_for(
          begin, end,
          [&](std::size_t i) {
            const Vec3 q = input.point(i);
            ClosestHit h = output.closest_point_near(q, input_hints_[i]);
            if (!h.valid()) h = output.triangles().closest_point(q, input_hints_[i]);
            input_hints_[i] = h.face;
            hits[i - begin] = h;
          },
          256);
      for (std::size_t i = begin; i < end; ++i) {
        const ClosestHit& h = hits[i - begin];
        if (!h.valid()) continue;
        const std::uint32_t f = h.face.idx();
        terms_[f].add(h.barycentric, (input.point(i) - h.point).dot(normal_[f]));
        gap += h.distance;
      }
    }
    const std::size_t pairs = std::size_t(3) * nf_ + input.size();
    return pairs ? gap / double(pairs) : 0;
  }

  /// y = H x for the quadratic of the round (fixed vertices: the identity), vertex by vertex over its faces
  /// in a fixed order. Each face's product S u is formed again at each of its corners (three times the
  /// arithmetic of forming it once, but no array of 24 bytes per face).
  void multiply(const std::vector<Vec3>& x, std::vector<Vec3>& y) {
    parallel_for(std::uint32_t(0), nv_, [&](std::uint32_t v) {
      if (fixed_[v]) {
        y[v] = x[v];
        return;
      }
      Vec3 sum = options_.stiffness * x[v];
      mesh_.for_each_outgoing(VertexId(v), [&](HalfedgeId h) {
        const FaceId face = Mesh::face(h);
        const std::uint32_t f = face.idx();
        std::array<double, 3> u;
        for (int k = 0; k < 3; ++k) u[k] = normal_[f].dot(x[mesh_.face_vertex(face, k).idx()]);
        sum += terms_[f].times_row(int(h.idx() % 3), u) * normal_[f];
      });
      y[v] = sum;
    });
  }

  [[nodiscard]] double dot(const std::vector<Vec3>& a, const std::vector<Vec3>& b) const {
    return deterministic_reduce(
        std::uint32_t(0), nv_, 0.0, [&](double& acc, std::uint32_t v) { acc += a[v].dot(b[v]); },
        [](double x, double y) { return x + y; });
  }

  /// Preconditioned conjugate gradients on H d = g, from d = 0, into move_. The preconditioner is the
  /// inverse of each vertex's 3×3 diagonal block (kept in single precision: 24 bytes per vertex, not 72).
  void solve() {
    std::vector<Vec3> r(nv_, Vec3::Zero());  // the residual, from g
    std::vector<std::array<float, 6>> inverse(nv_);
    parallel_for(std::uint32_t(0), nv_, [&](std::uint32_t v) {
      Mat3 block = Mat3::Identity();
      if (!fixed_[v]) {
        block = options_.stiffness * Mat3::Identity();
        Vec3 rhs = Vec3::Zero();
        mesh_.for_each_outgoing(VertexId(v), [&](HalfedgeId h) {
          const std::uint32_t f = Mesh::face(h).idx();
          const int c = int(h.idx() % 3);
          block += double(terms_[f].entry(c, c)) * normal_[f] * normal_[f].transpose();
          rhs += double(terms_[f].q[c]) * normal_[f];
        });
        r[v] = rhs;
      }
      const Mat3 m = block.inverse();
      inverse[v] = {float(m(0, 0)), float(m(0, 1)), float(m(0, 2)), float(m(1, 1)), float(m(1, 2)), float(m(2, 2))};
    });
    move_.assign(nv_, Vec3::Zero());
    // The preconditioned residual z = M r is formed where it is used, not stored.
    const auto preconditioned = [&](std::uint32_t v) {
      const std::array<float, 6>& m = inverse[v];
      const Vec3& x = r[v];
      return Vec3(m[0] * x[0] + m[1] * x[1] + m[2] * x[2], m[1] * x[0] + m[3] * x[1] + m[4] * x[2],
                  m[2] * x[0] + m[4] * x[1] + m[5] * x[2]);
    };
    const auto residual_dot = [&] {
      return deterministic_reduce(
          std::uint32_t(0), nv_, 0.0, [&](double& acc, std::uint32_t v) { acc += r[v].dot(preconditioned(v)); },
          [](double a, double b) { return a + b; });
    };
    std::vector<Vec3> d(nv_), hd(nv_);
    parallel_for(std::uint32_t(0), nv_, [&](std::uint32_t v) { d[v] = preconditioned(v); });
    double rz = residual_dot();
    const double stop = 1e-12 * std::max(rz, 0.0);
    for (int it = 0; it < options_.cg_iterations && rz > stop && rz > 0; ++it) {
      multiply(d, hd);
      const double dhd = dot(d, hd);
      if (!(dhd > 0)) break;
      const double alpha = rz / dhd;
      parallel_for(std::uint32_t(0), nv_, [&](std::uint32_t v) {
        move_[v] += alpha * d[v];
        r[v] -= alpha * hd[v];
      });
      const double rz_next = residual_dot();
      const double beta = rz_next / rz;
      rz = rz_next;
      parallel_for(std::uint32_t(0), nv_, [&](std::uint32_t v) { d[v] = preconditioned(v) + beta * d[v]; });
    }
    terms_ = std::vector<FaceTerms>();  // paired afresh next round
  }

  /// Applies move_ with the safeguards of the header; returns the moves held back and adds the moves
  /// dropped for a crossing to `crossing_drops`.
  std::size_t apply(std::size_t& crossing_drops) {
    const std::vector<Vec3> before(mesh_.positions().begin(), mesh_.positions().end());
    // The faces' area vectors before the round's moves, as the round's unit normals times their lengths.
    std::vector<Vec3> was_vector(nf_);
    parallel_for(std::uint32_t(0), nf_, [&](std::uint32_t f) {
      was_vector[f] = Vec3(normal_[f] * face_vector(FaceId(f)).norm());
    });
    normal_ = std::vector<Vec3>();  // the round's; the next one computes its own
    // The cap: a share of the mean edge length.
    parallel_for(std::uint32_t(0), nv_, [&](std::uint32_t v) {
      if (fixed_[v]) {
        move_[v] = Vec3::Zero();
        return;
      }
      double sum = 0;
      int n = 0;
      mesh_.for_each_outgoing(VertexId(v), [&](HalfedgeId h) {
        sum += length(h);
        ++n;
      });
      const double cap = options_.max_move * sum / std::max(n, 1);
      const double len = move_[v].norm();
      if (len > cap) move_[v] *= cap / len;
    });
    std::vector<double> scale(nv_, 1.0);
    std::vector<std::uint8_t> held(nv_, 0);
    const double cos_turn = std::cos(options_.max_face_turn_deg * std::numbers::pi / 180);
    std::span<Vec3> p = mesh_.positions();
    parallel_for(std::uint32_t(0), nv_, [&](std::uint32_t v) { p[v] = before[v] + move_[v]; });
    // The faces' area vectors at the positions as they stand, kept up to date as moves are halved: each
    // check reads a vertex's faces and their neighbours, about 24 faces, which computed afresh for every check
    // were a large share of the stage's instructions (bench/README.md, "Fit").
    std::vector<Vec3> now;
    const auto compute_now = [&] {
      now.resize(nf_);
      parallel_for(std::uint32_t(0), nf_, [&](std::uint32_t f) { now[f] = face_vector(FaceId(f)); });
    };
    compute_now();
    // Whether v's move, as it stands, puts one of its edges outside the interval, turns one of its faces
    // too far, or folds an edge of its faces past kFoldAngleDeg that was not folded (a fixed vertex, or one
    // already back where it was, never does: its neighbours see it). Before-normals are the round's.
    const double cos_fold = std::cos(kFoldAngleDeg * std::numbers::pi / 180);
    const auto was = [&](FaceId f) -> const Vec3& { return was_vector[f.idx()]; };
    const auto violates = [&](std::uint32_t v) {
      if (fixed_[v] || scale[v] == 0) return false;
      bool bad = false;
      mesh_.for_each_outgoing(VertexId(v), [&](HalfedgeId h) {
        const FaceId f = Mesh::face(h);
        const Vec3& n = now[f.idx()];
        bad = !inside(length(h)) || turns_more(n, was(f), cos_turn);
        for (int k = 0; k < 3 && !bad; ++k) {
          const HalfedgeId e = Mesh::halfedge(f, k);
          if (mesh_.is_boundary(e)) continue;
          const FaceId g = Mesh::face(mesh_.opposite(e));
          bad = edge_folds(was(f), was(g), n, now[g.idx()], cos_fold, (mesh_.halfedge_flags(e) & kEdgeFeature) != 0);
        }
        return !bad;
      });
      return bad;
    };
    // Sets the moves of `vertices` to `factor` times their scale (0: dropped) and returns those of them and
    // of their neighbours that now offend (only they can).
    const auto rescale = [&](const std::vector<std::uint32_t>& vertices, double factor) {
      std::vector<std::uint32_t> next;
      for (const std::uint32_t v : vertices) {
        held[v] = 1;
        scale[v] *= factor;
        p[v] = before[v] + scale[v] * move_[v];
        next.push_back(v);
        mesh_.for_each_neighbor(VertexId(v), [&](VertexId u) { next.push_back(u.idx()); });
      }
      for (const std::uint32_t v : vertices)
        mesh_.for_each_face(VertexId(v), [&](FaceId f) {
          now[f.idx()] = face_vector(f);
          return true;
        });
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      std::vector<std::uint32_t> offending;
      for (const std::uint32_t v : next)
        if (violates(v)) offending.push_back(v);
      return offending;
    };
    // Halves the offending moves, and what that makes offend in turn; the ones still offending after
    // kHalvings - 1 halvings are dropped.
    const auto settle = [&](std::vector<std::uint32_t> check) {
      for (int attempt = 1; !check.empty(); ++attempt) check = rescale(check, attempt >= kHalvings ? 0.0 : 0.5);
    };
    settle(parallel_filter(std::uint32_t(0), nv_, violates));
    while (options_.intersection_guard) {
      // The pairs the round made (not pairs at the round's start positions): their moved corners go back;
      // with every move dropped, none is left.
      // The count's index is the stage's largest array: `now` (as large) is set aside meanwhile.
      now = std::vector<Vec3>();
      std::vector<FacePair> pairs = find_self_intersections(mesh_).pairs;
      const std::vector<std::uint32_t> back = moved_corners_of_new_pairs(mesh_, before, pairs);
      if (back.empty()) {
        crossings_ = std::move(pairs);
        break;
      }
      crossing_drops += back.size();
      compute_now();
      settle(rescale(back, 0.0));
    }
    std::size_t count = 0;
    for (std::uint32_t v = 0; v < nv_; ++v) count += held[v];
    move_ = std::vector<Vec3>();
    return count;
  }

  Mesh& mesh_;
  const ReferenceSurface& reference_;
  double emin_, emax_;
  FitOptions options_;
  std::uint32_t nv_, nf_;
  std::vector<std::uint8_t> fixed_;
  std::vector<FacePair> crossings_;  // the intersecting pairs as the last round left them (with the guard)
  std::vector<Vec3> normal_;         // unit face normals at the round's start (zero for a degenerate face)
  std::vector<FaceTerms> terms_;
  std::vector<Vec3> move_;
  std::vector<FaceId> vertex_hints_;  // per output vertex: the input face it was closest to last round
  std::vector<FaceId> output_hints_;  // per output sample: the input face it was paired with in the first round
  std::vector<FaceId> input_hints_;   // per input sample: the output face it was paired with last round
};

}  // namespace

FitStats fit_to_reference(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax,
                          const FitOptions& options, const Checkpoint& checkpoint, std::vector<FacePair>* crossings) {
  if (!options.enabled || options.rounds <= 0 || mesh.num_faces() == 0) return {};
  EVENMESH_CHECK(!mesh.has_garbage(), "fit_to_reference needs a compacted mesh");
  Fit fit(mesh, reference, emin, emax, options);
  const FitStats stats = fit.run(checkpoint);
  if (crossings && options.intersection_guard) *crossings = fit.take_crossings();
  return stats;
}

}  // namespace evenmesh
