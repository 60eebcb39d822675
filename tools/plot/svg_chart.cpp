#include "tools/plot/svg_chart.h"

#include "engine/core/error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <tuple>

namespace evenmesh::plot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kFont = "font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\"";

/// A coordinate in px with two decimals (fixed, so the output is byte-stable).
std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

/// A tick label: fixed-point with the fewest decimals that represent the tick step exactly (so 2.5-steps get
/// one decimal more than 5-steps); scientific notation for very large or small magnitudes.
std::string tick_label(double v, double step) {
  if (step > 0 && std::abs(v) < 1e-9 * step) v = 0;
  const double mag = std::max(std::abs(v), step);
  char buf[48];
  if (mag != 0 && (mag >= 1e7 || mag < 1e-4)) {
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
  }
  int decimals = 0;
  if (step > 0) {
    for (; decimals < 10; ++decimals) {
      const double s = step * std::pow(10.0, decimals);
      if (std::abs(s - std::round(s)) < 1e-6 * s) break;
    }
  }
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string log_tick_label(double v) {
  const int e = int(std::lround(std::log10(v)));
  if (e >= 0 && e <= 6) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  if (e < 0 && e >= -3) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", -e, v);
    return buf;
  }
  return "1e" + std::to_string(e);
}

bool finite(double v) { return std::isfinite(v); }

/// Maps data values to px along one axis.
struct Scale {
  double lo = 0, hi = 1;  // data range
  double p0 = 0, p1 = 1;  // px of lo and hi
  bool log = false;
  [[nodiscard]] bool placeable(double v) const { return finite(v) && (!log || v > 0); }
  [[nodiscard]] double operator()(double v) const {
    const double a = log ? std::log10(lo) : lo, b = log ? std::log10(hi) : hi;
    const double t = ((log ? std::log10(v) : v) - a) / (b - a);
    return p0 + t * (p1 - p0);
  }
};

/// A linear data range [lo, hi] padded by `pad` of its extent; a degenerate range is widened.
void pad_range(double& lo, double& hi, double pad) {
  if (!(lo < hi)) {
    const double c = finite(lo) ? lo : 0;
    const double w = std::abs(c) > 0 ? 0.1 * std::abs(c) : 1.0;
    lo = c - w;
    hi = c + w;
    return;
  }
  const double d = hi - lo;
  lo -= pad * d;
  hi += pad * d;
}

void log_range(double lo_pos, double hi, double& out_lo, double& out_hi) {
  if (!(lo_pos > 0) || !finite(lo_pos)) {
    out_lo = 1;
    out_hi = 10;
    return;
  }
  out_lo = std::pow(10.0, std::floor(std::log10(lo_pos) + 1e-9));
  out_hi = std::pow(10.0, std::ceil(std::log10(std::max(hi, lo_pos)) - 1e-9));
  if (out_hi <= out_lo) out_hi = out_lo * 10;
}

struct Frame {
  double width, height;
  double left = 78, right = 22, top = 44, bottom = 58;
  [[nodiscard]] double x0() const { return left; }
  [[nodiscard]] double x1() const { return width - right; }
  [[nodiscard]] double y0() const { return height - bottom; }  // bottom of the plot area (px grows downwards)
  [[nodiscard]] double y1() const { return top; }
};

void open_document(std::ostringstream& os, double width, double height) {
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << px(width) << "\" height=\""
     << px(height) << "\" viewBox=\"0 0 " << px(width) << ' ' << px(height) << "\">\n"
     << "<rect x=\"0\" y=\"0\" width=\"" << px(width) << "\" height=\"" << px(height) << "\" fill=\"#ffffff\"/>\n";
}

void text(std::ostringstream& os, double x, double y, const std::string& s, const char* anchor = "middle",
          double size = 12, const std::string& extra = "") {
  os << "<text x=\"" << px(x) << "\" y=\"" << px(y) << "\" " << kFont << " font-size=\"" << px(size)
     << "\" text-anchor=\"" << anchor << "\"" << (extra.empty() ? "" : " ") << extra << '>' << xml_escape(s)
     << "</text>\n";
}

