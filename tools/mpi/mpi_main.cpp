// evenmesh-mpi: one mesh remeshed by several MPI processes (docs/distributed.md).
//
//   mpirun -np N evenmesh-mpi remesh IN -o OUT.ply --emin A --emax B [--relative-to ...] [-n ...]
//
// Round 1: every rank remeshes its slab of the input (tools/mpi/slabs.h) with the slab's cut edges frozen.
// Round 2: the band of width 2·w around each cut (faces of both neighbours within w of it) goes to the lower
// rank, which remeshes it with its outer rim frozen; the rim lies inside the round-1 parts, where every edge
// is already inside the interval, so the old cut's edges are remeshed like any other. The output is one
// binary PLY written by all ranks at once (MPI-IO); the ranks share only the vertices of their common rims,
// welded by exact position (frozen vertices never move). No rank ever holds the whole output mesh.
#include "engine/core/error.h"
#include "engine/io/mesh_io.h"
#include "engine/io/ply_ranges.h"
#include "engine/mesh/build.h"
#include "engine/mesh/repair.h"
#include "engine/remesh/remesh.h"
#include "tools/cli/commands.h"
#include "tools/cli/interval.h"
#include "tools/cli/process_info.h"
#include "tools/mpi/slabs.h"

#include <CLI/CLI.hpp>
#include <mpi.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <unordered_map>
#include <vector>

namespace evenmesh::mpi {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// Faces as their corners' coordinates, nine doubles per face: what ranks send each other.
using Corners = std::vector<double>;

void append_face(Corners& out, const TriangleSoup& soup, std::size_t f) {
  for (const std::uint32_t v : soup.triangles[f])
    for (int c = 0; c < 3; ++c) out.push_back(soup.positions[v][c]);
}

/// The bit pattern of a position: frozen vertices keep theirs exactly, so equal bits are the same vertex.
struct PositionKey {
  std::array<std::uint64_t, 3> bits;
  bool operator==(const PositionKey&) const = default;
};
PositionKey key_of(const Vec3& p) {
  PositionKey k;
  for (int c = 0; c < 3; ++c) {
    const double x = p[c] == 0 ? 0.0 : p[c];  // -0 and +0 are one position
    std::memcpy(&k.bits[std::size_t(c)], &x, sizeof x);
  }
  return k;
}
struct PositionHash {
  std::size_t operator()(const PositionKey& k) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (const std::uint64_t b : k.bits) h = (h ^ b) * 0xff51afd7ed558ccdull, h ^= h >> 33;
    return std::size_t(h);
  }
};

/// A soup from corners, with the corners at one position made one vertex (in order of first use).
TriangleSoup weld(const Corners& corners) {
  TriangleSoup soup;
  std::unordered_map<PositionKey, std::uint32_t, PositionHash> index;
  index.reserve(corners.size() / 9 * 2);
  soup.triangles.resize(corners.size() / 9);
  for (std::size_t f = 0; f < soup.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3 p(corners[9 * f + 3 * std::size_t(k)], corners[9 * f + 3 * std::size_t(k) + 1],
                   corners[9 * f + 3 * std::size_t(k) + 2]);
      const auto [it, added] = index.try_emplace(key_of(p), std::uint32_t(soup.positions.size()));
      if (added) soup.positions.push_back(p);
      soup.triangles[f][std::size_t(k)] = it->second;
    }
  return soup;
}

/// An edge as one key: its lower vertex << 32 | its higher.
std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) { return std::uint64_t(std::min(a, b)) << 32 | std::max(a, b); }
std::vector<std::uint64_t> sorted_edge_keys(const TriangleSoup& soup);

/// The faces of a slab (`slab`, its faces only, with vertices numbered in the order of the input's), with
/// each edge on its boundary (a cut edge: the input is closed) split into pieces no longer than `step` and
/// its faces fanned from their centroid. The frozen cut of round 1 then has edges about as long as the
/// interval's, whatever the input's (an input edge many emax long, frozen, keeps the faces around it from
/// converging). Both slabs compute the same points: from the edge's lower vertex, in the same arithmetic.
Corners slab_faces(const TriangleSoup& slab, double step) {
  std::vector<std::uint64_t> sides = sorted_edge_keys(slab);  // a key seen once is a boundary edge
  std::vector<std::uint64_t> cut;
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i;
    while (j < sides.size() && sides[j] == sides[i]) ++j;
    if (j - i == 1) cut.push_back(sides[i]);
    i = j;
  }
  sides = {};
  Corners out;
  out.reserve(9 * slab.triangles.size());
  std::vector<Vec3> polygon;
  for (std::size_t f = 0; f < slab.triangles.size(); ++f) {
    const Triangle& t = slab.triangles[f];
    polygon.clear();
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
      polygon.push_back(slab.positions[a]);
      if (!std::binary_search(cut.begin(), cut.end(), edge_key(a, b))) continue;
      const Vec3 &lo = slab.positions[std::min(a, b)], &hi = slab.positions[std::max(a, b)];
      const auto pieces = std::max<std::size_t>(1, std::size_t(std::lround((hi - lo).norm() / step)));
      for (std::size_t i = 1; i < pieces; ++i) {
        const std::size_t at = a < b ? i : pieces - i;  // counted from the lower vertex
        polygon.push_back(lo + (hi - lo) * (double(at) / double(pieces)));
      }
    }
    if (polygon.size() == 3) {
      append_face(out, slab, f);
      continue;
    }
    const Vec3 centre = (slab.positions[t[0]] + slab.positions[t[1]] + slab.positions[t[2]]) / 3;
    for (std::size_t i = 0; i < polygon.size(); ++i)
      for (const Vec3& p : {centre, polygon[i], polygon[(i + 1) % polygon.size()]})
        for (int c = 0; c < 3; ++c) out.push_back(p[c]);
  }
  return out;
}

