// `figures progression`: Figs. 1/2 from a remesh log (docs/figures.md).
#include "tools/cli/figures/figures.h"

namespace evenmesh::cli::figures {

/// Reads the log (and the report, if any) into the charts' input.
plot::ProgressionInput progression_input(const ProgressionArgs& a) {
  plot::ProgressionInput in;
  in.what = a.log;
  const std::string text = read_text(a.log, "log");
  // The header first, so that a file that is not a log at all is named as such (not by its first bad row).
  const std::size_t first_row = text.find('\n');
  const plot::CsvTable header = plot::parse_csv(text.substr(0, first_row), a.log);
  for (const char* c : {"iteration", "mean", "std", "short", "long"})
    if (!header.find(c)) throw InputError(a.log + ": no column '" + c + "' (is it a log of evenmesh remesh --log?)");
  in.log = plot::parse_csv(text, a.log);
  if (in.log.rows.empty()) throw InputError(a.log + ": no iteration rows");
  in.title = a.title;
  if (!a.report.empty()) {
    const nlohmann::json j = read_json(a.report);
    const auto [lo, hi] = report_interval(j, a.report);
    in.emin = lo;
    in.emax = hi;
    plot::FinalPoint f;
    f.mean = json_number(j, {"output", "edge_length", "mean"}, a.report);
    f.std_dev = json_number(j, {"output", "edge_length", "std"}, a.report);
    f.short_edges = std::size_t(json_number(j, {"output", "short_edges"}, a.report));
    f.long_edges = std::size_t(json_number(j, {"output", "long_edges"}, a.report));
    in.final_point = f;
    if (in.title.empty() && j.contains("input") && j["input"].contains("path") && j["input"]["path"].is_string())
      in.title = stem(j["input"]["path"].get<std::string>());
  }
  if (!std::isnan(a.emin)) in.emin = a.emin;
  if (!std::isnan(a.emax)) in.emax = a.emax;
  if (in.emin && in.emax && !(*in.emin < *in.emax)) throw InputError("--emax must be greater than --emin");
  return in;
}

void write_progression(const plot::ProgressionInput& in, const std::string& dir) {
  const std::string length = (fs::path(dir) / "progression-length.svg").string();
  const std::string counts = (fs::path(dir) / "progression-counts.svg").string();
  const std::string both = (fs::path(dir) / "progression.svg").string();
  write_file_atomically(length, plot::progression_length_svg(in));
  wrote(length);
  write_file_atomically(counts, plot::progression_counts_svg(in));
  wrote(counts);
  write_file_atomically(both, plot::progression_svg(in));
  wrote(both);
}

int run_progression(const ProgressionArgs& a) {
  const plot::ProgressionInput in = progression_input(a);
  make_output_dir(a.output);
  if (!in.emin || !in.emax)
    std::printf("note: no interval given (--report, or --emin and --emax): the emin / emax lines are left out\n");
  write_progression(in, a.output);
  return kExitOk;
}

}  // namespace evenmesh::cli::figures