void line(std::ostringstream& os, double xa, double ya, double xb, double yb, const std::string& color, double width,
          const std::string& dash = "", const std::string& cls = "") {
  os << "<line";
  if (!cls.empty()) os << " class=\"" << cls << "\"";
  os << " x1=\"" << px(xa) << "\" y1=\"" << px(ya) << "\" x2=\"" << px(xb) << "\" y2=\"" << px(yb) << "\" stroke=\""
     << color << "\" stroke-width=\"" << px(width) << "\"";
  if (!dash.empty()) os << " stroke-dasharray=\"" << dash << "\"";
  os << "/>\n";
}

void marker(std::ostringstream& os, Marker m, double x, double y, double r, const std::string& color) {
  switch (m) {
    case Marker::kNone:
      return;
    case Marker::kCircle:
      os << "<circle class=\"marker\" cx=\"" << px(x) << "\" cy=\"" << px(y) << "\" r=\"" << px(r) << "\" fill=\""
         << color << "\"/>\n";
      return;
    case Marker::kSquare:
      os << "<rect class=\"marker\" x=\"" << px(x - r) << "\" y=\"" << px(y - r) << "\" width=\"" << px(2 * r)
         << "\" height=\"" << px(2 * r) << "\" fill=\"" << color << "\"/>\n";
      return;
    case Marker::kDiamond:
      os << "<polygon class=\"marker\" points=\"" << px(x) << ',' << px(y - 1.3 * r) << ' ' << px(x + 1.3 * r) << ','
         << px(y) << ' ' << px(x) << ',' << px(y + 1.3 * r) << ' ' << px(x - 1.3 * r) << ',' << px(y) << "\" fill=\""
         << color << "\"/>\n";
      return;
  }
}

/// An open triangle pointing down with its tip on (x, y): a value that the log axis cannot show.
void zero_marker(std::ostringstream& os, double x, double y, const std::string& color) {
  os << "<polygon class=\"zero-marker\" points=\"" << px(x - 4.5) << ',' << px(y - 8) << ' ' << px(x + 4.5) << ','
     << px(y - 8) << ' ' << px(x) << ',' << px(y) << "\" fill=\"#ffffff\" stroke=\"" << color
     << "\" stroke-width=\"1.4\"/>\n";
}

/// Axes, grid, ticks and labels of the frame.
void draw_axes(std::ostringstream& os, const Frame& f, const Scale& sx, const Scale& sy, const Axis& ax,
               const Axis& ay) {
  // Grid and ticks, y.
  if (sy.log) {
    for (const double t : log_ticks(sy.lo, sy.hi)) {
      const double y = sy(t);
      line(os, f.x0(), y, f.x1(), y, "#e3e3e3", 1, "", "grid");
      line(os, f.x0() - 5, y, f.x0(), y, "#333333", 1, "", "ytick");
      text(os, f.x0() - 8, y + 4, log_tick_label(t), "end", 11, "class=\"ytick-label\"");
      for (int m = 2; m <= 9; ++m) {  // minor ticks
        const double v = t * m;
        if (v >= sy.hi * (1 + 1e-9)) break;
        line(os, f.x0() - 3, sy(v), f.x0(), sy(v), "#555555", 0.8, "", "yminor");
      }
    }
  } else {
    const std::vector<double> ticks = linear_ticks(sy.lo, sy.hi);
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 0;
    for (const double t : ticks) {
      const double y = sy(t);
      line(os, f.x0(), y, f.x1(), y, "#e3e3e3", 1, "", "grid");
      line(os, f.x0() - 5, y, f.x0(), y, "#333333", 1, "", "ytick");
      text(os, f.x0() - 8, y + 4, tick_label(t, step), "end", 11, "class=\"ytick-label\"");
    }
  }
  const std::vector<double> xt = linear_ticks(sx.lo, sx.hi);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 0;
  for (const double t : xt) {
    const double x = sx(t);
    line(os, x, f.y0(), x, f.y1(), "#eeeeee", 1, "", "grid");
    line(os, x, f.y0(), x, f.y0() + 5, "#333333", 1, "", "xtick");
    text(os, x, f.y0() + 19, tick_label(t, xstep), "middle", 11, "class=\"xtick-label\"");
  }
  os << "<rect x=\"" << px(f.x0()) << "\" y=\"" << px(f.y1()) << "\" width=\"" << px(f.x1() - f.x0()) << "\" height=\""
     << px(f.y0() - f.y1()) << "\" fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"/>\n";
  if (!ax.label.empty()) text(os, 0.5 * (f.x0() + f.x1()), f.height - 14, ax.label, "middle", 13);
  if (!ay.label.empty()) {
    const double cx = 18, cy = 0.5 * (f.y0() + f.y1());
    text(os, cx, cy, ay.label, "middle", 13, "transform=\"rotate(-90 " + px(cx) + ' ' + px(cy) + ")\"");
  }
}