/// A rank's share of the input: faces [first, first + count) of the file's, with the vertices they use,
/// numbered in the file's order.
struct Share {
  TriangleSoup soup;
  std::vector<std::uint32_t> ids;  ///< the file's index of each vertex of `soup`, ascending
  std::uint64_t input_faces = 0;   ///< all of the file's faces
  bool by_parts = false;           ///< read by offsets (else the whole file was read, then cut)
};

/// `faces` (of file indices) renumbered: `ids` gets the file indices they use, ascending, and each corner
/// becomes its position in `ids`. The soup's positions are left to the caller.
TriangleSoup renumbered(std::vector<Triangle> faces, std::vector<std::uint32_t>& ids) {
  ids.clear();
  for (const Triangle& t : faces) ids.insert(ids.end(), t.begin(), t.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  for (Triangle& t : faces)
    for (std::uint32_t& v : t) v = std::uint32_t(std::lower_bound(ids.begin(), ids.end(), v) - ids.begin());
  TriangleSoup soup;
  soup.triangles = std::move(faces);
  return soup;
}

/// Rank `rank` of `ranks` reads its share: a binary PLY of the layout PlyRanges describes by offsets (its
/// faces' records, then the vertex records they use), any other input whole, keeping its share.
Share read_share(const std::string& path, int rank, int ranks) {
  Share share;
  const auto range = [&](std::uint64_t n) {
    return std::pair{n * std::uint64_t(rank) / std::uint64_t(ranks), n * std::uint64_t(rank + 1) / std::uint64_t(ranks)};
  };
  std::optional<PlyRanges> layout;
  if (std::filesystem::path(path).extension() == ".ply") layout = ply_ranges(path);
  if (layout) {
    if (layout->vertices > std::numeric_limits<std::uint32_t>::max())
      throw InputError(path + ": more than 2^32 - 1 vertices");
    share.by_parts = true;
    share.input_faces = layout->faces;
    const auto [first, last] = range(layout->faces);
    share.soup = renumbered(read_ply_faces(path, *layout, first, last - first), share.ids);
    share.soup.positions = read_ply_vertices(path, *layout, share.ids);
    return share;
  }
  ReadResult read = read_mesh(path);
  share.input_faces = read.soup.triangles.size();
  const auto [first, last] = range(share.input_faces);
  std::vector<Triangle> faces(read.soup.triangles.begin() + std::ptrdiff_t(first),
                              read.soup.triangles.begin() + std::ptrdiff_t(last));
  share.soup = renumbered(std::move(faces), share.ids);
  share.soup.positions.reserve(share.ids.size());
  for (const std::uint32_t v : share.ids) share.soup.positions.push_back(read.soup.positions[v]);
  return share;
}

/// A face as sent between ranks: its corners' file indices, then their coordinates.
struct FaceRecord {
  double ids[3];
  double xyz[9];
};
static_assert(sizeof(FaceRecord) == 12 * sizeof(double));

FaceRecord record_of(const Share& share, std::size_t f) {
  FaceRecord r;
  const Triangle& t = share.soup.triangles[f];
  for (int k = 0; k < 3; ++k) {
    r.ids[k] = double(share.ids[t[std::size_t(k)]]);
    for (int c = 0; c < 3; ++c) r.xyz[3 * k + c] = share.soup.positions[t[std::size_t(k)]][c];
  }
  return r;
}

/// Records for each rank, in one buffer: rank d's are records[at[d] .. at[d + 1]).
struct Outbox {
  std::vector<FaceRecord> records;
  std::vector<std::size_t> at;
};

/// Fills an outbox in two passes over the faces: `destinations(f, add)` calls add(d) for each rank d that
/// face f goes to (in the same order both times), `record(f)` makes its record.
template <class Destinations, class Record>
Outbox fill_outbox(std::size_t faces, int ranks, const Destinations& destinations, const Record& record) {
  Outbox box;
  box.at.assign(std::size_t(ranks) + 1, 0);
  for (std::size_t f = 0; f < faces; ++f) destinations(f, [&](int d) { ++box.at[std::size_t(d) + 1]; });
  for (int d = 0; d < ranks; ++d) box.at[std::size_t(d) + 1] += box.at[std::size_t(d)];
  box.records.resize(box.at.back());
  std::vector<std::size_t> next(box.at.begin(), box.at.end() - 1);
  for (std::size_t f = 0; f < faces; ++f) {
    const FaceRecord r = record(f);
    destinations(f, [&](int d) { box.records[next[std::size_t(d)]++] = r; });
  }
  return box;
}

/// Sends each rank its records; returns what every rank sent this one, by sender. Counts are MPI ints:
/// a rank's outbox or inbox is limited to 2^31 − 1 records.
std::vector<FaceRecord> all_to_all(const Outbox& box, MPI_Comm comm) {
  const std::size_t n = box.at.size() - 1;
  EVENMESH_CHECK(box.records.size() <= std::size_t(std::numeric_limits<int>::max()), "an outbox of 2^31 faces");
  MPI_Datatype type;
  MPI_Type_contiguous(12, MPI_DOUBLE, &type);
  MPI_Type_commit(&type);
  std::vector<int> send_counts(n), receive_counts(n), send_at(n), receive_at(n);
  for (std::size_t d = 0; d < n; ++d) {
    send_at[d] = int(box.at[d]);
    send_counts[d] = int(box.at[d + 1] - box.at[d]);
  }
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, receive_counts.data(), 1, MPI_INT, comm);
  std::size_t total = 0;
  for (std::size_t d = 0; d < n; ++d) receive_at[d] = int(total), total += std::size_t(receive_counts[d]);
  EVENMESH_CHECK(total <= std::size_t(std::numeric_limits<int>::max()), "an inbox of 2^31 faces");
  std::vector<FaceRecord> received(total);
  MPI_Alltoallv(box.records.data(), send_counts.data(), send_at.data(), type, received.data(), receive_counts.data(),
                receive_at.data(), type, comm);
  MPI_Type_free(&type);
  return received;
}

