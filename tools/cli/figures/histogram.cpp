// `figures histogram`: Fig. 3, the edge-length histogram (docs/figures.md).
#include "tools/cli/figures/figures.h"

namespace evenmesh::cli::figures {

/// The interval of the histogram: from the report, or --emin / --emax resolved like `evenmesh remesh` does
/// (relative to the reference mesh, default the histogram's own mesh).
std::pair<double, double> histogram_interval(const HistogramArgs& a, const TriangleSoup& soup) {
  const bool given = !std::isnan(a.emin) || !std::isnan(a.emax);
  if (!a.report.empty() && given) throw InputError("give either --report or --emin/--emax, not both");
  if (!a.report.empty()) return report_interval(read_json(a.report), a.report);
  if (std::isnan(a.emin) || std::isnan(a.emax))
    throw InputError("the interval is needed: give --report FILE.json, or --emin and --emax");
  check_interval(IntervalArgs{a.emin, a.emax, a.relative_to});
  double scale = 1;
  if (a.relative_to != RelativeTo::kAbsolute)
    scale = relative_scale(a.reference.empty() ? soup : read_mesh(a.reference).soup, a.relative_to);
  return {a.emin * scale, a.emax * scale};
}

void write_histogram(const TriangleSoup& soup, double emin, double emax, int bins, const std::string& title,
                     const std::string& output) {
  plot::EdgeHistogramInput in;
  in.lengths = plot::soup_edge_lengths(soup);
  in.emin = emin;
  in.emax = emax;
  in.bins = bins;
  in.title = title;
  write_file_atomically(output, plot::edge_histogram_svg(in));
  wrote(output);
}

int run_histogram(const HistogramArgs& a) {
  check_output(a.output, ".svg");
  if (a.bins < 1 || a.bins > 10000) throw InputError("--bins must be in 1..10000");
  const TriangleSoup soup = read_mesh(a.mesh).soup;
  const auto [emin, emax] = histogram_interval(a, soup);
  write_histogram(soup, emin, emax, a.bins, a.title.empty() ? stem(a.mesh) : a.title, a.output);
  return kExitOk;
}

}  // namespace evenmesh::cli::figures
