#pragma once
// A command's interval: --emin and --emax as given, checked once, and resolved to absolute lengths on a
// mesh when --relative-to makes them factors of its mean edge or bounding-box diagonal. Shared by remesh,
// repair, evaluate, scaling, figures and the Python module, so that every one reads them alike.

#include "engine/mesh/build.h"
#include "tools/cli/commands.h"

namespace evenmesh::cli {

/// --emin, --emax and --relative-to as given.
struct IntervalArgs {
  double emin = 0, emax = 0;
  RelativeTo relative_to = RelativeTo::kAbsolute;
};

/// InputError unless emin and emax are finite, emin > 0 and emax > emin; the messages name the options.
void check_interval(const IntervalArgs& interval);

/// The length --relative-to names: the mesh's mean edge length, its bounding-box diagonal, or 1.
double relative_scale(const Mesh& mesh, double bbox_diagonal, RelativeTo relative_to);
double relative_scale(const BuildResult& built, RelativeTo relative_to);
/// The same on a soup that may not be a manifold: the mean length of its distinct edges, or the diagonal
/// of its faces' vertices. InputError when that length is not a finite number > 0.
double relative_scale(const TriangleSoup& soup, RelativeTo relative_to);

/// An interval in absolute lengths, with the scale its factors were multiplied by (1 when absolute).
struct Interval {
  double emin = 0, emax = 0, scale = 1;
};

/// check_interval(), then the factors times relative_scale(built, ...).
Interval resolve_interval(const IntervalArgs& interval, const BuildResult& built);
Interval resolve_interval(const IntervalArgs& interval, const Mesh& mesh, double bbox_diagonal);

}  // namespace evenmesh::cli
