#include "engine/geometry/bvh.h"

#include "engine/core/error.h"
#include "engine/core/morton.h"
#include "engine/core/parallel.h"
#include "engine/geometry/brute_force.h"
#include "engine/mesh/mesh.h"

#include <embree3/rtcore.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cfloat>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace evenmesh {

// Types used as members of the pimpl structs live in a named namespace (not an anonymous one), so the
// pimpls do not get internal-linkage members.
namespace bvh_detail {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Relative inflation of the search radius over the best distance so far (docs/architecture.md, "BVH").
constexpr double kRelativeMargin = 1e-6;
/// Absolute inflation, in units of FLT_EPSILON times the coordinate magnitudes involved.
constexpr double kSlackEpsilons = 16.0;
/// Grain of the parallel query loops (a query costs microseconds).
constexpr std::size_t kQueryGrain = 256;
/// Batches smaller than this are not Morton-sorted.
constexpr std::size_t kMortonMinimum = 2048;

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "unrecognised error";
}

/// State the device callbacks write to. Heap-allocated so that its address is stable.
struct DeviceMonitor {
  std::mutex mutex;
  RTCError error = RTC_ERROR_NONE;  // the first error reported
  std::string message;
  std::atomic<std::int64_t> current{0};
  std::atomic<std::int64_t> peak{0};
};

void on_device_error(void* user, RTCError code, const char* message) {
  auto* m = static_cast<DeviceMonitor*>(user);
  const std::lock_guard lock(m->mutex);
  if (m->error != RTC_ERROR_NONE) return;
  m->error = code;
  m->message = message ? message : "";
}

bool on_device_memory(void* user, ssize_t bytes, bool /*post*/) {
  auto* m = static_cast<DeviceMonitor*>(user);
  const std::int64_t delta = bytes;
  const std::int64_t now = m->current.fetch_add(delta, std::memory_order_relaxed) + delta;
  std::int64_t peak = m->peak.load(std::memory_order_relaxed);
  while (now > peak && !m->peak.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
  }
  return true;  // never refuse an allocation
}

struct DeviceDeleter {
  void operator()(RTCDeviceTy* d) const { rtcReleaseDevice(d); }
};
struct SceneDeleter {
  void operator()(RTCSceneTy* s) const { rtcReleaseScene(s); }
};
struct GeometryDeleter {
  void operator()(RTCGeometryTy* g) const { rtcReleaseGeometry(g); }
};

/// One Embree device with one scene (COMPACT, MEDIUM), error and memory callbacks installed. The device is
/// created with no configuration string: Embree 3 turns "threads=N" into a process-wide TBB limit.
class EmbreeScene {
 public:
  EmbreeScene() : monitor_(std::make_unique<DeviceMonitor>()) {
    device_.reset(rtcNewDevice(nullptr));
    if (!device_) throw Error(std::string("Embree: cannot create a device: ") + error_name(rtcGetDeviceError(nullptr)));
    rtcSetDeviceErrorFunction(device_.get(), on_device_error, monitor_.get());
    rtcSetDeviceMemoryMonitorFunction(device_.get(), on_device_memory, monitor_.get());
    scene_.reset(rtcNewScene(device_.get()));
    check("rtcNewScene");
    rtcSetSceneFlags(scene_.get(), RTC_SCENE_FLAG_COMPACT);
    rtcSetSceneBuildQuality(scene_.get(), RTC_BUILD_QUALITY_MEDIUM);
    check("scene setup");
  }
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// Throws Error if Embree reported an error since the last check.
  void check(const char* what) const {
    const RTCError api_code = rtcGetDeviceError(device_.get());  // also clears Embree's per-thread code
    const std::lock_guard lock(monitor_->mutex);
    const RTCError code = monitor_->error != RTC_ERROR_NONE ? monitor_->error : api_code;
    if (code == RTC_ERROR_NONE) return;
    std::string message = std::string("Embree error in ") + what + ": " + error_name(code);
    if (!monitor_->message.empty()) message += " (" + monitor_->message + ")";
    monitor_->error = RTC_ERROR_NONE;
    monitor_->message.clear();
    throw Error(message);
  }

  [[nodiscard]] RTCGeometry new_geometry(RTCGeometryType type) {
    RTCGeometry g = rtcNewGeometry(device_.get(), type);
    check("rtcNewGeometry");
    return g;
  }

  /// Commits g, attaches it to the scene and drops our reference (the scene keeps its own).
  void attach(RTCGeometry g) {
    const std::unique_ptr<RTCGeometryTy, GeometryDeleter> owner(g);
    rtcCommitGeometry(g);
    check("rtcCommitGeometry");
    rtcAttachGeometry(scene_.get(), g);
    check("rtcAttachGeometry");
  }

  /// Builds the BVH (in parallel, on the calling TBB arena).
  void commit() {
    rtcCommitScene(scene_.get());
    check("rtcCommitScene");
  }

