#pragma once
// Sharp features: the creases of the input, found by dihedral angle, and their corners. The remesher keeps
// them (docs/method.md, "Features"): feature edges (kEdgeFeature) form curves that the stages treat like
// boundaries, so a curve is split and collapsed only along itself and never flipped, its vertices
// (kVertexFeature) project onto the input's feature polylines, and its corners are locked.

#include "engine/mesh/mesh.h"

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace evenmesh {

struct FeatureOptions {
  /// Mark creases by dihedral angle (edges already marked are kept either way). On by default: the CAD
  /// models keep their shape (fandisk and the cheese at a third to a quarter of the Hausdorff distance
  /// without), and the scans keep none of the folds of noise their facets make (the length and flank rules
  /// below), so they come out as without detection (bench/README.md, "Features").
  bool detect = true;
  /// An interior edge is a crease where the normals of its two faces differ by more than this many degrees.
  /// 60 (CGAL's examples): on CAD models it keeps more of the creases than 70, which misses the rims that fold
  /// by less.
  double angle = 60;
  /// A crease vertex is a corner where its curve turns by more than this many degrees.
  double corner_angle = 60;
  /// Detected creases whose connected piece of feature edges is shorter than this (absolute length) are
  /// dropped: on scans, a 60° fold of a few noisy facets is not a feature, and each of its ends would be a
  /// locked corner. The remesher sets 10·emax when this is negative (the default): at 5·emax the rim of
  /// igea's cut back kept 7 pieces of 4 to 9 edges, and igea at P1 ended farther from its input (Hausdorff
  /// 0.134 % of the diagonal against 0.113 % without them); the cheese's shortest crease is 18.8·emax at
  /// L = 1 %.
  double min_curve_length = -1;
  /// Detected creases whose connected piece is rough are dropped too: where the median, over the piece's
  /// edges, of the sharpest other edge of the edge's two faces that is not sharper than `angle` (its flank)
  /// folds by more than this many degrees. A crease of a machined part runs between smooth patches
  /// (medians of 1.4 to 15 degrees on fandisk and the cheese); on a scan a sharp fold of a few noisy facets
  /// sits among other folds (30 to 45 degrees on the bunny's pieces). 180: never.
  double max_flank_angle = 20;
  /// Of two corners closer than this (absolute; the remesher sets 2·emin when negative), only the first
  /// stays a corner, junctions and curve ends before sharp turns (a turn left unlocked still slides along
  /// its curve), then in vertex order: a curve piece between two locked vertices shorter than 2·emin may
  /// have no cut into edges of [emin, emax] (docs/method.md, "Features").
  double min_corner_spacing = -1;
  /// A closed feature curve (a loop without corners, off the boundary) shorter than this (absolute; the
  /// remesher sets 3·emin when negative) is not kept: three edges of at least emin do not fit on it.
  double min_loop_length = -1;
  /// Two detected creases leaving a vertex closer than this many degrees apart make a wedge the interval
  /// cannot follow (narrower than 2·asin(emin / (2·emax)), the first vertices on the two curves cannot be an
  /// edge of the interval apart): the weaker crease (smaller dihedral angle) is unmarked from the vertex
  /// along wedge_clearance of its length. 0, the default: never; negative: the remesher sets that bound.
  /// Off by default (`--open-wedges` in the CLI): closer to the input at the creases, but with a few more
  /// self-intersections on fandisk at 0.5 % (bench/README.md, "Features").
  double min_wedge_angle = 0;
  double wedge_clearance = -1;  ///< absolute; the remesher sets 2·emax when negative
  /// A crease that ends one edge short of another curve (a hole's rim that stops a fraction of an edge
  /// before the box edge it runs into, its last edge folding a little less than `angle`) is joined to it:
  /// with detection on, of the end's edges to a vertex of another feature curve or of the boundary that are
  /// no longer than join_length and fold by more than join_angle degrees, the sharpest is marked. Left
  /// dangling, the end is a corner too close to the other curve for edges of the interval to pass between
  /// them (the cheese's hole rims: docs/method.md, "Features"). 0: never;
  /// negative (the default): half of `angle`. join_length: absolute; the remesher sets 2·emin when negative
  /// (without it, nothing is joined).
  double join_angle = -1;
  double join_length = -1;
  /// Cone tips, kept in place with or without creases (find_cone_tips): vertices where the surface within
  /// tip_radius turns by a total angle deficit (2π minus the corner angles, summed over the vertices
  /// there) of more than tip_deficit_deg degrees: the point of a spike or a sharp corner that edges of
  /// the interval would cut off. 0: never. tip_radius: absolute; the remesher sets emin / 2 when negative.
  double tip_deficit_deg = 100;
  double tip_radius = -1;
  /// A vertex on a crease piece (edges sharper than `angle`) this long or longer is no cone tip: such a
  /// crease is one the remesh rounds without --feature-angle, and its corner kept alone pinched it (the
  /// cheese, whose crease network is 35 times its diagonal). Absolute; the remesher sets 20·emax when
  /// negative (rocker-arm's two spikes lie on pieces 5 and 11.5 times L = 0.5 % of its diagonal long).
  double tip_crease_length = -1;
  /// Feature edges given by the caller, as pairs of the input's vertex ids (either order): marked
  /// kEdgeFeature before detection, never dropped. Each pair must be an edge of the input (InputError
  /// otherwise). The same as marking the input's edges kEdgeFeature.
  std::vector<std::array<VertexId, 2>> edges;
  /// Vertices given by the caller that stay where they are (input vertex ids): locked (kVertexLocked) like
  /// the caller's own locks, which the output keeps; on a feature curve they end its pieces.
  std::vector<VertexId> corners;
};

/// Marks options.edges kEdgeFeature and locks options.corners on `mesh` (the input, or a copy with the same
/// vertex ids). Returns how many edges and vertices were not marked already. Throws InputError naming the
/// pair or vertex that is not an edge or a live vertex of the mesh.
std::array<std::size_t, 2> apply_user_features(Mesh& mesh, const FeatureOptions& options);

struct FeatureMarks {
  std::size_t edges = 0;             ///< feature edges (marked before or detected)
  std::size_t detected_edges = 0;    ///< of which found by the dihedral angle
  std::size_t dropped_edges = 0;     ///< sharp edges dropped with pieces shorter than min_curve_length
  std::size_t rough_edges = 0;       ///< sharp edges dropped with rough pieces (max_flank_angle)
  std::size_t merged_corners = 0;    ///< corners left unlocked for being closer than min_corner_spacing to another
  std::size_t short_loops = 0;       ///< feature loops shorter than min_loop_length, unmarked
  std::size_t short_loop_edges = 0;  ///< their edges
  std::size_t opened_wedges = 0;     ///< narrow wedges opened (min_wedge_angle)
  std::size_t wedge_edges = 0;       ///< crease edges unmarked to open them
  std::size_t joined_ends = 0;       ///< crease ends joined to a nearby feature vertex (join_angle)
  std::size_t curve_vertices =
      0;  ///< vertices with exactly two feature edges (and no boundary edge) that are not corners
  std::vector<VertexId> corners;  ///< ascending: other feature-edge counts, sharp turns, and feature ends on a boundary
};

/// Marks the mesh's features: with options.detect, every interior edge sharper than options.angle gets
/// kEdgeFeature (on both halfedges); then every vertex with a feature edge gets kVertexFeature. The corners
/// are returned, not locked: the remesher locks them for the run (and unlocks them at the end), so that
/// the caller's own locks are left as they were. Deterministic.
FeatureMarks mark_features(Mesh& mesh, const FeatureOptions& options);

/// The cone tips of `mesh` (FeatureOptions::tip_deficit_deg): interior vertices with a positive angle
/// deficit whose Euclidean ball of `radius`, walked along edges from them and not reaching the boundary,
/// holds a total deficit above `min_deficit_deg` degrees, and which lie on no crease piece (connected
/// edges sharper than `crease_angle`) of length `crease_length` or more: a corner of such a crease is the
/// features' to keep (with --feature-angle), and kept alone, on a crease the remesh rounds, it only
/// pinched the crease (the cheese). By descending total (then id), each kept only when it lies at least
/// `spacing` from the tips kept before and from each of `taken` (the corners already fixed). Ascending
/// ids. Parallel; deterministic.
std::vector<VertexId> find_cone_tips(const Mesh& mesh, double radius, double min_deficit_deg, double spacing,
                                     const std::vector<Vec3>& taken, double crease_angle = 60,
                                     double crease_length = std::numeric_limits<double>::infinity());

/// The unit direction of the feature curve at feature vertex v: from one of its two feature neighbours to
/// the other. Zero unless v has exactly two feature edges (a corner or a curve's end does not slide).
Vec3 feature_tangent(const Mesh& mesh, VertexId v);

/// The dihedral angle of an interior edge in degrees: the angle between its two faces' normals (0: flat;
/// 0 for a boundary edge or a degenerate face).
double dihedral_angle_deg(const Mesh& mesh, HalfedgeId h);

}  // namespace evenmesh
