#include "tools/plot/remesh_figures.h"

#include "engine/core/error.h"
#include "tools/plot/svg_chart.h"

#include <fast_float/fast_float.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace evenmesh::plot {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',') {
      out.push_back(trim(line.substr(start, i - start)));
      start = i + 1;
    }
  return out;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// True when two interval ends are the same value up to rounding (then the intermediate interval adds nothing).
bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

}  // namespace

std::optional<std::size_t> CsvTable::find(std::string_view name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  return std::nullopt;
}

std::vector<double> CsvTable::column(std::string_view name, std::string_view what) const {
  const std::optional<std::size_t> c = find(name);
  if (!c) throw InputError(std::string(what) + ": no column '" + std::string(name) + "'");
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(r[*c]);
  return v;
}

CsvTable parse_csv(std::string_view text, std::string_view what) {
  CsvTable t;
  std::size_t line_no = 0, pos = 0;
  bool header = true;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string_view> fields = split_fields(line);
    if (header) {
      for (const std::string_view f : fields) {
        if (f.empty()) throw InputError(std::string(what) + ":" + std::to_string(line_no) + ": empty column name");
        t.columns.emplace_back(f);
      }
      header = false;
      continue;
    }
    if (fields.size() != t.columns.size())
      throw InputError(std::string(what) + ":" + std::to_string(line_no) + ": " + std::to_string(fields.size()) +
                       " fields, the header has " + std::to_string(t.columns.size()));
    std::vector<double> row(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string_view f = fields[i];
      const auto r = fast_float::from_chars(f.data(), f.data() + f.size(), row[i]);
      if (f.empty() || r.ec != std::errc() || r.ptr != f.data() + f.size())
        throw InputError(std::string(what) + ":" + std::to_string(line_no) + ": '" + std::string(f) + "' (column " +
                         t.columns[i] + ") is not a number");
    }
    t.rows.push_back(std::move(row));
  }
  if (header) throw InputError(std::string(what) + ": empty file (no header line)");
  return t;
}

std::string progression_length_svg(const ProgressionInput& in) {
  const std::vector<double> it = in.log.column("iteration", in.what);
  const std::vector<double> mean = in.log.column("mean", in.what);
  const std::vector<double> sd = in.log.column("std", in.what);
  if (it.empty()) throw InputError(in.what + ": no iteration rows");
  LineChart chart;
  chart.title =
      in.title.empty() ? "Mean edge length m and m \u00b1 s" : in.title + ": mean edge length m and m \u00b1 s";
  chart.x.label = "iteration";
  chart.y.label = "edge length";
  Series s;
  s.name = "m (band: m \u00b1 s)";
  s.color = "#1f77b4";
  s.x = it;
  s.y = mean;
  for (std::size_t i = 0; i < it.size(); ++i) {
    s.band_low.push_back(mean[i] - sd[i]);
    s.band_high.push_back(mean[i] + sd[i]);
  }
  chart.series.push_back(s);
  const double last = it.back();
  if (in.final_point) {
    Series f;
    f.name = "after post-processing";
    f.color = "#2ca02c";
    f.line_width = 0;
    f.marker = Marker::kDiamond;
    f.marker_size = 4.5;
    f.x = {last + 1};
    f.y = {in.final_point->mean};
    f.band_low = {in.final_point->mean - in.final_point->std_dev};
    f.band_high = {in.final_point->mean + in.final_point->std_dev};
    chart.series.push_back(f);
    // The band of a single point is invisible: show its ± s as a short vertical bar instead.
    Series bar;
    bar.color = "#2ca02c";
    bar.line_width = 2.2;
    bar.x = {last + 1, last + 1};
    bar.y = {f.band_low[0], f.band_high[0]};
    chart.series.push_back(bar);
  }
  if (in.intermediate_interval && in.log.find("eimin") && in.log.find("eimax")) {
    const std::vector<double> lo = in.log.column("eimin", in.what), hi = in.log.column("eimax", in.what);
    bool differs = !in.emin || !in.emax;
    for (std::size_t i = 0; i < lo.size() && !differs; ++i) differs = !same(lo[i], *in.emin) || !same(hi[i], *in.emax);
    if (differs) {
      for (const auto* v : {&lo, &hi}) {
        Series e;
        e.name = v == &lo ? "stellar interval [eimin, eimax]" : "";
        e.color = "#ff7f0e";
        e.line_width = 1.1;
        e.dash = "2 3";
        e.x = it;
        e.y = *v;
        chart.series.push_back(e);
      }
    }
  }
  if (in.emin) chart.lines.push_back({*in.emin, false, "emin = " + fmt(*in.emin), 0, "#d62728", "5 4", 1.4});
  if (in.emax) chart.lines.push_back({*in.emax, false, "emax = " + fmt(*in.emax), 0, "#d62728", "5 4", 1.4});
  if (in.emin && in.emax) {
    // The interval's centre, where the paper's mean converges to: a legend entry rather than a line label,
    // which the band and the final point would cover.
    Series m;
    m.name = "(emin + emax) / 2";
    m.color = "#7f7f7f";
    m.line_width = 1.0;
    m.dash = "1 3";
    m.x = {it.front(), in.final_point ? last + 1 : last};
    m.y = {0.5 * (*in.emin + *in.emax), 0.5 * (*in.emin + *in.emax)};
    chart.series.push_back(m);
  }
  chart.legend_position = LegendPosition::kAuto;  // the mean may come from above or below
  return line_chart_svg(chart);
}