  [[nodiscard]] RTCScene scene() const { return scene_.get(); }

  [[nodiscard]] EmbreeMemory memory() const {
    return {monitor_->current.load(std::memory_order_relaxed), monitor_->peak.load(std::memory_order_relaxed)};
  }

 private:
  // Declaration order = reverse destruction order: the scene goes first, the monitor (used by the callbacks
  // during the releases) last.
  std::unique_ptr<DeviceMonitor> monitor_;
  std::unique_ptr<RTCDeviceTy, DeviceDeleter> device_;
  std::unique_ptr<RTCSceneTy, SceneDeleter> scene_;
};

bool usable(double x) { return std::isfinite(x) && std::abs(x) <= kMaxBvhCoordinate; }
bool usable(const Vec3& p) { return usable(p.x()) && usable(p.y()) && usable(p.z()); }

double max_abs(const Vec3& p) { return p.cwiseAbs().maxCoeff(); }

/// Throws InputError for an unusable query point.
void check_query(const Vec3& q, const char* what) {
  if (!usable(q)) throw InputError(std::string(what) + ": query point is not finite or beyond kMaxBvhCoordinate");
}

void check_queries(std::span<const Vec3> queries, std::size_t out_size, const char* what) {
  if (out_size != queries.size())
    throw InputError(std::string(what) + ": output span has " + std::to_string(out_size) + " entries for " +
                     std::to_string(queries.size()) + " queries");
  if (queries.size() >= std::size_t(kInvalidIndex))
    throw InputError(std::string(what) + ": too many queries in one batch");
  for (std::size_t i = 0; i < queries.size(); ++i)
    if (!usable(queries[i]))
      throw InputError(std::string(what) + ": query " + std::to_string(i) +
                       " is not finite or beyond kMaxBvhCoordinate");
}

