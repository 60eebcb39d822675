#pragma once
// Options and statistics of the interval enforcement stage (engine/remesh/enforce.h).

#include "engine/remesh/edge_scope.h"

#include <cstddef>

namespace evenmesh {

struct EnforceOptions {
  bool enabled = true;
  int max_rounds = 40;  ///< relaxation + topology rounds; stops earlier when no bad edge is left or 2 rounds in a row
                        ///< gain less than 1 % on the fewest bad edges a round has left
  int relax_sweeps = 4;  ///< vertex relaxation sweeps per round
  int region_rings = 3;  ///< rings n of the edge-star regions solved jointly each round (0: vertex relaxation only)
  double margin = 0.1;   ///< the target band lies this fraction of (emax - emin) inside [emin, emax] on each side
  bool topology = true;  ///< allow energy-decreasing flips and collapses of bad edges
  double cg_tolerance = 1e-10;  ///< of the region solves, as PostProcessOptions::cg_tolerance
  bool fold_guard = true;       ///< of the region solves, as PostProcessOptions::fold_guard
  /// Refuse a topological fix (flip, collapse, split, curve respacing) that leaves more self-intersecting
  /// face pairs within three rings of the edge than there were, and undo a vertex move (of the relaxation
  /// or of the region solves) that leaves more within move_check_rings rings of the vertex
  /// (engine/remesh/local_intersections.h).
  bool intersection_guard = true;
  /// How far the crossing check of a vertex move looks. The remesher sets 4 on a mesh with feature edges:
  /// there bevels and wedges fold the surface back within a few edges, and two rings missed most of the
  /// crossings the free mode's guarded moves made (bench/README.md, "Crossing guard on the region
  /// solves"); elsewhere two rings were enough on the shared models, for less work.
  int move_check_rings = 2;
  /// With intersection_guard, in the free mode (vertices off the surface) also count the whole mesh's
  /// crossings after each round's moves (region solves and relaxation) and put back the moved corners of
  /// every new pair (revert_new_crossings), for the crossings farther than move_check_rings. The remesher
  /// sets it on a mesh with feature edges: on the cheese at 0.5 % with creases the guarded free attempt
  /// took the mesh from 12 pairs to 16 within the rings' checks (bench/README.md, "Whole-mesh crossing
  /// checks at creases"). About one count per round; the free mode runs only on the last edges outside.
  bool whole_mesh_check_free = false;
  /// In the free mode, no vertex goes farther than this many times emin from the input surface (a move,
  /// a split's middle or a collapse's survivor beyond it is pulled back to that distance; 0: unbounded).
  double free_max_offset = 0.25;
  /// After the free mode's attempts within free_max_offset, run it again unbounded for the edges still
  /// outside (the interval comes first). A caller with another way out turns it off: evenmesh-mpi widens a
  /// band instead, whose last edges lie beside its frozen rim, where the unbounded mode had lifted
  /// vertices 0.85 emax off the surface.
  bool unbounded_free_retry = true;
  /// The edges left as they are, outside the interval or not (set by the remesher): a frozen boundary's
  /// (BoundaryMode::kFixed: the boundary is a seam with a neighbouring piece, which must find it
  /// unchanged), and those within RemeshOptions::fixed_boundary_margin of it.
  EdgeScope scope;
};

struct EnforceStats {
  std::size_t bad_before = 0, bad_after = 0;
  int rounds = 0;
  std::size_t moves = 0, flips = 0, collapses = 0, splits = 0;
  std::size_t curve_recounts = 0;     ///< curve chains given another number of edges or respaced (try_recount_curve)
  std::size_t crossing_refusals = 0;  ///< topological fixes undone or not made for a self-intersection
  /// Attempts without the crossing guard that left no fewer edges outside than before them, and were taken
  /// back (remesh()).
  std::size_t unguarded_taken_back = 0;
  /// The guarded chain left edges outside, and the chain ran once more without the guard from where it
  /// left the mesh (remesh()).
  bool local_retry = false;
  /// Edges were still left outside after the local retry: the enforcement ran again from its start without
  /// the crossing guard (remesh()).
  bool unguarded_retry = false;
};

}  // namespace evenmesh