void clip_open(std::ostringstream& os, const Frame& f) {
  os << "<clipPath id=\"plot-area\"><rect x=\"" << px(f.x0()) << "\" y=\"" << px(f.y1()) << "\" width=\""
     << px(f.x1() - f.x0()) << "\" height=\"" << px(f.y0() - f.y1()) << "\"/></clipPath>\n"
     << "<g clip-path=\"url(#plot-area)\">\n";
}

void reference_lines(std::ostringstream& os, const Frame& f, const Scale& sx, const Scale& sy,
                     const std::vector<ReferenceLine>& lines) {
  std::vector<std::tuple<double, double, int>> placed;  // vertical lines' label extents (px) and rows
  for (const ReferenceLine& r : lines) {
    if (r.vertical) {
      if (!sx.placeable(r.value)) continue;
      const double x = sx(r.value);
      line(os, x, f.y0(), x, f.y1(), r.color, r.width, r.dash, "refline");
      // Labels go on the requested side, or the side with more room, and never out of the plot.
      const double len = 6.6 * double(r.label.size()) + 4;
      bool left = r.label_side < 0 || (r.label_side == 0 && x > 0.5 * (f.x0() + f.x1()));
      if (left && x - len < f.x0())
        left = false;
      else if (!left && x + len > f.x1())
        left = true;
      // A label that would overlap an earlier one goes one row lower.
      const double a = left ? x - len : x, b = left ? x : x + len;
      int row = 0;
      for (bool moved = true; moved;) {
        moved = false;
        for (const auto& [pa, pb, prow] : placed)
          if (prow == row && a < pb && pa < b) {
            ++row;
            moved = true;
          }
      }
      placed.push_back({a, b, row});
      if (!r.label.empty())
        text(os, left ? x - 4 : x + 4, f.y1() + 14 + 14 * row, r.label, left ? "end" : "start", 11,
             "fill=\"" + r.color + "\" class=\"refline-label\"");
    } else {
      if (!sy.placeable(r.value)) continue;
      const double y = sy(r.value);
      line(os, f.x0(), y, f.x1(), y, r.color, r.width, r.dash, "refline");
      if (!r.label.empty())
        text(os, f.x1() - 4, y - 4, r.label, "end", 11, "fill=\"" + r.color + "\" class=\"refline-label\"");
    }
  }
}

}  // namespace

std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::vector<double> linear_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(lo < hi) || !finite(lo) || !finite(hi) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * p;
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= raw * 0.999) {
      step = m * p;
      break;
    }
  const double eps = 1e-9 * step;
  for (double k = std::ceil((lo - eps) / step); k * step <= hi + eps; k += 1) ticks.push_back(k * step);
  return ticks;
}

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> ticks;
  if (!(lo > 0) || !(lo <= hi) || !finite(hi)) return ticks;
  for (int e = int(std::ceil(std::log10(lo) - 1e-9)); e <= int(std::floor(std::log10(hi) + 1e-9)); ++e)
    ticks.push_back(std::pow(10.0, e));
  return ticks;
}