/// The smallest float radius >= d·(1 + margin) + slack.
float search_radius(double squared_distance, double slack) {
  const double r = std::sqrt(squared_distance) * (1 + kRelativeMargin) + slack;
  float f = static_cast<float>(r);
  if (static_cast<double>(f) < r) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

/// Shrinks the query radius to search_radius(); true only when it actually shrank (never grows it).
bool shrink_radius(RTCPointQuery& query, double squared_distance, double slack) {
  const float r = search_radius(squared_distance, slack);
  if (!(r < query.radius)) return false;
  query.radius = r;
  return true;
}

/// Absolute margin covering the rounding of data (extent = max |coordinate|) and query to float.
double slack_for(double data_extent, const Vec3& q) {
  return kSlackEpsilons * double(FLT_EPSILON) * (data_extent + max_abs(q));
}

RTCPointQuery make_point_query(const Vec3& q) {
  RTCPointQuery pq;  // fields by name: their order differs between the header and the manual (P6)
  pq.x = static_cast<float>(q.x());
  pq.y = static_cast<float>(q.y());
  pq.z = static_cast<float>(q.z());
  pq.time = 0.0f;
  pq.radius = std::numeric_limits<float>::infinity();
  return pq;
}

/// Floats that bound x from below and from above.
float round_down(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float round_up(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

/// Writes the box [lo, hi] for Embree, rounded outwards to float so that it contains the double box.
void write_bounds(RTCBounds* b, const Vec3& lo, const Vec3& hi) {
  b->lower_x = round_down(lo.x());
  b->lower_y = round_down(lo.y());
  b->lower_z = round_down(lo.z());
  b->upper_x = round_up(hi.x());
  b->upper_y = round_up(hi.y());
  b->upper_z = round_up(hi.z());
}

// ---- triangle clusters -------------------------------------------------------------------------------------

/// Triangles per Embree primitive (at most). Embree's own triangle BVH needs a float copy of the vertices
/// and, even in its most compact layout (bvh4.triangle4i), several times the memory per triangle that a
/// cluster takes: on a large reference the biggest single item of the remesher's peak memory. As user
/// primitives, one per cluster of up to kClusterSize triangles that are close in the Morton order of their
/// centroids, Embree holds a fraction of that, and the callbacks evaluate the cluster's triangles in double
/// precision from the data itself. Queries near the surface cost a little more, which the warm-started
/// projection hardly sees (bench/README.md, "BVH layout").
constexpr std::uint32_t kClusterSize = 8;

/// The triangles of the BVH, grouped: cluster c is primitives order[first[c] .. first[c + 1]). What the
/// Embree callbacks read.
struct TriangleClusters {
  const Vec3* positions = nullptr;
  const Triangle* triangles = nullptr;
  std::vector<std::uint32_t> order;  // primitive indices, Morton order of their centroids
  std::vector<std::uint32_t> first;  // count() + 1 offsets into order
  double margin = 0;                 // the boxes' inflation: rounding of a float ray near the data (see intersect)

  [[nodiscard]] std::uint32_t count() const { return first.empty() ? 0 : std::uint32_t(first.size() - 1); }
  /// Calls fn(prim) for each primitive of cluster c.
  template <class Fn>
  void for_each_primitive(std::uint32_t c, Fn&& fn) const {
    for (std::uint32_t k = first[c]; k < first[c + 1]; ++k) fn(order[k]);
  }
};

/// The primitives sorted by the Morton code of their centroids in the box [lo, hi], ties by index. Code and
/// index share one 64-bit sort key (8 bytes per triangle while sorting): the index takes the bits it needs
/// and the code the rest, up to 21 bits per axis.
std::vector<std::uint32_t> morton_order(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                        const Vec3& lo, const Vec3& hi) {
  const std::size_t n = triangles.size();
  const int index_bits = std::max(1, int(std::bit_width(n)));
  const int axis_bits = std::min(21, (64 - index_bits) / 3);
  const double cells = double((std::uint64_t(1) << axis_bits) - 1);
  Vec3 scale;
  for (int k = 0; k < 3; ++k) scale[k] = hi[k] > lo[k] ? cells / (hi[k] - lo[k]) : 0.0;
  std::vector<std::uint64_t> keys(n);
  parallel_for(
      std::size_t(0), n,
      [&](std::size_t i) {
        const Triangle& t = triangles[i];
        const Vec3 centroid = (positions[t[0]] + positions[t[1]] + positions[t[2]]) / 3.0;
        std::uint64_t code = 0;
        for (int k = 0; k < 3; ++k)
          code |= morton_spread21(std::uint64_t(std::clamp((centroid[k] - lo[k]) * scale[k], 0.0, cells))) << k;
        keys[i] = code << index_bits | std::uint64_t(i);
      },
      8192);
  tbb::parallel_sort(keys.begin(), keys.end());
  std::vector<std::uint32_t> order(n);
  const std::uint64_t index_mask = (std::uint64_t(1) << index_bits) - 1;
  parallel_for(
      std::size_t(0), n, [&](std::size_t k) { order[k] = std::uint32_t(keys[k] & index_mask); }, 8192);
  return order;
}

/// Cuts the Morton order into clusters of at most kClusterSize triangles. A run of the Z curve is not always
/// compact (the curve jumps between cells), so a cluster also ends where the next triangle would stretch its
/// box beyond kClusterSpread times the mean triangle box: fat boxes overlap many query spheres, and every
/// cluster visited costs all of its triangles. The order is cut in fixed chunks, in parallel, so the clusters
/// do not depend on the thread count.
std::vector<std::uint32_t> cut_clusters(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                        std::span<const std::uint32_t> order) {
  constexpr double kClusterSpread = 3.0;
  constexpr std::size_t kChunk = std::size_t(1) << 16;
  const std::size_t n = order.size();
  const auto box_of = [&](std::uint32_t prim, Vec3& lo, Vec3& hi) {
    const Triangle& t = triangles[prim];
    lo = positions[t[0]].cwiseMin(positions[t[1]]).cwiseMin(positions[t[2]]);
    hi = positions[t[0]].cwiseMax(positions[t[1]]).cwiseMax(positions[t[2]]);
  };
  const double mean_diagonal = deterministic_reduce(
                                   std::size_t(0), n, 0.0,
                                   [&](double& sum, std::size_t i) {
                                     Vec3 lo, hi;
                                     box_of(std::uint32_t(i), lo, hi);
                                     sum += (hi - lo).norm();
                                   },
                                   std::plus<>()) /
                               double(std::max<std::size_t>(n, 1));
  const double limit2 = std::pow(kClusterSpread * mean_diagonal, 2);
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<std::vector<std::uint32_t>> starts(chunks);
  parallel_for(
      std::size_t(0), chunks,
      [&](std::size_t c) {
        const std::size_t begin = c * kChunk, end = std::min(n, begin + kChunk);
        std::vector<std::uint32_t>& out = starts[c];
        Vec3 lo, hi, tlo, thi;
        std::uint32_t size = 0;
        for (std::size_t k = begin; k < end; ++k) {
          box_of(order[k], tlo, thi);
          if (size > 0 && size < kClusterSize && (hi.cwiseMax(thi) - lo.cwiseMin(tlo)).squaredNorm() <= limit2) {
            lo = lo.cwiseMin(tlo);
            hi = hi.cwiseMax(thi);
            ++size;
            continue;
          }
          out.push_back(std::uint32_t(k));
          lo = tlo;
          hi = thi;
          size = 1;
        }
      },
      1);
  std::vector<std::uint32_t> first;
  std::size_t total = 1;
  for (const auto& c : starts) total += c.size();
  first.reserve(total);
  for (const auto& c : starts) first.insert(first.end(), c.begin(), c.end());
  first.push_back(std::uint32_t(n));
  return first;
}

/// Bounds of a cluster, rounded outwards to float so that they contain its double triangles.
void cluster_bounds_callback(const RTCBoundsFunctionArguments* args) {
  const auto* clusters = static_cast<const TriangleClusters*>(args->geometryUserPtr);
  Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
  clusters->for_each_primitive(args->primID, [&](std::uint32_t prim) {
    for (const std::uint32_t v : clusters->triangles[prim]) {
      lo = lo.cwiseMin(clusters->positions[v]);
      hi = hi.cwiseMax(clusters->positions[v]);
    }
  });
  lo.array() -= clusters->margin;
  hi.array() += clusters->margin;
  write_bounds(args->bounds_o, lo, hi);
}

// ---- triangle queries --------------------------------------------------------------------------------------

struct TriangleQuery {
  const TriangleClusters* clusters;
  Vec3 q;
  double slack;
  double best_d2 = kInf;
  std::uint32_t best_prim = kInvalidIndex;
  Vec3 best_point = Vec3::Zero();
  Vec3 best_barycentric = Vec3::Zero();
  /// Only triangles whose unit normal n satisfies n·facing >= min_cos take part (facing zero: all do).
  Vec3 facing = Vec3::Zero();
  double min_cos = 0;

  /// Evaluates primitive prim; true when it became the best (tie rule).
  bool consider(std::uint32_t prim) {
    const Triangle& t = clusters->triangles[prim];
    const Vec3 &a = clusters->positions[t[0]], &b = clusters->positions[t[1]], &c = clusters->positions[t[2]];
    if (facing.squaredNorm() > 0) {
      const Vec3 n = (b - a).cross(c - a);
      const double len = n.norm();
      if (!(len > 0) || n.dot(facing) < min_cos * len) return false;  // degenerate or facing away
    }
    // A triangle whose box is farther than the best so far can neither win nor tie (the margin keeps any
    // rounding of the two distances on the side of evaluating it), and the box costs a fraction of the
    // exact distance.
    double box_d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double gap = std::max({std::min({a[k], b[k], c[k]}) - q[k], q[k] - std::max({a[k], b[k], c[k]}), 0.0});
      box_d2 += gap * gap;
    }
    if (box_d2 > best_d2 * (1 + 1e-9)) return false;
    const detail::TriangleCandidate cand = detail::triangle_candidate(q, a, b, c);
    if (!detail::precedes(cand.squared_distance, prim, best_d2, best_prim)) return false;
    best_d2 = cand.squared_distance;
    best_prim = prim;
    best_point = cand.point;
    best_barycentric = cand.barycentric;
    return true;
  }
};

bool triangle_query_callback(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<TriangleQuery*>(args->userPtr);
  bool improved = false;
  s->clusters->for_each_primitive(args->primID, [&](std::uint32_t prim) { improved |= s->consider(prim); });
  return improved && shrink_radius(*args->query, s->best_d2, s->slack);
}

// ---- triangle rays -----------------------------------------------------------------------------------------

/// One ray cast. Embree hands the intersection context back to the callback, so the double-precision ray
/// and the best hit travel in a struct that starts with it.
struct RayQuery {
  RTCIntersectContext context;  // first member (the callback casts the context pointer back)
  const TriangleClusters* clusters;
  Vec3 origin, direction;
  double t_near, t_far;
  double t_shift;  // the float ray starts at origin + t_shift·direction (its t is ours minus t_shift)
  double t_slack;  // added to the float ray's tfar, so that every hit that could tie is still reached
  std::uint32_t best_prim = kInvalidIndex;
  detail::RayCandidate best{kInf, 0, 0};  // valid once best_prim is

  /// Evaluates primitive prim; true when its hit became the best (tie rule).
  bool consider(std::uint32_t prim) {
    const Triangle& tri = clusters->triangles[prim];
    const auto c = detail::ray_candidate(origin, direction, t_near, t_far, clusters->positions[tri[0]],
                                         clusters->positions[tri[1]], clusters->positions[tri[2]]);
    if (!c || !detail::precedes(c->t, prim, best.t, best_prim)) return false;
    best_prim = prim;
    best = *c;
    return true;
  }
};

void triangle_intersect_callback(const RTCIntersectFunctionNArguments* args) {
  if (args->N != 1 || !args->valid[0]) return;  // only rtcIntersect1 is used
  auto* r = reinterpret_cast<RayQuery*>(args->context);
  bool improved = false;
  r->clusters->for_each_primitive(args->primID, [&](std::uint32_t prim) { improved |= r->consider(prim); });
  if (!improved) return;
  auto* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);
  rh->ray.tfar = std::min(rh->ray.tfar, round_up((r->best.t - r->t_shift) * (1 + kRelativeMargin) + r->t_slack));
  rh->hit.geomID = args->geomID;
  rh->hit.primID = args->primID;
}

// ---- segment queries ---------------------------------------------------------------------------------------

using SegmentEnds = std::array<Vec3, 2>;

struct SegmentQuery {
  const SegmentEnds* ends;
  Vec3 q;
  double slack;
  double best_d2 = kInf;
  std::uint32_t best_segment = kInvalidIndex;
  Vec3 best_point = Vec3::Zero();
  double best_t = 0;

  bool consider(std::uint32_t seg) {
    const detail::SegmentCandidate c = detail::segment_candidate(q, ends[seg][0], ends[seg][1]);
    if (!detail::precedes(c.squared_distance, seg, best_d2, best_segment)) return false;
    best_d2 = c.squared_distance;
    best_segment = seg;
    best_point = c.point;
    best_t = c.t;
    return true;
  }
};

bool segment_query_callback(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<SegmentQuery*>(args->userPtr);
  if (!s->consider(args->primID)) return false;
  return shrink_radius(*args->query, s->best_d2, s->slack);
}

/// Bounds of a segment, rounded outwards to float so that they contain the double segment.
void segment_bounds_callback(const RTCBoundsFunctionArguments* args) {
  const auto* ends = static_cast<const SegmentEnds*>(args->geometryUserPtr);
  const SegmentEnds& e = ends[args->primID];
  write_bounds(args->bounds_o, e[0].cwiseMin(e[1]), e[0].cwiseMax(e[1]));
}

// ---- batches -----------------------------------------------------------------------------------------------

/// Calls one(i) for every query index, in parallel, in Morton order of the query positions (ties and the
/// order inside a cell by index). Each call must be independent of the others, which makes the results
/// independent of the order and of the thread count; the order only serves cache locality.
template <class One>
void for_each_query_morton(std::span<const Vec3> queries, One&& one) {
  const std::size_t n = queries.size();
  if (n < kMortonMinimum) {
    parallel_for(std::size_t(0), n, one, kQueryGrain);
    return;
  }
  Vec3 lo = queries[0], hi = queries[0];
  for (const Vec3& p : queries) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 extent = hi - lo;
  const double cells = 1023.0;
  Vec3 scale;
  for (int k = 0; k < 3; ++k) scale[k] = extent[k] > 0 ? cells / extent[k] : 0.0;
  std::vector<std::uint64_t> keys(n);
  parallel_for(
      std::size_t(0), n,
      [&](std::size_t i) {
        std::uint32_t code = 0;
        for (int k = 0; k < 3; ++k) {
          const double c = std::clamp((queries[i][k] - lo[k]) * scale[k], 0.0, cells);
          code |= morton_spread10(static_cast<std::uint32_t>(c)) << k;
        }
        keys[i] = (std::uint64_t(code) << 32) | std::uint64_t(i);
      },
      4096);
  std::sort(keys.begin(), keys.end());
  parallel_for(
      std::size_t(0), n, [&](std::size_t k) { one(static_cast<std::size_t>(keys[k] & 0xffffffffu)); }, kQueryGrain);
}

}  // namespace bvh_detail