/// The received records as a soup, vertices by file index (ascending), so that both sides of a cut number
/// its vertices in the same order.
TriangleSoup soup_of(const std::vector<FaceRecord>& records) {
  std::vector<Triangle> faces(records.size());
  for (std::size_t f = 0; f < records.size(); ++f)
    for (int k = 0; k < 3; ++k) faces[f][std::size_t(k)] = std::uint32_t(records[f].ids[k]);
  std::vector<std::uint32_t> ids;
  TriangleSoup soup = renumbered(std::move(faces), ids);
  soup.positions.resize(ids.size());
  for (std::size_t f = 0; f < records.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const double* p = records[f].xyz + 3 * k;
      soup.positions[soup.triangles[f][std::size_t(k)]] = Vec3(p[0], p[1], p[2]);
    }
  return soup;
}

/// Every face side of a soup as an edge key (lower vertex << 32 | higher), sorted: an edge appears once per
/// face on it.
std::vector<std::uint64_t> sorted_edge_keys(const TriangleSoup& soup) {
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * soup.triangles.size());
  for (const Triangle& t : soup.triangles)
    for (int k = 0; k < 3; ++k) edges.push_back(edge_key(t[std::size_t(k)], t[std::size_t((k + 1) % 3)]));
  std::sort(edges.begin(), edges.end());
  return edges;
}

/// The vertices on boundary edges (edges of one face) of a soup, ascending.
std::vector<std::uint32_t> boundary_vertices(const TriangleSoup& soup) {
  const std::vector<std::uint64_t> edges = sorted_edge_keys(soup);
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) out.push_back(std::uint32_t(edges[i] >> 32)), out.push_back(std::uint32_t(edges[i]));
    i = j;
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/// A remeshed piece, and what its run reported.
struct PieceResult {
  TriangleSoup soup;
  std::size_t o_final = 0;
  int best_iteration = 0, replayed_iterations = 0;
  StageTimes times;
  RemeshStats::PostProcessTimes post_times;
  double seconds = 0;
};
/// A soup as a mesh, repaired without welding (a piece can touch itself at a vertex).
Mesh piece_mesh(const TriangleSoup& piece) {
  RepairOptions repair;
  repair.weld_tolerance = -1;
  RepairResult repaired = repair_soup(piece, repair);
  return std::move(build_mesh(repaired.soup, {}, "piece").mesh);
}

/// Remeshes a piece with its boundary frozen (BoundaryMode::kFixed), consuming it (its soup is freed
/// before the run). Where the piece touches itself at a vertex, that vertex is split into copies
/// (piece_mesh), all frozen where they are.
PieceResult remesh_piece(TriangleSoup piece, RemeshOptions options) {
  const auto t = Clock::now();
  PieceResult out;
  if (piece.triangles.empty()) return out;
  options.boundary = BoundaryMode::kFixed;
  Mesh mesh = piece_mesh(piece);
  piece = TriangleSoup();
  RemeshResult result = remesh(std::move(mesh), options);
  out.times = result.stats.times;
  out.post_times = result.stats.postprocess_times;
  out.o_final = result.stats.o_final;
  out.best_iteration = result.stats.best_iteration;
  out.replayed_iterations = result.stats.replayed_iterations;
  out.soup = to_soup(result.mesh);
  out.seconds = seconds_since(t);
  return out;
}

/// Sends `data` to rank `to` and receives from rank `from` (either may be MPI_PROC_NULL).
template <class T>
std::vector<T> exchange(const std::vector<T>& data, int to, int from, MPI_Comm comm) {
  std::uint64_t send_count = data.size(), receive_count = 0;
  MPI_Sendrecv(&send_count, 1, MPI_UINT64_T, to, 0, &receive_count, 1, MPI_UINT64_T, from, 0, comm,
               MPI_STATUS_IGNORE);
  if (from == MPI_PROC_NULL) receive_count = 0;
  std::vector<T> received(receive_count);
  const std::uint64_t send_bytes = send_count * sizeof(T), receive_bytes = receive_count * sizeof(T);
  EVENMESH_CHECK(send_bytes < (std::uint64_t(1) << 31) && receive_bytes < (std::uint64_t(1) << 31),
                 "a message of more than 2 GiB between two ranks");
  MPI_Sendrecv(data.data(), int(send_bytes), MPI_BYTE, to, 1, received.data(), int(receive_bytes), MPI_BYTE, from, 1,
               comm, MPI_STATUS_IGNORE);
  return received;
}