HistogramCounts histogram_counts(std::span<const double> values, int bins, double low, double high) {
  if (bins < 1) throw InputError("histogram: the number of bins must be >= 1");
  if (!(low < high) || !finite(low) || !finite(high)) throw InputError("histogram: the range must satisfy low < high");
  HistogramCounts h;
  h.low = low;
  h.high = high;
  h.counts.assign(std::size_t(bins), 0);
  const double w = (high - low) / bins;
  for (const double v : values) {
    if (!finite(v)) continue;
    if (v < low) {
      ++h.below;
    } else if (v > high) {
      ++h.above;
    } else {
      const auto b = std::min<std::size_t>(std::size_t(bins) - 1, std::size_t(std::floor((v - low) / w)));
      ++h.counts[b];
    }
  }
  return h;
}

std::string line_chart_svg(const LineChart& chart) {
  for (const Series& s : chart.series) {
    if (s.x.size() != s.y.size()) throw InputError("chart series '" + s.name + "': x and y differ in length");
    if (s.band_low.size() != s.band_high.size() || (!s.band_low.empty() && s.band_low.size() != s.y.size()))
      throw InputError("chart series '" + s.name + "': the band needs one low and one high value per point");
  }
  Frame f{chart.width, chart.height};
  if (chart.title.empty()) f.top = 20;

  // Data ranges.
  double xlo = kInf, xhi = -kInf, ylo = kInf, yhi = -kInf, ypos = kInf;
  auto take_y = [&](double v) {
    if (!finite(v)) return;
    ylo = std::min(ylo, v);
    yhi = std::max(yhi, v);
    if (v > 0) ypos = std::min(ypos, v);
  };
  for (const Series& s : chart.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!finite(s.x[i])) continue;
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      take_y(s.y[i]);
      if (!s.band_low.empty()) {
        take_y(s.band_low[i]);
        take_y(s.band_high[i]);
      }
    }
  }
  for (const ReferenceLine& r : chart.lines) {
    if (r.vertical) {
      if (finite(r.value)) xlo = std::min(xlo, r.value), xhi = std::max(xhi, r.value);
    } else {
      take_y(r.value);
    }
  }
  for (const Annotation& a : chart.annotations) {
    if (finite(a.x)) xlo = std::min(xlo, a.x), xhi = std::max(xhi, a.x);
    take_y(a.y);
  }
  if (!(xlo <= xhi)) xlo = 0, xhi = 1;
  if (!(ylo <= yhi)) ylo = 0, yhi = 1;

  Scale sx{xlo, xhi, f.x0(), f.x1(), false};
  if (xlo == xhi)
    pad_range(sx.lo, sx.hi, 0);
  else
    pad_range(sx.lo, sx.hi, 0.02);
  if (chart.x.min) sx.lo = *chart.x.min;
  if (chart.x.max) sx.hi = *chart.x.max;
  Scale sy{ylo, yhi, f.y0(), f.y1(), chart.y.log};
  bool has_unplaceable = false;
  if (chart.y.log) {
    log_range(ypos, yhi, sy.lo, sy.hi);
    has_unplaceable = ylo <= 0;
  } else {
    pad_range(sy.lo, sy.hi, 0.06);
  }
  if (chart.y.min && (!chart.y.log || *chart.y.min > 0)) sy.lo = *chart.y.min;
  if (chart.y.max) sy.hi = *chart.y.max;
  if (!(sx.lo < sx.hi)) pad_range(sx.lo, sx.hi, 0);
  if (!(sy.lo < sy.hi)) {
    if (sy.log)
      sy.hi = sy.lo * 10;
    else
      pad_range(sy.lo, sy.hi, 0);
  }

  std::ostringstream os;
  open_document(os, f.width, f.height);
  if (!chart.title.empty()) text(os, 0.5 * (f.x0() + f.x1()), 26, chart.title, "middle", 15, "font-weight=\"bold\"");
  draw_axes(os, f, sx, sy, chart.x, chart.y);
  clip_open(os, f);
  // Bands first (behind every line), then lines, then markers.
  for (const Series& s : chart.series) {
    if (s.band_low.empty()) continue;
    std::vector<std::size_t> run;
    auto flush = [&] {
      if (run.size() >= 2) {
        os << "<polygon class=\"band\" points=\"";
        for (const std::size_t i : run) os << px(sx(s.x[i])) << ',' << px(sy(s.band_high[i])) << ' ';
        for (auto it = run.rbegin(); it != run.rend(); ++it)
          os << px(sx(s.x[*it])) << ',' << px(sy(s.band_low[*it])) << ' ';
        os << "\" fill=\"" << s.color << "\" fill-opacity=\"" << px(s.band_opacity) << "\" stroke=\"none\"/>\n";
      }
      run.clear();
    };
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (sx.placeable(s.x[i]) && sy.placeable(s.band_low[i]) && sy.placeable(s.band_high[i]))
        run.push_back(i);
      else
        flush();
    }
    flush();
  }
  for (const Series& s : chart.series) {
    if (s.line_width <= 0) continue;
    std::vector<std::size_t> run;
    auto flush = [&] {
      if (run.size() >= 2) {
        os << "<polyline class=\"series\" data-name=\"" << xml_escape(s.name) << "\" points=\"";
        for (const std::size_t i : run) os << px(sx(s.x[i])) << ',' << px(sy(s.y[i])) << ' ';
        os << "\" fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"" << px(s.line_width)
           << "\" stroke-linejoin=\"round\"";
        if (!s.dash.empty()) os << " stroke-dasharray=\"" << s.dash << "\"";
        os << "/>\n";
      }
      run.clear();
    };
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (sx.placeable(s.x[i]) && sy.placeable(s.y[i]))
        run.push_back(i);
      else
        flush();
    }
    flush();
  }
  reference_lines(os, f, sx, sy, chart.lines);
  os << "</g>\n";
  for (const Series& s : chart.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!sx.placeable(s.x[i]) || !finite(s.y[i])) continue;
      if (sy.log && s.y[i] <= 0) {
        zero_marker(os, sx(s.x[i]), f.y0(), s.color);
        continue;
      }
      if (s.marker != Marker::kNone) marker(os, s.marker, sx(s.x[i]), sy(s.y[i]), s.marker_size, s.color);
    }
  }
  for (const Annotation& a : chart.annotations) {
    if (!sx.placeable(a.x) || !finite(a.y)) continue;
    const double x = sx(a.x), y = sy.placeable(a.y) ? sy(a.y) : f.y0();
    os << "<circle class=\"annotation\" cx=\"" << px(x) << "\" cy=\"" << px(y) << "\" r=\"5\" fill=\"none\" stroke=\""
       << a.color << "\" stroke-width=\"1.5\"/>\n";
    if (!a.text.empty()) text(os, x - 8, y - 8, a.text, "end", 11, "fill=\"" + a.color + "\"");
  }
  if (has_unplaceable)
    text(os, f.x1(), f.height - 14, "\u25BD on the axis: 0", "end", 10, "fill=\"#555555\" class=\"footnote\"");

  // Legend.
  std::vector<const Series*> entries;
  for (const Series& s : chart.series)
    if (!s.name.empty()) entries.push_back(&s);
  if (chart.legend && !entries.empty()) {
    std::size_t longest = 0;
    for (const Series* s : entries) longest = std::max(longest, s->name.size());
    const double w = 44 + 6.6 * double(longest), h = 8 + 18 * double(entries.size());
    LegendPosition where = chart.legend_position;
    if (where == LegendPosition::kAuto) {
      // What the legend would hide, sampled every few pixels: lines, band areas, reference lines, labels.
      std::vector<std::array<double, 2>> ink;
      const auto segment = [&](double xa, double ya, double xb, double yb) {
        const int n = 1 + int(std::hypot(xb - xa, yb - ya) / 4);
        for (int k = 0; k <= n; ++k) ink.push_back({xa + (xb - xa) * k / n, ya + (yb - ya) * k / n});
      };
      for (const Series& s : chart.series)
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          if (!sx.placeable(s.x[i]) || !sy.placeable(s.y[i])) continue;
          if (i + 1 < s.x.size() && sx.placeable(s.x[i + 1]) && sy.placeable(s.y[i + 1]))
            segment(sx(s.x[i]), sy(s.y[i]), sx(s.x[i + 1]), sy(s.y[i + 1]));
          else
            ink.push_back({sx(s.x[i]), sy(s.y[i])});
          if (!s.band_low.empty() && sy.placeable(s.band_low[i]) && sy.placeable(s.band_high[i]))
            segment(sx(s.x[i]), sy(s.band_low[i]), sx(s.x[i]), sy(s.band_high[i]));
        }
      for (const ReferenceLine& r : chart.lines) {
        if (r.vertical) {
          if (!sx.placeable(r.value)) continue;
          const double x = sx(r.value);
          const bool right_half = x > 0.5 * (f.x0() + f.x1());
          const double len = 6.6 * double(r.label.size());
          segment(x, f.y0(), x, f.y1());
          if (!r.label.empty())
            segment(right_half ? x - 4 - len : x + 4, f.y1() + 10, right_half ? x - 4 : x + 4 + len, f.y1() + 10);
          continue;
        }
        if (!sy.placeable(r.value)) continue;
        const double y = sy(r.value);
        segment(f.x0(), y, f.x1(), y);
        if (!r.label.empty()) segment(f.x1() - 4 - 6.6 * double(r.label.size()), y - 8, f.x1() - 4, y - 8);
      }
      double best = std::numeric_limits<double>::infinity();
      for (const LegendPosition c : {LegendPosition::kUpperRight, LegendPosition::kUpperLeft,
                                     LegendPosition::kLowerRight, LegendPosition::kLowerLeft}) {
        const bool left = c == LegendPosition::kLowerLeft || c == LegendPosition::kUpperLeft;
        const bool low = c == LegendPosition::kLowerRight || c == LegendPosition::kLowerLeft;
        const double x = left ? f.x0() + 8 : f.x1() - 8 - w, y = low ? f.y0() - 8 - h : f.y1() + 8;
        double hidden = 0;
        for (const auto& p : ink) hidden += p[0] >= x - 3 && p[0] <= x + w + 3 && p[1] >= y - 3 && p[1] <= y + h + 3;
        if (hidden < best) best = hidden, where = c;
      }
    }
    const bool lower = where == LegendPosition::kLowerRight || where == LegendPosition::kLowerLeft;
    const bool left_side = where == LegendPosition::kLowerLeft || where == LegendPosition::kUpperLeft;
    const double lx = left_side ? f.x0() + 8 : f.x1() - 8 - w;
    const double ly = lower ? f.y0() - 8 - h : f.y1() + 8;
    os << "<g class=\"legend\">\n<rect x=\"" << px(lx) << "\" y=\"" << px(ly) << "\" width=\"" << px(w)
       << "\" height=\"" << px(h)
       << "\" fill=\"#ffffff\" fill-opacity=\"0.9\" stroke=\"#999999\" stroke-width=\"0.8\"/>\n";
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const Series& s = *entries[i];
      const double y = ly + 13 + 18 * double(i);
      if (!s.band_low.empty())
        os << "<rect x=\"" << px(lx + 6) << "\" y=\"" << px(y - 6) << "\" width=\"26\" height=\"12\" fill=\"" << s.color
           << "\" fill-opacity=\"" << px(s.band_opacity) << "\"/>\n";
      if (s.line_width > 0) line(os, lx + 6, y, lx + 32, y, s.color, s.line_width, s.dash);
      marker(os, s.marker, lx + 19, y, s.marker_size, s.color);
      text(os, lx + 38, y + 4, s.name, "start", 11, "class=\"legend-label\"");
    }
    os << "</g>\n";
  }
  os << "</svg>\n";
  return os.str();
}