using namespace bvh_detail;

// ================================================================================================
// TriangleBvh
// ================================================================================================

struct TriangleBvh::Impl {
  // Data first: the Embree callbacks read the clusters (and through them the soup), so they must outlive
  // the scene (declared later, destroyed earlier).
  std::shared_ptr<const TriangleSoup> soup;  // our copy, or one shared with the caller (immutable either way)
  bool owns_soup = true;                     // whether soup is our own copy (for memory_bytes())
  std::span<const Vec3> positions;           // soup->positions: double, as given (unreferenced vertices included)
  std::span<const Triangle> triangles;       // soup->triangles
  TriangleClusters clusters;                 // Embree's primitives
  std::vector<std::uint32_t> prim_to_face;   // empty: identity
  std::vector<std::uint32_t> face_to_prim;   // empty: identity; else kInvalidIndex for deleted faces
  double data_extent = 0;                    // max |coordinate| of the referenced vertices (from the box)
  Vec3 box_lo = Vec3::Constant(kInf), box_hi = Vec3::Constant(-kInf);  // of the referenced vertices
  EmbreeScene embree;

  /// Validates the data, orders the clusters and builds the scene.
  void build();
  /// Takes `data` as the soup (ours or shared) and builds.
  void build(std::shared_ptr<const TriangleSoup> data, bool owned) {
    soup = std::move(data);
    owns_soup = owned;
    positions = soup->positions;
    triangles = soup->triangles;
    build();
  }

