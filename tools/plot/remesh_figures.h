#pragma once
// The chart figures of the paper, built from what `evenmesh remesh` writes: the progression of the edge
// lengths over the iterations (paper Figs. 1 and 2, left: mean ± std with the interval; right: short and long
// edge counts on a log axis) from the CSV log, and the edge-length histogram of a mesh (paper Fig. 3).
//
// Thread safety: re-entrant, no global state.

#include "engine/mesh/soup.h"

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace evenmesh::plot {

/// A numeric CSV table: a header row of column names, then rows of numbers.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  /// The index of a column, or nullopt.
  [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const;
  /// The values of a column; throws InputError naming `what` (the file) when the column is missing.
  [[nodiscard]] std::vector<double> column(std::string_view name, std::string_view what) const;
};

/// Parses a CSV whose first line names the columns and whose other lines hold one number per column (blank
/// lines are skipped). Throws InputError naming `what` and the line for a missing header, a row with the
/// wrong number of fields, or a field that is not a number.
CsvTable parse_csv(std::string_view text, std::string_view what);

/// The result after post-processing (from the remesh report), drawn as one more point after the last
/// iteration, as in the paper ("the hundredth iteration corresponds to the post processing step").
struct FinalPoint {
  double mean = 0, std_dev = 0;
  std::size_t short_edges = 0, long_edges = 0;
};

struct ProgressionInput {
  CsvTable log;                      ///< `evenmesh remesh --log` (columns iteration, mean, std, short, long; eimin
                                     ///< and eimax are drawn too when present)
  std::string what = "log";          ///< the log's name for error messages
  std::optional<double> emin, emax;  ///< the interval, drawn as horizontal lines
  std::optional<FinalPoint> final_point;
  std::string title;                  ///< prefix of the chart titles (for example the model's name)
  bool intermediate_interval = true;  ///< also draw the stellar operations' interval [eimin, eimax]
};

/// Fig. 1/2 left: mean edge length per iteration with a ±1 std band, and emin / emax lines.
std::string progression_length_svg(const ProgressionInput& in);
/// Fig. 1/2 right: short and long edge counts per iteration, log y axis (zeros drawn on the axis).
std::string progression_counts_svg(const ProgressionInput& in);
/// Both charts side by side, as in the paper.
std::string progression_svg(const ProgressionInput& in);

/// The distinct undirected edges' lengths of a triangle soup (each pair of vertices joined by a triangle side
/// counts once), in ascending order of (smaller index, larger index).
std::vector<double> soup_edge_lengths(const TriangleSoup& soup);

struct EdgeHistogramInput {
  std::vector<double> lengths;
  double emin = 0, emax = 0;  ///< the interval, marked; bars of bins entirely outside it are drawn in red
  int bins = 60;
  std::string title;
};

/// Fig. 3: the histogram of edge lengths with emin and emax marked. The binning range covers the data and the
/// interval with a 5 % margin. Throws InputError when bins < 1 or emin >= emax.
std::string edge_histogram_svg(const EdgeHistogramInput& in);

}  // namespace evenmesh::plot