std::string histogram_svg(const HistogramChart& chart) {
  double lo = kInf, hi = -kInf;
  for (const double v : chart.values)
    if (finite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(lo <= hi)) lo = 0, hi = 1;
  for (const ReferenceLine& r : chart.lines)
    if (r.vertical && finite(r.value)) lo = std::min(lo, r.value), hi = std::max(hi, r.value);
  pad_range(lo, hi, 0.05);
  if (chart.low) lo = *chart.low;
  if (chart.high) hi = *chart.high;
  const HistogramCounts h = histogram_counts(chart.values, chart.bins, lo, hi);

  Frame f{chart.width, chart.height};
  if (chart.title.empty()) f.top = 20;
  Scale sx{lo, hi, f.x0(), f.x1(), false};
  std::size_t cmax = 0;
  for (const std::size_t c : h.counts) cmax = std::max(cmax, c);
  Scale sy{0, std::max(1.0, double(cmax)) * 1.06, f.y0(), f.y1(), chart.y.log};
  if (chart.y.log) log_range(1, std::max(1.0, double(cmax)), sy.lo, sy.hi);
  if (chart.y.max) sy.hi = *chart.y.max;

  std::ostringstream os;
  open_document(os, f.width, f.height);
  if (!chart.title.empty()) text(os, 0.5 * (f.x0() + f.x1()), 26, chart.title, "middle", 15, "font-weight=\"bold\"");
  draw_axes(os, f, sx, sy, chart.x, chart.y);
  clip_open(os, f);
  const double w = h.bin_width();
  for (std::size_t b = 0; b < h.counts.size(); ++b) {
    const double c = double(h.counts[b]);
    if (h.counts[b] == 0) continue;
    const double a = h.low + w * double(b), z = a + w;
    const bool outside = (chart.inside_low && z <= *chart.inside_low) || (chart.inside_high && a >= *chart.inside_high);
    const double base = sy.log ? f.y0() : sy(0.0);
    const double top = sy(c);
    os << "<rect class=\"bar\" x=\"" << px(sx(a)) << "\" y=\"" << px(top) << "\" width=\""
       << px(std::max(0.5, sx(z) - sx(a) - 0.6)) << "\" height=\"" << px(std::max(0.0, base - top)) << "\" fill=\""
       << (outside ? chart.outside_color : chart.color) << "\" data-count=\"" << h.counts[b] << "\"/>\n";
  }
  reference_lines(os, f, sx, sy, chart.lines);
  os << "</g>\n";
  if (h.below + h.above > 0)
    text(os, f.x1(), f.height - 14, std::to_string(h.below) + " below, " + std::to_string(h.above) + " above the range",
         "end", 10, "fill=\"#555555\" class=\"footnote\"");
  os << "</svg>\n";
  return os.str();
}