std::string progression_counts_svg(const ProgressionInput& in) {
  const std::vector<double> it = in.log.column("iteration", in.what);
  const std::vector<double> shorts = in.log.column("short", in.what);
  const std::vector<double> longs = in.log.column("long", in.what);
  if (it.empty()) throw InputError(in.what + ": no iteration rows");
  LineChart chart;
  chart.title = in.title.empty() ? "Short and long edges" : in.title + ": short and long edges";
  chart.x.label = "iteration";
  chart.y.label = "edges (log scale)";
  chart.y.log = true;
  Series s, l;
  s.name = "short (< emin)";
  s.color = "#1f77b4";
  s.x = it;
  s.y = shorts;
  l.name = "long (> emax)";
  l.color = "#d62728";
  l.x = it;
  l.y = longs;
  if (in.final_point) {
    // The post-processed mesh as the last point of each curve, marked.
    const double x = it.back() + 1;
    s.x.push_back(x);
    s.y.push_back(double(in.final_point->short_edges));
    l.x.push_back(x);
    l.y.push_back(double(in.final_point->long_edges));
    chart.lines.push_back({x, true, "post-processing", 0, "#2ca02c", "3 3", 1.0});
  }
  chart.series.push_back(s);
  chart.series.push_back(l);
  chart.legend_position = LegendPosition::kAuto;
  return line_chart_svg(chart);
}

std::string progression_svg(const ProgressionInput& in) {
  const std::vector<std::string> panels{progression_length_svg(in), progression_counts_svg(in)};
  return compose_svg(panels, 2);
}

std::vector<double> soup_edge_lengths(const TriangleSoup& soup) {
  std::vector<std::uint64_t> keys;
  keys.reserve(soup.triangles.size() * 3);
  for (const Triangle& t : soup.triangles)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = t[std::size_t(i)], b = t[std::size_t((i + 1) % 3)];
      if (a == b) continue;
      keys.push_back((std::uint64_t(std::min(a, b)) << 32) | std::max(a, b));
    }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<double> lengths;
  lengths.reserve(keys.size());
  for (const std::uint64_t k : keys)
    lengths.push_back((soup.positions[std::size_t(k >> 32)] - soup.positions[std::size_t(k & 0xffffffffu)]).norm());
  return lengths;
}

std::string edge_histogram_svg(const EdgeHistogramInput& in) {
  if (in.bins < 1) throw InputError("histogram: the number of bins must be >= 1");
  if (!(in.emin < in.emax)) throw InputError("histogram: emin must be less than emax");
  std::size_t outside = 0;
  for (const double v : in.lengths) outside += !(v >= in.emin && v <= in.emax);
  HistogramChart chart;
  // The count outside, not a percentage: 1 edge in 30,000 would round to "100.00 % inside".
  char subtitle[160];
  std::snprintf(subtitle, sizeof subtitle, "%zu edges, %zu outside [%s, %s]", in.lengths.size(), outside,
                fmt(in.emin).c_str(), fmt(in.emax).c_str());
  chart.title = in.title.empty() ? std::string(subtitle) : in.title + ": " + subtitle;
  chart.x.label = "edge length";
  chart.y.label = "edges";
  chart.values = in.lengths;
  // Bin edges on emin and emax, so that no bar straddles an end of the interval and red means "outside".
  double lo = in.emin, hi = in.emax;
  for (const double v : in.lengths)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  const double w0 = (hi - lo) / in.bins;
  const double inner = std::max(1.0, std::round((in.emax - in.emin) / w0));
  const double w = (in.emax - in.emin) / inner;
  const double below = std::ceil((in.emin - lo) / w - 1e-9), above = std::ceil((hi - in.emax) / w - 1e-9);
  if (below + inner + above <= 4.0 * in.bins) {
    chart.low = in.emin - below * w;
    chart.high = in.emax + above * w;
    chart.bins = int(below + inner + above);
  } else {  // the interval is far narrower than one bin of the data's range: plain bins
    chart.low = lo;
    chart.high = hi;
    chart.bins = in.bins;
  }
  chart.inside_low = in.emin;
  chart.inside_high = in.emax;
  // emin's label left of its line, emax's right of it, so that they do not overlap on a wide axis.
  chart.lines.push_back({in.emin, true, "emin = " + fmt(in.emin), -1, "#d62728", "5 4", 1.6});
  chart.lines.push_back({in.emax, true, "emax = " + fmt(in.emax), +1, "#d62728", "5 4", 1.6});
  return histogram_svg(chart);
}

}  // namespace evenmesh::plot