  [[nodiscard]] std::uint32_t hint_primitive(FaceId hint) const {
    if (!hint.valid()) return kInvalidIndex;
    const std::uint32_t f = hint.idx();
    if (face_to_prim.empty()) return f < triangles.size() ? f : kInvalidIndex;
    return f < face_to_prim.size() ? face_to_prim[f] : kInvalidIndex;
  }

  [[nodiscard]] ClosestHit query(const Vec3& q, std::uint32_t hint_prim, const Vec3& facing = Vec3::Zero(),
                                 double min_cos = 0, double max_distance = kInf) const {
    if (triangles.empty()) return detail::no_closest_hit();
    TriangleQuery s{&clusters, q, slack_for(data_extent, q)};
    s.facing = facing;
    s.min_cos = min_cos;
    RTCPointQuery pq = make_point_query(q);
    if (max_distance < kInf) pq.radius = search_radius(max_distance * max_distance, s.slack);
    if (hint_prim != kInvalidIndex && s.consider(hint_prim))
      pq.radius = std::min(pq.radius, search_radius(s.best_d2, s.slack));
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(embree.scene(), &pq, &context, triangle_query_callback, &s);
    // No triangle at all only for non-finite distances, or when the filter or the radius left none.
    if (s.best_prim == kInvalidIndex || s.best_d2 > max_distance * max_distance) return detail::no_closest_hit();
    const std::uint32_t face = prim_to_face.empty() ? s.best_prim : prim_to_face[s.best_prim];
    return {s.best_point, s.best_barycentric, FaceId(face), std::sqrt(s.best_d2)};
  }
};