std::string compose_svg(std::span<const std::string> panels, int columns, const std::string& title) {
  if (columns < 1) columns = 1;
  // Each panel's size from its root element; panels are nested <svg> elements with their own viewBox.
  auto attr = [](const std::string& doc, const std::string& name) {
    const std::size_t root = doc.find("<svg");
    const std::size_t p = doc.find(name + "=\"", root);
    if (root == std::string::npos || p == std::string::npos) return 0.0;
    return std::atof(doc.c_str() + p + name.size() + 2);
  };
  double cw = 0, ch = 0;
  for (const std::string& p : panels) cw = std::max(cw, attr(p, "width")), ch = std::max(ch, attr(p, "height"));
  const std::size_t n = panels.size();
  const std::size_t cols = std::min<std::size_t>(std::size_t(columns), std::max<std::size_t>(1, n));
  const std::size_t rows = (n + cols - 1) / cols;
  const double top = title.empty() ? 0 : 34;
  const double width = cw * double(cols), height = top + ch * double(rows);
  std::ostringstream os;
  open_document(os, width, height);
  if (!title.empty()) text(os, 0.5 * width, 23, title, "middle", 16, "font-weight=\"bold\"");
  for (std::size_t i = 0; i < n; ++i) {
    std::string body = panels[i];
    const std::size_t decl = body.find("<?xml");
    if (decl != std::string::npos) body.erase(decl, body.find("?>", decl) + 2 - decl);
    // Keep element ids unique in the combined document.
    const std::string id = "plot-area-" + std::to_string(i);
    for (std::size_t p = 0; (p = body.find("plot-area", p)) != std::string::npos; p += id.size())
      body.replace(p, 9, id);
    const std::size_t root = body.find("<svg");
    const double x = cw * double(i % cols), y = top + ch * double(i / cols);
    body.insert(root + 4, " x=\"" + px(x) + "\" y=\"" + px(y) + "\"");
    os << body;
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace evenmesh::plot
