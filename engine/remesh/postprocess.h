#pragma once
// Post-processing (the paper's §3.3): local minimisation of an edge-length energy around each bad edge, the
// constrained pass (Eq. 2) in tangent planes, the free pass freely.
// Design: docs/method.md §3.1.

#include "engine/core/progress.h"
#include "engine/mesh/mesh.h"
#include "engine/remesh/options.h"
#include "engine/remesh/results.h"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace evenmesh {

enum class PostPassKind {
  kTangent,  ///< P_i = V_i + α_i T_i1 + β_i T_i2 (the paper's Eq. 2): 2 unknowns per vertex
  kFree,     ///< P_i = V_i + Δ_i: 3 unknowns per vertex
};

/// One post-processing pass: local minimisation of the edge-length energy
///     E1 = Σ_{i∈S} Σ_{j∈N(i)} ( |P_i − P_j|² − m² )²,   m = (emin + emax) / 2,
/// around each bad edge, with the region S the edge's n-th star minus the vertices held fixed.
///
/// 1. List the edges with |e| < emin or |e| > emax (strict), bad_before = their number.
/// 2. For each listed edge e compute S_n(e) (n = options.star_rings; options.star selects the iterated
///    star S_n of docs/method.md §3.1 or the distance-<=n neighbourhood of the endpoints). Its priority is the
///    number of bad edges with at least one endpoint (kTouching) or both endpoints (kInside) in S_n(e).
///    The list is sorted by priority, descending, ties by edge index; it is not updated during the pass.
/// 3. The free set of e is S(e) = S_n(e) minus boundary vertices, kVertexLocked vertices and, in the tangent
///    pass, vertices whose normal is zero. Its fixed ring is R(e) = N(S(e)) \ S(e).
/// 4. Each edge is processed in list order: it is skipped when S(e) is empty or (options.skip_good_edges)
///    when it is no longer bad; otherwise E1 over S(e) is minimised by non-linear CG (options.cg,
///    options.max_cg_iterations) with an exact quartic line search, and the positions of S(e) are written
///    back when E1 decreased. The tangent frames come from the angle-weighted unit vertex normals computed
///    once at the start of the pass.
///
/// Parallel and deterministic: the regions (W = S(e), R = R(e)) are coloured order-preservingly
/// (engine/schedule/coloring.h), so the colour classes, each run as one parallel loop, reproduce the serial
/// list order exactly; the resulting positions are bit-identical for any thread count.
///
/// Pre: the live part of the mesh is a valid 2-manifold (tombstones allowed), 0 < emin < emax, finite;
/// options.star_rings >= 1, options.max_cg_iterations >= 0 (InputError otherwise).
/// Post: only positions of non-boundary, unlocked vertices change; the topology and all flags are unchanged;
/// no position becomes NaN. Returns the pass statistics (bad_after = bad edges at the end of the pass).
/// Cost: O(E) to list the bad edges, O(V) for the normals, then per listed edge O(|S_n(e)|) to set up and
/// O(max_cg_iterations · |terms|) to solve, |terms| ≈ 3|S|. Heap allocation only during set-up and
/// while per-thread scratch warms up.
/// `checkpoint` is called between colour classes (see engine/core/progress.h); when it throws, the pass
/// stops there with the regions of the finished classes solved, and the exception propagates.
/// Thread safety: a pass mutates the positions of the mesh and nothing else; the caller must not touch the
/// mesh concurrently. Parallelism comes from the current TBB arena (scope it with run_with_threads).
PostProcessStats postprocess_pass(Mesh& mesh, PostPassKind kind, double emin, double emax,
                                  const PostProcessOptions& options, const Checkpoint& checkpoint = {});

class ReferenceSurface;

/// A pass of the same structure with the band energy of the interval enforcement (engine/remesh/enforce.h):
/// terms cost only outside [lo, hi] = [emin + margin·(emax − emin), emax − margin·(emax − emin)]. In the
/// tangent pass every solved region is projected onto `reference` (when not null) before its energy is
/// compared, so the vertices stay on that surface. Same determinism and parallelism as postprocess_pass().
/// `bad_edges`, when given, must be out_of_interval_edges(mesh, emin, emax) of the mesh as it is now (a
/// caller that has just listed them saves a pass over all edges).
PostProcessStats band_pass(Mesh& mesh, PostPassKind kind, double emin, double emax, double margin,
                           const PostProcessOptions& options, const ReferenceSurface* reference,
                           const std::vector<HalfedgeId>* bad_edges = nullptr, const Checkpoint& checkpoint = {});

struct PostProcessResult {
  PostProcessStats constrained;  ///< summed over the tangent passes (bad_before of the first, bad_after of the last)
  PostProcessStats free;         ///< summed over the free passes
};