void TriangleBvh::Impl::build() {
  const std::size_t nv = positions.size();
  if (triangles.size() >= std::size_t(kInvalidIndex) || nv >= std::size_t(kInvalidIndex))
    throw InputError("TriangleBvh: too many triangles or vertices");
  std::vector<std::uint8_t> referenced(nv, 0);
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (const std::uint32_t v : triangles[i]) {
      if (v >= nv)
        throw InputError("TriangleBvh: triangle " + std::to_string(i) + " uses vertex " + std::to_string(v) + " of " +
                         std::to_string(nv));
      referenced[v] = 1;
    }
  for (std::size_t v = 0; v < nv; ++v) {
    if (!referenced[v]) continue;
    const Vec3& p = positions[v];
    if (!usable(p))
      throw InputError("TriangleBvh: vertex " + std::to_string(v) + " is not finite or beyond kMaxBvhCoordinate");
    box_lo = box_lo.cwiseMin(p);
    box_hi = box_hi.cwiseMax(p);
  }
  referenced = {};
  if (!triangles.empty()) data_extent = std::max(box_lo.cwiseAbs().maxCoeff(), box_hi.cwiseAbs().maxCoeff());
  clusters.margin = kSlackEpsilons * double(FLT_EPSILON) * data_extent;
  clusters.positions = positions.data();
  clusters.triangles = triangles.data();
  if (!triangles.empty()) {
    clusters.order = morton_order(positions, triangles, box_lo, box_hi);
    clusters.first = cut_clusters(positions, triangles, clusters.order);
    RTCGeometry g = embree.new_geometry(RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, clusters.count());
    rtcSetGeometryUserData(g, &clusters);
    rtcSetGeometryBoundsFunction(g, cluster_bounds_callback, &clusters);
    rtcSetGeometryIntersectFunction(g, triangle_intersect_callback);
    embree.check("user geometry setup");
    embree.attach(g);
  }
  embree.commit();
}

TriangleBvh::TriangleBvh(std::span<const Vec3> positions, std::span<const Triangle> triangles)
    : impl_(std::make_unique<Impl>()) {
  auto soup = std::make_shared<TriangleSoup>();
  soup->positions.assign(positions.begin(), positions.end());
  soup->triangles.assign(triangles.begin(), triangles.end());
  impl_->build(std::move(soup), /*owned=*/true);
}

TriangleBvh::TriangleBvh(std::shared_ptr<const TriangleSoup> soup) : impl_(std::make_unique<Impl>()) {
  if (!soup) soup = std::make_shared<TriangleSoup>();
  impl_->build(std::move(soup), /*owned=*/false);
}

