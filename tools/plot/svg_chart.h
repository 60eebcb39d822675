#pragma once
// Small SVG charts for the figures of the `evenmesh figures` command: line charts with several series
// (optional filled bands, markers, log y axis, reference lines, legend) and histograms, each returned as a
// complete, self-contained SVG document (no external fonts, styles or scripts). Re-entrant, no global state.
// Design: docs/figures.md, "How the figures are drawn".

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace evenmesh::plot {

/// How one axis is drawn.
struct Axis {
  std::string label;
  bool log = false;           ///< logarithmic scale (base 10, ticks at decades); only for the y axis of charts
  std::optional<double> min;  ///< data range override (else: from the data, with nice rounding)
  std::optional<double> max;
};

enum class Marker { kNone, kCircle, kSquare, kDiamond };

/// One series of a line chart: y[i] at x[i] (same lengths). Optionally a band [band_low[i], band_high[i]]
/// filled behind the line (for example mean ± std), drawn in the series colour with opacity band_opacity.
struct Series {
  std::string name;  ///< legend entry (no entry when empty)
  std::vector<double> x, y;
  std::string color = "#1f77b4";  ///< any SVG colour
  double line_width = 1.8;        ///< 0: no line
  std::string dash;               ///< SVG stroke-dasharray, e.g. "6 3"; empty: solid
  Marker marker = Marker::kNone;
  double marker_size = 3.0;                 ///< radius-like size in px
  std::vector<double> band_low, band_high;  ///< empty, or one value per point each
  double band_opacity = 0.22;
};

/// A reference line across the plot: vertical at x = value, or horizontal at y = value.
struct ReferenceLine {
  double value = 0;
  bool vertical = false;
  std::string label;   ///< drawn next to the line (empty: none)
  int label_side = 0;  ///< vertical lines: -1 left of the line, +1 right, 0 the side with more room;
                       ///< a label that would leave the plot goes to the other side
  std::string color = "#d62728";
  std::string dash = "5 4";
  double width = 1.4;
};

/// A single point highlighted with a marker and a short text (for example the post-processing result).
struct Annotation {
  double x = 0, y = 0;
  std::string text;
  std::string color = "#000000";
};

/// Where the legend goes; kAuto picks the corner of the plot area that covers the least of the data, the bands
/// and the reference lines and their labels (preferring upper right, upper left, lower right, lower left on ties).
enum class LegendPosition { kUpperRight, kLowerRight, kLowerLeft, kUpperLeft, kAuto };

struct LineChart {
  std::string title;
  Axis x, y;
  std::vector<Series> series;
  std::vector<ReferenceLine> lines;
  std::vector<Annotation> annotations;
  double width = 640, height = 420;  ///< px, the whole document
  bool legend = true;                ///< legend box in a corner of the plot area
  LegendPosition legend_position = LegendPosition::kUpperRight;
};

/// The counts of a histogram: bins equal-width bins over [low, high]; values outside are counted in
/// below / above (and not in a bin); the last bin includes `high`. Non-finite values are ignored.
struct HistogramCounts {
  double low = 0, high = 1;
  std::vector<std::size_t> counts;
  std::size_t below = 0, above = 0;
  [[nodiscard]] double bin_width() const { return counts.empty() ? 0 : (high - low) / double(counts.size()); }
};

/// Counts values into bins equal-width bins over [low, high] (bins >= 1, low < high; else InputError).
HistogramCounts histogram_counts(std::span<const double> values, int bins, double low, double high);

struct HistogramChart {
  std::string title;
  Axis x, y;                   ///< y.log is honoured (empty bins then have no bar)
  std::vector<double> values;  ///< the data
  int bins = 60;
  std::optional<double> low, high;  ///< binning range (else: the data's min and max, widened to include the
                                    ///< reference lines with a margin of 5 % of the range)
  std::string color = "#4c72b0";
  std::string outside_color = "#d62728";          ///< bars whose bin lies entirely outside [inside_low, inside_high]
  std::optional<double> inside_low, inside_high;  ///< the interval; bars of bins fully outside it use outside_color
  std::vector<ReferenceLine> lines;
  double width = 640, height = 420;
};

/// The SVG document of a line chart. The same chart gives the same bytes (numbers are printed with a fixed
/// precision). Non-finite data values are skipped. On a log axis, values <= 0 cannot be placed: a line is
/// broken there and the point is drawn as an open downward triangle on the bottom edge of the plot (meaning
/// "0 / below the axis"), and the chart says so in a footnote. Throws InputError when a series has x and y
/// of different lengths or a band of the wrong length.
std::string line_chart_svg(const LineChart& chart);

/// The SVG document of a histogram (bars, axes, reference lines; a note with the counts below / above the
/// binning range when non-zero). Byte for byte the same for the same chart, as line_chart_svg().
std::string histogram_svg(const HistogramChart& chart);

/// Places complete SVG documents (as returned above) side by side in one document, in `columns` columns
/// (row-major), each cell as large as the largest panel. An optional title goes on top.
std::string compose_svg(std::span<const std::string> panels, int columns, const std::string& title = "");

/// Escapes &, <, >, " and ' for SVG text and attributes.
std::string xml_escape(const std::string& text);

/// Tick values for a linear axis over [lo, hi]: "nice" steps (1, 2, 2.5 or 5 times a power of ten), about
/// `target` of them, all within [lo, hi] (up to rounding).
std::vector<double> linear_ticks(double lo, double hi, int target = 6);

/// Major tick values for a log axis over [lo, hi] (lo > 0): the powers of ten within the range.
std::vector<double> log_ticks(double lo, double hi);

}  // namespace evenmesh::plot