/// PostProcess(best) of docs/method.md §3.1: options.constrained_passes tangent passes, then
/// options.free_passes free passes. With options.enabled false, nothing moves and both stats report the
/// current bad count only. options.target and options.reproject concern the caller (which mesh; the
/// reference surface) and are not read here. Same preconditions and guarantees as postprocess_pass().
PostProcessResult postprocess(Mesh& mesh, double emin, double emax, const PostProcessOptions& options);

/// The global energy Σ_i Σ_{j∈N(i)} (|P_i − P_j|² − m²)² over all live vertices (each edge counted twice).
/// Diagnostics and tests. Serial, O(E).
[[nodiscard]] double edge_length_energy(const Mesh& mesh, double m);

// ---- building blocks, exposed for the tests ------------------------------------------------------------------
namespace post_detail {

/// The orthonormal tangent frame of the unit normal n: t1 = normalize(n × a) with a the coordinate axis
/// least aligned with n (smallest |n_k|, lowest k on ties), t2 = n × t1.
void tangent_frame(const Vec3& n, Vec3& t1, Vec3& t2);

/// One region's energy in local form. Local vertices 0..free-1 are the unknowns, free..size-1 the fixed
/// ring. Each unknown vertex a has `dof` orthonormal basis vectors basis[3a+k] (k < dof); its position is
/// V_a + Σ_k x_{ak} basis[3a+k]. Each term (a, b, w) adds w·(|P_a − P_b|² − m²)²: an edge inside S is stored
/// once with w = 2 (both ordered pairs of E1), an edge from S to the fixed ring with w = 1.
struct Region {
  struct Term {
    std::uint32_t a = 0, b = 0;  ///< a < free; b any local vertex
    double w = 1;
  };
  std::uint32_t free = 0;
  int dof = 3;
  double m2 = 0;
  /// Band energy instead of E1: a term costs w·(s − hi2)² above hi2, w·(s − lo2)² below lo2 and nothing in
  /// between (s = |P_a − P_b|²). E1 is the special case lo2 = hi2 = m2.
  bool band = false;
  double lo2 = 0, hi2 = 0;
  std::vector<Vec3> position;  ///< the start positions of all local vertices
  std::vector<Vec3> basis;     ///< 3 per unknown vertex
  std::vector<Term> terms;

  [[nodiscard]] std::size_t unknowns() const { return std::size_t(free) * std::size_t(dof); }
};

/// Builds the region of free vertices `free_vertices` with fixed ring `fixed_vertices` (= N(S) \ S, every
/// neighbour of a free vertex must be in one of the two lists). `normals` is used in the tangent pass only.
/// `local` is scratch of size >= vertex_capacity() filled with kInvalidIndex; it is returned so.
void build_region(const Mesh& mesh, std::span<const std::uint32_t> free_vertices,
                  std::span<const std::uint32_t> fixed_vertices, PostPassKind kind, std::span<const Vec3> normals,
                  double m, Region& region, std::vector<std::uint32_t>& local);

/// E at local positions `pos` (size region.position.size()). If `grad` is not empty (size unknowns()), it
/// receives dE/dx (the gradient in the basis coordinates); `scratch` then holds the position-space gradient.
double region_energy(const Region& region, std::span<const Vec3> pos, std::span<double> grad,
                     std::vector<Vec3>& scratch);

/// Coefficients c0..c4 of E(pos + t·dir) = Σ_k c_k t^k; dir has one entry per local vertex (zero for fixed).
[[nodiscard]] std::array<double, 5> line_quartic(const Region& region, std::span<const Vec3> pos,
                                                 std::span<const Vec3> dir);

/// The global minimiser over t >= 0 of the quartic Σ c_k t^k, c4 >= 0. Finds every local minimum of the
/// quartic on (0, ∞) from the real roots of its cubic derivative (sign-change brackets between the roots of
/// the second derivative, a Fujiwara root bound, safeguarded Newton) and returns the lowest one; 0 when no
/// t > 0 is lower than t = 0. For c4 = 0 the quadratic case is solved (0 if unbounded or constant).
/// Never returns NaN or a negative value.
[[nodiscard]] double quartic_argmin(const std::array<double, 5>& c);

/// Reusable buffers of minimize_region().
struct CgWorkspace {
  std::vector<Vec3> pos, trial, dir, grad_pos;
  std::vector<double> g, g_new, p;
};

struct CgResult {
  std::size_t iterations = 0;  ///< line searches performed
  double e_start = 0, e_end = 0;
};

/// Non-linear CG (PR+ or FR) from region.position with an exact line search (quartic_argmin). Restarts
/// with steepest descent every unknowns() steps and when the direction is not a descent direction. Stops
/// when ‖grad‖ <= tolerance·‖grad at the start‖, after max_iterations line searches, or when the relative
/// decrease of a step is < 1e-12. Every accepted step lowers E strictly. The final positions are in work.pos.
CgResult minimize_region(const Region& region, CgVariant variant, int max_iterations, CgWorkspace& work,
                         double tolerance = 1e-10);

}  // namespace post_detail
}  // namespace evenmesh