struct Args {
  std::string input, output, report;
  double emin = 0, emax = 0;
  cli::RelativeTo relative_to = cli::RelativeTo::kAbsolute;
  double band = 4;  // half-width of the round-2 band, in emax
  bool quiet = false;
  RemeshOptions options;
};

/// One piece's run as a rank reports it (all doubles, so that a rank's figures go in one MPI_Gather).
struct PieceFigures {
  double faces_in = 0, faces_out = 0, o_final = 0, seconds = 0, best_iteration = 0, replayed_iterations = 0;
  StageTimes times;
  RemeshStats::PostProcessTimes post;

  PieceFigures() = default;
  PieceFigures(std::size_t faces, const PieceResult& r)
      : faces_in(double(faces)),
        faces_out(double(r.soup.triangles.size())),
        o_final(double(r.o_final)),
        seconds(r.seconds),
        best_iteration(r.best_iteration),
        replayed_iterations(r.replayed_iterations),
        times(r.times),
        post(r.post_times) {}

  [[nodiscard]] nlohmann::json json() const {
    return {{"faces_in", faces_in},
            {"faces", faces_out},
            {"o_final", o_final},
            {"seconds", seconds},
            {"best_iteration", best_iteration},
            {"replayed_iterations", replayed_iterations},
            {"stage_seconds",
             {{"stellar", times.stellar},
              {"valence", times.valence},
              {"smoothing", times.smoothing},
              {"projection", times.projection},
              {"postprocess", times.postprocess},
              {"postprocess_tangent", post.tangent},
              {"postprocess_enforce", post.enforce},
              {"postprocess_free", post.free},
              {"postprocess_fit", post.fit},
              {"postprocess_untangle", post.untangle}}}};
  }
};

struct RankFigures {  // what each rank reports to rank 0
  PieceFigures slab, band;  ///< band: its last round's figures, with the seconds of all its rounds
  double band_rounds = 0;
  double faces_read = 0;  ///< the input's faces this rank read
  double faces = 0, owned_vertices = 0, rim_vertices = 0, edges_outside = 0, peak_rss_mib = 0, seconds = 0;
};
static_assert(sizeof(RankFigures) % sizeof(double) == 0 && std::is_trivially_copyable_v<RankFigures>);

/// A band that leaves edges outside is remeshed again, at most this many times, each time wider.
constexpr int kBandRetries = 2;
/// The half-width of the band at attempt k: 1, 1.5, 2 times the first.
double band_width(double band, int attempt) { return band * (1.0 + 0.5 * attempt); }

struct BandRound {
  TriangleSoup mine;  ///< this rank's faces after the round
  PieceFigures figures;
};

/// One band round over `current`, this rank's faces (consumed). Each face goes by its centroid: within
/// `width` of the lower cut (sent to the lower rank), of the upper cut (this rank's band) or neither (kept).
/// Then a kept face whose three vertices all lie on faces of a band joins it: such a face is a notch in
/// the band's rim, which the band's remesh could close with a face over it (the same triangle twice in the
/// output). The band, with the faces the upper rank sent, is welded by exact position and remeshed with its
/// rim frozen.
BandRound band_round(TriangleSoup current, double width, const Slabs& slabs, int rank, int ranks,
                     const RemeshOptions& band_options, MPI_Comm comm) {
  enum Place : std::uint8_t { kKept, kLower, kBand };
  std::vector<std::uint8_t> place(current.triangles.size(), kKept);
  for (std::size_t f = 0; f < current.triangles.size(); ++f) {
    const double x = centroid_coordinate(current, f, slabs.axis);
    if (rank > 0 && x < slabs.cuts[std::size_t(rank - 1)] + width)
      place[f] = kLower;
    else if (rank + 1 < ranks && x >= slabs.cuts[std::size_t(rank)] - width)
      place[f] = kBand;
  }
  std::vector<std::uint8_t> on(current.positions.size() * 3, 0);  // on[3v + p]: v lies on a face of place p
  for (bool grew = true; grew;) {
    grew = false;
    for (std::size_t f = 0; f < current.triangles.size(); ++f)
      if (place[f] != kKept)
        for (const std::uint32_t v : current.triangles[f]) on[3 * std::size_t(v) + place[f]] = 1;
    for (std::size_t f = 0; f < current.triangles.size(); ++f) {
      if (place[f] != kKept) continue;
      for (const std::uint8_t p : {kLower, kBand}) {
        const Triangle& t = current.triangles[f];
        if (on[3 * std::size_t(t[0]) + p] && on[3 * std::size_t(t[1]) + p] && on[3 * std::size_t(t[2]) + p]) {
          place[f] = p;
          grew = true;
          break;
        }
      }
    }
  }
  on = {};
  Corners to_lower, band_corners, kept;
  for (std::size_t f = 0; f < current.triangles.size(); ++f)
    append_face(place[f] == kLower ? to_lower : place[f] == kBand ? band_corners : kept, current, f);
  current = TriangleSoup();
  const Corners from_upper =
      exchange(to_lower, rank > 0 ? rank - 1 : MPI_PROC_NULL, rank + 1 < ranks ? rank + 1 : MPI_PROC_NULL, comm);
  to_lower = Corners();
  band_corners.insert(band_corners.end(), from_upper.begin(), from_upper.end());
  TriangleSoup band_piece = weld(band_corners);
  band_corners = Corners();
  const std::size_t band_faces_in = band_piece.triangles.size();
  PieceResult band_result = remesh_piece(std::move(band_piece), band_options);
  BandRound out;
  out.figures = PieceFigures(band_faces_in, band_result);
  for (std::size_t f = 0; f < band_result.soup.triangles.size(); ++f) append_face(kept, band_result.soup, f);
  band_result.soup = TriangleSoup();
  out.mine = weld(kept);
  return out;
}