TriangleBvh::TriangleBvh(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

TriangleBvh TriangleBvh::from_mesh(const Mesh& mesh) {
  auto impl = std::make_unique<Impl>();
  auto soup = std::make_shared<TriangleSoup>();
  const std::span<const Vec3> positions = mesh.positions();
  soup->positions.assign(positions.begin(), positions.end());
  const std::uint32_t nf = mesh.face_capacity();
  const std::span<const std::uint32_t> corners = mesh.corner_vertices();
  std::vector<Triangle>& triangles = soup->triangles;
  triangles.reserve(mesh.num_faces());
  const bool has_deleted = mesh.num_faces() != nf;
  if (has_deleted) {
    impl->prim_to_face.reserve(mesh.num_faces());
    impl->face_to_prim.assign(nf, kInvalidIndex);
  }
  for (std::uint32_t f = 0; f < nf; ++f) {
    if (mesh.is_deleted(FaceId(f))) continue;
    if (has_deleted) {
      impl->face_to_prim[f] = static_cast<std::uint32_t>(triangles.size());
      impl->prim_to_face.push_back(f);
    }
    triangles.push_back({corners[3 * f], corners[3 * f + 1], corners[3 * f + 2]});
  }
  impl->build(std::move(soup), /*owned=*/true);
  return TriangleBvh(std::move(impl));
}

TriangleBvh::~TriangleBvh() = default;
TriangleBvh::TriangleBvh(TriangleBvh&&) noexcept = default;
TriangleBvh& TriangleBvh::operator=(TriangleBvh&&) noexcept = default;

std::size_t TriangleBvh::num_triangles() const { return impl_->triangles.size(); }
std::span<const Vec3> TriangleBvh::positions() const { return impl_->positions; }
std::span<const Triangle> TriangleBvh::triangles() const { return impl_->triangles; }
const Triangle& TriangleBvh::triangle_of(FaceId f) const { return impl_->triangles[impl_->hint_primitive(f)]; }

ClosestHit TriangleBvh::closest_point(const Vec3& q) const {
  check_query(q, "TriangleBvh::closest_point");
  return impl_->query(q, kInvalidIndex);
}

ClosestHit TriangleBvh::closest_point(const Vec3& q, FaceId hint) const {
  check_query(q, "TriangleBvh::closest_point");
  return impl_->query(q, impl_->hint_primitive(hint));
}

ClosestHit TriangleBvh::closest_point_facing(const Vec3& q, const Vec3& direction, double min_cos,
                                             double max_distance) const {
  check_query(q, "TriangleBvh::closest_point_facing");
  if (!direction.allFinite() || !(direction.squaredNorm() > 0) || !(min_cos >= -1 && min_cos <= 1) ||
      !(max_distance >= 0))
    throw InputError(
        "TriangleBvh::closest_point_facing: direction must be finite and non-zero, min_cos in "
        "[-1, 1], max_distance >= 0");
  return impl_->query(q, kInvalidIndex, direction.normalized(), min_cos, max_distance);
}

void TriangleBvh::closest_points(std::span<const Vec3> queries, std::span<ClosestHit> out,
                                 std::span<const FaceId> hints) const {
  check_queries(queries, out.size(), "TriangleBvh::closest_points");
  if (!hints.empty() && hints.size() != queries.size())
    throw InputError("TriangleBvh::closest_points: " + std::to_string(hints.size()) + " hints for " +
                     std::to_string(queries.size()) + " queries");
  const Impl& impl = *impl_;
  if (hints.empty()) {
    for_each_query_morton(queries, [&](std::size_t i) { out[i] = impl.query(queries[i], kInvalidIndex); });
  } else {
    for_each_query_morton(queries,
                          [&](std::size_t i) { out[i] = impl.query(queries[i], impl.hint_primitive(hints[i])); });
  }
}

std::optional<RayHit> TriangleBvh::intersect(const Vec3& origin, const Vec3& direction, double t_near,
                                             double t_far) const {
  if (!usable(origin) || !usable(direction) || direction.squaredNorm() == 0)
    throw InputError("TriangleBvh::intersect: origin or direction not finite, or zero direction");
  if (!(t_near >= 0) || !(t_near <= t_far) || std::isnan(t_far))
    throw InputError("TriangleBvh::intersect: need 0 <= t_near <= t_far");
  const Impl& impl = *impl_;
  if (impl.triangles.empty()) return std::nullopt;

  RayQuery r;
  rtcInitIntersectContext(&r.context);
  r.clusters = &impl.clusters;
  r.origin = origin;
  r.direction = direction;
  r.t_near = t_near;
  r.t_far = t_far;
  // Embree traverses a float copy of the ray. Started near the data, it stays within a few FLT_EPSILON of
  // the data's extent of the double ray, which the boxes' margin covers, so every triangle the double ray
  // hits is handed to the callback (which decides in double). A ray from farther away starts at its entry
  // into the data's box instead (t_shift), where its rounding is that small again.
  const Vec3 inflate = Vec3::Constant(2 * impl.clusters.margin);
  double t_shift = 0;
  if (max_abs(origin) > impl.data_extent) {
    double t_enter = t_near, t_exit = t_far;
    for (int k = 0; k < 3; ++k) {
      if (direction[k] == 0) {
        if (origin[k] < impl.box_lo[k] - inflate[k] || origin[k] > impl.box_hi[k] + inflate[k]) return std::nullopt;
        continue;
      }
      double t0 = (impl.box_lo[k] - inflate[k] - origin[k]) / direction[k];
      double t1 = (impl.box_hi[k] + inflate[k] - origin[k]) / direction[k];
      if (t0 > t1) std::swap(t0, t1);
      t_enter = std::max(t_enter, t0);
      t_exit = std::min(t_exit, t1);
    }
    if (!(t_enter <= t_exit * (1 + kRelativeMargin))) return std::nullopt;
    t_shift = std::max(0.0, t_enter * (1 - kRelativeMargin));
  }
  const Vec3 start = origin + t_shift * direction;
  // The rounding that remains, in units of the direction's length, and a relative margin.
  r.t_slack = slack_for(impl.data_extent, start) / direction.norm();
  r.t_shift = t_shift;
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(start.x());
  rh.ray.org_y = static_cast<float>(start.y());
  rh.ray.org_z = static_cast<float>(start.z());
  rh.ray.dir_x = static_cast<float>(direction.x());
  rh.ray.dir_y = static_cast<float>(direction.y());
  rh.ray.dir_z = static_cast<float>(direction.z());
  rh.ray.tnear = std::max(0.0f, round_down((t_near - t_shift) * (1 - kRelativeMargin) - r.t_slack));
  rh.ray.tfar = std::isinf(t_far) ? std::numeric_limits<float>::infinity()
                                  : round_up((t_far - t_shift) * (1 + kRelativeMargin) + r.t_slack);
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xffffffffu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl.embree.scene(), &r.context, &rh);
  if (r.best_prim == kInvalidIndex) return std::nullopt;

  const std::uint32_t face = impl.prim_to_face.empty() ? r.best_prim : impl.prim_to_face[r.best_prim];
  return detail::ray_hit(r.best, FaceId(face), t_near, t_far);
}