int run(const Args& a, MPI_Comm comm) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const auto start = Clock::now();
  const auto say = [&](const std::string& line) {
    if (rank == 0 && !a.quiet) std::fprintf(stderr, "evenmesh-mpi: %s\n", line.c_str());
  };
  if (std::filesystem::path(a.output).extension() != ".ply") {
    if (rank == 0) std::fprintf(stderr, "evenmesh-mpi: error: it writes binary PLY only: name the output *.ply\n");
    return 1;
  }

  // Every rank reads its share of the input's faces (read_share), and the ranks compute the same interval
  // and slabs from all shares together. An error (a bad file, a bad interval) is reported by the lowest
  // rank that has it; every rank then stops.
  const auto failed_somewhere = [&](const std::string& problem) {
    int failed = problem.empty() ? ranks : rank, first_failed = ranks;
    MPI_Allreduce(&failed, &first_failed, 1, MPI_INT, MPI_MIN, comm);
    if (rank == first_failed) std::fprintf(stderr, "evenmesh-mpi: error: %s\n", problem.c_str());
    return first_failed < ranks;
  };
  RankFigures figures;
  Share share;
  std::string problem;
  try {
    cli::check_interval(cli::IntervalArgs{a.emin, a.emax, a.relative_to});
    share = read_share(a.input, rank, ranks);
  } catch (const Error& e) {
    problem = e.what();
  }
  if (failed_somewhere(problem)) return 1;

  // The bounding box (an elementwise minimum), the mean edge (face sides: on a closed input, each edge is
  // two sides; summed in rank order, so that the result does not depend on the reduction), the slabs.
  std::array<double, 6> bounds = face_bounds(share.soup), all_bounds;
  MPI_Allreduce(bounds.data(), all_bounds.data(), 6, MPI_DOUBLE, MPI_MIN, comm);
  double sides[2] = {0, 0};
  for (const Triangle& t : share.soup.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = t[std::size_t(k)], v = t[std::size_t((k + 1) % 3)];
      if (u == v) continue;
      sides[0] += (share.soup.positions[u] - share.soup.positions[v]).norm();
      sides[1] += 1;
    }
  std::vector<double> all_sides(2 * std::size_t(ranks));
  MPI_Allgather(sides, 2, MPI_DOUBLE, all_sides.data(), 2, MPI_DOUBLE, comm);
  RemeshOptions options = a.options;
  Slabs slabs;
  double band = 0;
  try {
    const Vec3 size(-all_bounds[3] - all_bounds[0], -all_bounds[4] - all_bounds[1], -all_bounds[5] - all_bounds[2]);
    if (share.input_faces == 0 || !size.allFinite()) throw InputError(a.input + ": the input has no faces");
    double sum = 0, count = 0;
    for (int r = 0; r < ranks; ++r) sum += all_sides[2 * std::size_t(r)], count += all_sides[2 * std::size_t(r) + 1];
    const double scale = a.relative_to == cli::RelativeTo::kAbsolute   ? 1.0
                         : a.relative_to == cli::RelativeTo::kMeanEdge ? (count > 0 ? sum / count : 0.0)
                                                                       : size.norm();
    if (!(scale > 0) || !std::isfinite(scale))
      throw InputError("the reference mesh has no extent to scale --emin / --emax by");
    options.emin = a.emin * scale;
    options.emax = a.emax * scale;
    band = a.band * options.emax;
    const int axis = longest_axis(all_bounds);
    const double low = all_bounds[std::size_t(axis)], high = -all_bounds[std::size_t(axis + 3)];
    std::vector<std::uint64_t> histogram =
        area_histogram(share.soup, axis, low, high, area_quantum(size.norm(), share.input_faces)), summed(kSlabBins);
    MPI_Allreduce(histogram.data(), summed.data(), int(kSlabBins), MPI_UINT64_T, MPI_SUM, comm);
    slabs = slabs_from_histogram(axis, low, high, summed, ranks);
    if (ranks > 1 && thinnest_slab(slabs) < 2 * band + 2 * options.emax)
      throw InputError("the input is too small for " + std::to_string(ranks) + " ranks at this interval: its " +
                       "thinnest slab is " + std::to_string(thinnest_slab(slabs)) +
                       " wide, under 2·(band + emax) = " + std::to_string(2 * band + 2 * options.emax) +
                       " (fewer ranks, or a finer interval)");
  } catch (const Error& e) {
    problem = e.what();
  }
  if (failed_somewhere(problem)) return 1;
  say("interval [" + std::to_string(options.emin) + ", " + std::to_string(options.emax) + "], " +
      std::to_string(ranks) + " slabs across axis " + "xyz"[slabs.axis] + (share.by_parts ? ", input read by parts" : ""));

  // Each face to the rank of its slab; and to rank c, the faces with a corner within reach of cut c (the
  // input around the band that rank c remeshes in round 2, its reference there).
  const double reach = band_width(band, kBandRetries) + 4 * options.emax;
  const std::size_t faces_read = share.soup.triangles.size();
  const auto face_record = [&](std::size_t f) { return record_of(share, f); };
  Outbox outbox = fill_outbox(
      faces_read, ranks,
      [&](std::size_t f, const auto& add) { add(slab_of(slabs, centroid_coordinate(share.soup, f, slabs.axis))); },
      face_record);
  std::vector<FaceRecord> received = all_to_all(outbox, comm);
  outbox = Outbox();
  TriangleSoup slab_input = soup_of(received);
  received = {};
  outbox = fill_outbox(
      faces_read, ranks,
      [&](std::size_t f, const auto& add) {
        for (std::size_t c = 0; c < slabs.cuts.size(); ++c)
          for (const std::uint32_t v : share.soup.triangles[f])
            if (std::abs(share.soup.positions[v][slabs.axis] - slabs.cuts[c]) <= reach) {
              add(int(c));
              break;
            }
      },
      face_record);
  share = Share();
  figures.faces_read = double(faces_read);
  received = all_to_all(outbox, comm);
  outbox = Outbox();
  Corners band_input;
  band_input.reserve(9 * received.size());
  for (const FaceRecord& r : received) band_input.insert(band_input.end(), r.xyz, r.xyz + 9);
  received = {};
  Corners part_corners = slab_faces(slab_input, 0.5 * (options.emin + options.emax));
  slab_input = TriangleSoup();
  TriangleSoup part = weld(part_corners);
  part_corners = Corners();

  // Round 1: the slab, its cut edges frozen. Its post-processing leaves the edges near the cut alone (half
  // the band's width of a cut vertex): round 2 remeshes them with the cut free, and next to the frozen cut
  // of fine input edges some cannot reach the interval, which cost the post-processing most of its time.
  const std::size_t slab_faces_in = part.triangles.size();
  RemeshOptions slab_options = options;
  slab_options.fixed_boundary_margin = ranks > 1 ? 0.5 * band : 0.0;
  PieceResult round1 = remesh_piece(std::move(part), slab_options);
  figures.slab = PieceFigures(slab_faces_in, round1);
  MPI_Barrier(comm);
  say("round 1 (slabs) done at " + std::to_string(seconds_since(start)) + " s");

  // Round 2: the bands around the cuts, each remeshed by the lower of its two ranks (band_round). A band
  // that leaves edges outside the interval, always next to its frozen rim, is remeshed again, wider, from
  // the mesh as it is then: its old rim is inside the new band (at most kBandRetries times, while the
  // slabs are thick enough).
  RemeshOptions band_options = options;
  if (!band_input.empty()) band_options.reference = std::make_shared<const Mesh>(piece_mesh(weld(band_input)));
  band_input = Corners();
  // No cone tips in the band: they would be found on its round-1 mesh, where a vertex that round left off
  // the surface next to the frozen cut looks like one, and would be kept there (the tips of the input in
  // the band were kept in place by round 1 and are ordinary vertices now).
  band_options.features.tip_deficit_deg = 0;
  TriangleSoup mine = std::move(round1.soup);
  round1.soup = TriangleSoup();
  for (int attempt = 0;; ++attempt) {
    const double width = band_width(band, attempt);
    const double next = band_width(band, attempt + 1);
    const bool last = attempt == kBandRetries || thinnest_slab(slabs) < 2 * next + 2 * options.emax;
    // Until the last attempt, a band's last edges are left for a wider band, not lifted off the surface.
    band_options.enforce.unbounded_free_retry = last;
    BandRound b = band_round(std::move(mine), width, slabs, rank, ranks, band_options, comm);
    mine = std::move(b.mine);
    const double earlier_seconds = figures.band.seconds;
    figures.band = b.figures;
    figures.band.seconds += earlier_seconds;
    figures.band_rounds = attempt + 1;
    double left = b.figures.o_final, most = 0;
    MPI_Allreduce(&left, &most, 1, MPI_DOUBLE, MPI_MAX, comm);
    if (most == 0 || last) break;
    say("round 2: a band left " + std::to_string(std::size_t(most)) + " edges outside; again " +
        std::to_string(next / options.emax) + " emax wide");
  }
  band_options.reference.reset();
  MPI_Barrier(comm);
  say("round 2 (bands) done at " + std::to_string(seconds_since(start)) + " s");

  // Global vertex ids: a vertex on the rims of two ranks belongs to the lower one.
  const std::vector<std::uint32_t> rim = boundary_vertices(mine);
  std::vector<double> rim_positions;
  for (const std::uint32_t v : rim)
    for (int c = 0; c < 3; ++c) rim_positions.push_back(mine.positions[v][c]);
  const int lower = rank > 0 ? rank - 1 : MPI_PROC_NULL, upper = rank + 1 < ranks ? rank + 1 : MPI_PROC_NULL;
  const std::vector<double> upper_rim = exchange(rim_positions, lower, upper, comm);  // upper's, sent down
  const std::vector<double> lower_rim = exchange(rim_positions, upper, lower, comm);  // lower's, sent up
  std::unordered_map<PositionKey, std::uint32_t, PositionHash> lower_index;
  for (std::size_t i = 0; i < lower_rim.size() / 3; ++i)
    lower_index.emplace(key_of(Vec3(lower_rim[3 * i], lower_rim[3 * i + 1], lower_rim[3 * i + 2])), std::uint32_t(i));
  std::vector<std::int64_t> global(mine.positions.size(), -1);
  std::vector<char> from_lower(mine.positions.size(), 0);
  for (const std::uint32_t v : rim)
    if (lower_index.count(key_of(mine.positions[v]))) from_lower[v] = 1;
  std::uint64_t owned = 0;
  for (std::size_t v = 0; v < mine.positions.size(); ++v) owned += from_lower[v] ? 0 : 1;
  std::uint64_t vertex_offset = 0, face_offset = 0, faces = mine.triangles.size();
  MPI_Exscan(&owned, &vertex_offset, 1, MPI_UINT64_T, MPI_SUM, comm);
  MPI_Exscan(&faces, &face_offset, 1, MPI_UINT64_T, MPI_SUM, comm);
  if (rank == 0) vertex_offset = face_offset = 0;
  std::uint64_t next = vertex_offset;
  for (std::size_t v = 0; v < mine.positions.size(); ++v)
    if (!from_lower[v]) global[v] = std::int64_t(next++);
  // The ids of the upper rank's rim vertices that are ours, in its order (-1: not ours), sent up.
  std::unordered_map<PositionKey, std::uint32_t, PositionHash> my_index;
  for (const std::uint32_t v : rim) my_index.emplace(key_of(mine.positions[v]), v);
  std::vector<std::int64_t> ids_for_upper(upper_rim.size() / 3, -1);
  for (std::size_t i = 0; i < ids_for_upper.size(); ++i) {
    const auto it = my_index.find(key_of(Vec3(upper_rim[3 * i], upper_rim[3 * i + 1], upper_rim[3 * i + 2])));
    if (it != my_index.end()) {
      EVENMESH_CHECK(!from_lower[it->second], "a vertex shared by three consecutive ranks");
      ids_for_upper[i] = global[it->second];
    }
  }
  const std::vector<std::int64_t> ids_from_lower = exchange(ids_for_upper, upper, lower, comm);
  for (std::size_t i = 0; i < rim.size(); ++i)
    if (from_lower[rim[i]]) {
      EVENMESH_CHECK(i < ids_from_lower.size() && ids_from_lower[i] >= 0, "a rim vertex without its lower id");
      global[rim[i]] = ids_from_lower[i];
    }

  // The output: one binary PLY, each rank writing its own vertices and faces at their offsets, into a
  // temporary file that replaces the output only when every rank has written its share.
  std::uint64_t total_vertices = 0, total_faces = 0;
  MPI_Allreduce(&owned, &total_vertices, 1, MPI_UINT64_T, MPI_SUM, comm);
  MPI_Allreduce(&faces, &total_faces, 1, MPI_UINT64_T, MPI_SUM, comm);
  if (total_vertices >= (std::uint64_t(1) << 31))
    throw InputError("the output has 2^31 vertices or more, beyond a PLY int index");
  const std::string header = "ply\nformat binary_little_endian 1.0\ncomment evenmesh-mpi, " + std::to_string(ranks) +
                             " ranks\nelement vertex " + std::to_string(total_vertices) +
                             "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                             std::to_string(total_faces) + "\nproperty list uchar int vertex_indices\nend_header\n";
  std::vector<char> vertex_bytes(owned * 24), face_bytes(faces * 13);
  std::size_t at = 0;
  for (std::size_t v = 0; v < mine.positions.size(); ++v)
    if (!from_lower[v]) std::memcpy(vertex_bytes.data() + 24 * at++, mine.positions[v].data(), 24);
  for (std::size_t f = 0; f < faces; ++f) {
    char* record = face_bytes.data() + 13 * f;
    record[0] = 3;
    for (int k = 0; k < 3; ++k) {
      const auto id = std::int32_t(global[mine.triangles[f][std::size_t(k)]]);
      std::memcpy(record + 1 + 4 * k, &id, 4);
    }
  }
  const std::string temporary = a.output + ".partial";
  MPI_File file;
  if (MPI_File_open(comm, temporary.c_str(), MPI_MODE_CREATE | MPI_MODE_WRONLY, MPI_INFO_NULL, &file) != MPI_SUCCESS)
    throw InputError("cannot open " + temporary + " for writing");
  MPI_File_set_size(file, 0);
  if (rank == 0) MPI_File_write_at(file, 0, header.data(), int(header.size()), MPI_CHAR, MPI_STATUS_IGNORE);
  const auto write_block = [&](MPI_Offset offset, const std::vector<char>& bytes) {
    constexpr std::size_t kChunk = std::size_t(1) << 30;
    for (std::size_t done = 0; done < bytes.size(); done += kChunk) {
      const std::size_t n = std::min(kChunk, bytes.size() - done);
      MPI_File_write_at(file, offset + MPI_Offset(done), bytes.data() + done, int(n), MPI_BYTE, MPI_STATUS_IGNORE);
    }
  };
  write_block(MPI_Offset(header.size() + 24 * vertex_offset), vertex_bytes);
  write_block(MPI_Offset(header.size() + 24 * total_vertices + 13 * face_offset), face_bytes);
  MPI_File_close(&file);
  MPI_Barrier(comm);
  if (rank == 0) std::filesystem::rename(temporary, a.output);

  // Edges outside the interval, each counted by one rank: a rim edge shared with the lower rank (both ends
  // its vertices) is that rank's.
  std::uint64_t outside = 0;
  {
    std::vector<std::uint64_t> edges = sorted_edge_keys(mine);
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (const std::uint64_t e : edges) {
      const auto u = std::uint32_t(e >> 32), w = std::uint32_t(e);
      if (from_lower[u] && from_lower[w]) continue;
      const double l = (mine.positions[u] - mine.positions[w]).norm();
      outside += l < options.emin || l > options.emax ? 1 : 0;
    }
  }
  std::uint64_t total_outside = 0;
  MPI_Allreduce(&outside, &total_outside, 1, MPI_UINT64_T, MPI_SUM, comm);

  figures.faces = double(faces);
  figures.edges_outside = double(outside);
  figures.owned_vertices = double(owned);
  figures.rim_vertices = double(rim.size());
  figures.peak_rss_mib = double(cli::peak_rss_bytes()) / (1024.0 * 1024.0);
  figures.seconds = seconds_since(start);
  constexpr int kFields = sizeof(RankFigures) / sizeof(double);
  std::vector<RankFigures> all(std::size_t(rank == 0 ? ranks : 0));
  MPI_Gather(&figures, kFields, MPI_DOUBLE, all.data(), kFields, MPI_DOUBLE, 0, comm);
  if (rank == 0) {
    nlohmann::json per_rank = nlohmann::json::array();
    for (int r = 0; r < ranks; ++r) {
      const RankFigures& f = all[std::size_t(r)];
      per_rank.push_back({{"rank", r},
                          {"slab", f.slab.json()},
                          {"band", f.band.json()},
                          {"band_rounds", f.band_rounds},
                          {"input_faces_read", f.faces_read},
                          {"faces", f.faces},
                          {"edges_outside", f.edges_outside},
                          {"owned_vertices", f.owned_vertices},
                          {"rim_vertices", f.rim_vertices},
                          {"peak_rss_mib", f.peak_rss_mib},
                          {"seconds", f.seconds}});
      if (!a.quiet)
        std::fprintf(stderr,
                     "evenmesh-mpi: rank %d: slab %.0f input faces -> %.0f (%.2f s); band %.0f -> %.0f faces (%.2f s, "
                     "%.0f round(s), %.0f edges outside); %.0f faces written; peak RSS %.0f MiB\n",
                     r, f.slab.faces_in, f.slab.faces_out, f.slab.seconds, f.band.faces_in, f.band.faces_out,
                     f.band.seconds, f.band_rounds, f.band.o_final, f.faces, f.peak_rss_mib);
    }
    say("wrote " + a.output + ": " + std::to_string(total_vertices) + " vertices, " + std::to_string(total_faces) +
        " faces in " + std::to_string(seconds_since(start)) + " s");
    if (!a.report.empty()) {
      const nlohmann::json report = {{"ranks", ranks},
                                     {"input", a.input},
                                     {"output", a.output},
                                     {"interval", {{"emin", options.emin}, {"emax", options.emax}}},
                                     {"slabs", {{"axis", slabs.axis}, {"cuts", slabs.cuts}}},
                                     {"band_half_width", band},
                                     {"vertices", total_vertices},
                                     {"faces", total_faces},
                                     {"edges_outside", total_outside},
                                     {"seconds", seconds_since(start)},
                                     {"per_rank", per_rank}};
      std::ofstream(a.report) << report.dump(2) << "\n";
    }
    if (total_outside > 0) say(std::to_string(total_outside) + " edges are outside the interval");
  }
  return total_outside > 0 ? cli::kExitOutOfInterval : cli::kExitOk;
}

}  // namespace
}  // namespace evenmesh::mpi

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  using namespace evenmesh;
  mpi::Args a;
  // Ranks on one machine share its cores.
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int local_ranks = 1;
  MPI_Comm_size(node, &local_ranks);
  MPI_Comm_free(&node);
  a.options.threads = int(std::max(1u, std::thread::hardware_concurrency() / unsigned(local_ranks)));

  CLI::App app("evenmesh-mpi: one mesh remeshed by several MPI processes (docs/distributed.md)");
  app.require_subcommand(1);
  CLI::App* cmd = app.add_subcommand("remesh", "Remesh so that every edge length lies in [emin, emax]");
  cmd->add_option("input", a.input, "Input mesh (.obj, .ply, .off, .stl)")->required();
  cmd->add_option("-o,--output", a.output, "Output mesh (binary PLY)")->required();
  cli::add_job_options(*cmd, a.emin, a.emax, a.relative_to, a.options);
  cmd->add_option("-t,--threads", a.options.threads, "Worker threads per rank (default: the cores / ranks per machine)");
  cmd->add_option("--band", a.band, "Half-width of the round-2 band around each cut, in emax")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 100.0));
  cmd->add_option("--report", a.report, "Write a JSON report (per-rank figures)");
  cmd->add_flag("-q,--quiet", a.quiet, "No progress or summary on stderr");
  int status = 0;
  try {
    app.parse(argc, argv);
    status = mpi::run(a, MPI_COMM_WORLD);
  } catch (const CLI::ParseError& e) {
    status = rank == 0 ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 2);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evenmesh-mpi: error (rank %d of %d): %s\n", rank, ranks, e.what());
    // An error on one rank leaves the others waiting on it: end them all.
    if (ranks > 1) MPI_Abort(MPI_COMM_WORLD, 1);
    status = 1;
  }
  MPI_Finalize();
  return status;
}