std::size_t TriangleBvh::memory_bytes() const {
  const Impl& i = *impl_;
  const std::size_t soup = i.owns_soup ? sizeof(TriangleSoup) + i.soup->positions.capacity() * sizeof(Vec3) +
                                             i.soup->triangles.capacity() * sizeof(Triangle)
                                       : 0;
  return sizeof(Impl) + soup + (i.clusters.order.capacity() + i.clusters.first.capacity()) * sizeof(std::uint32_t) +
         (i.prim_to_face.capacity() + i.face_to_prim.capacity()) * sizeof(std::uint32_t);
}

EmbreeMemory TriangleBvh::embree_memory() const { return impl_->embree.memory(); }

// ================================================================================================
// SegmentBvh
// ================================================================================================

struct SegmentBvh::Impl {
  std::vector<SegmentEnds> ends;  // end points per segment (double); Embree's bounds callback reads them
  double data_extent = 0;
  EmbreeScene embree;

  [[nodiscard]] SegmentHit query(const Vec3& q) const {
    if (ends.empty()) return detail::no_segment_hit();
    SegmentQuery s{ends.data(), q, slack_for(data_extent, q)};
    RTCPointQuery pq = make_point_query(q);
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(embree.scene(), &pq, &context, segment_query_callback, &s);
    if (s.best_segment == kInvalidIndex) return detail::no_segment_hit();
    return {s.best_point, s.best_segment, s.best_t, std::sqrt(s.best_d2)};
  }
};

SegmentBvh::SegmentBvh(std::span<const Vec3> positions, std::span<const Segment> segments)
    : impl_(std::make_unique<Impl>()) {
  Impl& impl = *impl_;
  if (segments.size() >= std::size_t(kInvalidIndex)) throw InputError("SegmentBvh: too many segments");
  impl.ends.resize(segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i)
    for (int k = 0; k < 2; ++k) {
      const std::uint32_t v = segments[i][k];
      if (v >= positions.size())
        throw InputError("SegmentBvh: segment " + std::to_string(i) + " uses vertex " + std::to_string(v) + " of " +
                         std::to_string(positions.size()));
      if (!usable(positions[v]))
        throw InputError("SegmentBvh: vertex " + std::to_string(v) + " is not finite or beyond kMaxBvhCoordinate");
      impl.ends[i][k] = positions[v];
      impl.data_extent = std::max(impl.data_extent, max_abs(positions[v]));
    }
  if (!impl.ends.empty()) {
    RTCGeometry g = impl.embree.new_geometry(RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(impl.ends.size()));
    rtcSetGeometryUserData(g, impl.ends.data());
    rtcSetGeometryBoundsFunction(g, segment_bounds_callback, impl.ends.data());
    impl.embree.check("user geometry setup");
    impl.embree.attach(g);
  }
  impl.embree.commit();
}

SegmentBvh::~SegmentBvh() = default;
SegmentBvh::SegmentBvh(SegmentBvh&&) noexcept = default;
SegmentBvh& SegmentBvh::operator=(SegmentBvh&&) noexcept = default;

std::size_t SegmentBvh::num_segments() const { return impl_->ends.size(); }

SegmentHit SegmentBvh::closest_point(const Vec3& q) const {
  check_query(q, "SegmentBvh::closest_point");
  return impl_->query(q);
}

void SegmentBvh::closest_points(std::span<const Vec3> queries, std::span<SegmentHit> out) const {
  check_queries(queries, out.size(), "SegmentBvh::closest_points");
  const Impl& impl = *impl_;
  for_each_query_morton(queries, [&](std::size_t i) { out[i] = impl.query(queries[i]); });
}

std::size_t SegmentBvh::memory_bytes() const { return sizeof(Impl) + impl_->ends.capacity() * sizeof(SegmentEnds); }

EmbreeMemory SegmentBvh::embree_memory() const { return impl_->embree.memory(); }

}  // namespace evenmesh
