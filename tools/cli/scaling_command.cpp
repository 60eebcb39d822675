// `evenmesh scaling IN --emin A --emax B [...] -o results.csv [--plot speedup.svg]`: a strong-scaling study in
// one process. The same remesh() job (no file output) runs at each thread count, R times, in interleaved
// rounds (round r runs every thread count once, so slow drifts of the machine's load hit all counts alike).
// Per thread count and stage it reports the median wall time, the speed-up against one thread and the
// parallel efficiency; per run the process CPU time (getrusage, all threads) and the load average before
// the run, so a user can tell whether the cores were really free; and it checks that every run's output
// (vertex positions bit for bit, face corner arrays) is identical to the first one.
#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/remesh/remesh.h"
#include "engine/stats/edge_stats.h"
#include "tools/cli/commands.h"
#include "tools/cli/interval.h"
#include "tools/cli/repair_input.h"
#include "tools/cli/process_info.h"
#include "tools/cli/terminal.h"
#include "tools/plot/svg_chart.h"
#include "tools/cli/validators.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace evenmesh::cli {
namespace {

struct ScalingArgs {
  std::string input, output, plot, runs;
  double emin = std::nan(""), emax = std::nan("");
  RelativeTo relative_to = RelativeTo::kAbsolute;
  RemeshOptions options;
  std::string threads;  // "", "all" or a comma-separated list
  int repeat = 3;
};

constexpr int kStages = 6;
constexpr std::array<const char*, kStages> kStageNames = {"stellar",    "valence",     "smoothing",
                                                          "projection", "postprocess", "total"};

struct Run {
  int round = 0, threads = 0;
  std::array<double, kStages> wall{};  // per stage; [5] = the whole remesh() call
  double cpu = 0;                      // process CPU seconds during the call
  double load_before = -1;             // 1-minute load average before the run (-1: unknown)
  std::size_t vertices = 0, faces = 0, o_final = 0;
  bool identical = true;
};

/// The 1-minute load average (Linux /proc/loadavg), or -1.
double load_average() {
  std::ifstream in("/proc/loadavg");
  double load = -1;
  if (!(in >> load)) return -1;
  return load;
}

/// The thread counts to run: the default (1, 2, 4, ... and the maximum), "all" (1 .. maximum) or a list.
/// 1 is always included (the speed-up baseline); sorted, without repeats.
std::vector<int> thread_counts(const std::string& spec, int max_threads) {
  std::vector<int> t{1};
  if (spec.empty()) {
    for (int n = 2; n < max_threads; n *= 2) t.push_back(n);
    t.push_back(max_threads);
  } else if (spec == "all") {
    for (int n = 2; n <= max_threads; ++n) t.push_back(n);
  } else {
    std::stringstream ss(spec);
    std::string item;
    while (std::getline(ss, item, ',')) {
      std::size_t used = 0;
      int n = 0;
      try {
        n = std::stoi(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != item.size() || n < 1)
        throw InputError("--threads: '" + item + "' is not a positive integer (use a list like 1,2,4 or 'all')");
      t.push_back(n);
    }
  }
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Speed-up of each run over the 1-thread run of the same round (runs of a round are back to back, so a
/// pair shares the machine's phase), and the CPU time of the pair. On a shared host the cores can run
/// slower without looking busy elsewhere (cpu/wall stays near the thread count), which shows as CPU time
/// growing for the same work: the pairs where it grew by less than kSteadyCpu are the ones in which the
/// threads ran at the single thread's speed, and their speed-up is the code's, not the host's.
constexpr double kSteadyCpu = 1.05;
void print_paired(const std::vector<int>& counts, const std::vector<Run>& runs) {
  if (std::find(counts.begin(), counts.end(), 1) == counts.end()) return;
  std::printf(
      "\npaired with the 1-thread run of the same round (speed-up = 1-thread wall / wall; cpu ratio = cpu / "
      "1-thread cpu):\n");
  for (int t : counts) {
    if (t == 1) continue;
    std::vector<double> speedups, ratios, steady;
    for (const Run& r : runs) {
      if (r.threads != t) continue;
      for (const Run& one : runs)
        if (one.threads == 1 && one.round == r.round && r.wall[kStages - 1] > 0 && one.cpu > 0) {
          const double speedup = one.wall[kStages - 1] / r.wall[kStages - 1], ratio = r.cpu / one.cpu;
          speedups.push_back(speedup);
          ratios.push_back(ratio);
          if (ratio < kSteadyCpu) steady.push_back(speedup);
        }
    }
    if (speedups.empty()) continue;
    const auto [lo, hi] = std::minmax_element(speedups.begin(), speedups.end());
    std::printf("%6d threads: speed-up median %.2fx (%.2f to %.2f, %zu pairs), cpu ratio median %.2f", t,
                median(speedups), *lo, *hi, speedups.size(), median(ratios));
    if (steady.empty())
      std::printf("; no pair with cpu ratio < %.2f\n", kSteadyCpu);
    else
      std::printf("; in the %zu pair%s with cpu ratio < %.2f: median %.2fx\n", steady.size(),
                  steady.size() == 1 ? "" : "s", kSteadyCpu, median(steady));
  }
}

/// The output of one run, kept for the identity check.
struct Snapshot {
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> corners;
};

/// "" when identical, else the first difference.
std::string compare(const Snapshot& ref, const Mesh& mesh) {
  const auto pos = mesh.positions();
  const auto cor = mesh.corner_vertices();
  if (pos.size() != ref.positions.size())
    return "vertex count " + std::to_string(pos.size()) + " vs " + std::to_string(ref.positions.size());
  if (cor.size() != ref.corners.size())
    return "face count " + std::to_string(cor.size() / 3) + " vs " + std::to_string(ref.corners.size() / 3);
  for (std::size_t i = 0; i < pos.size(); ++i)
    if (std::memcmp(pos[i].data(), ref.positions[i].data(), sizeof(double) * 3) != 0)
      return "position of vertex " + std::to_string(i);
  for (std::size_t k = 0; k < cor.size(); ++k)
    if (cor[k] != ref.corners[k]) return "corner " + std::to_string(k % 3) + " of face " + std::to_string(k / 3);
  return "";
}

struct Summary {
  int threads = 0;
  std::array<double, kStages> wall_median{}, wall_min{}, wall_max{}, speedup{}, efficiency{};
  double cpu_median = 0, cpu_per_wall = 0, load_max = -1;
  int runs = 0;
  bool identical = true;
};

std::vector<Summary> summarize(const std::vector<int>& counts, const std::vector<Run>& runs) {
  std::vector<Summary> out;
  for (int t : counts) {
    Summary s;
    s.threads = t;
    std::vector<double> cpu, ratio;
    for (int k = 0; k < kStages; ++k) {
      std::vector<double> w;
      for (const Run& r : runs)
        if (r.threads == t) w.push_back(r.wall[std::size_t(k)]);
      if (w.empty()) continue;
      s.wall_median[std::size_t(k)] = median(w);
      s.wall_min[std::size_t(k)] = *std::min_element(w.begin(), w.end());
      s.wall_max[std::size_t(k)] = *std::max_element(w.begin(), w.end());
    }
    for (const Run& r : runs) {
      if (r.threads != t) continue;
      ++s.runs;
      cpu.push_back(r.cpu);
      ratio.push_back(r.wall[kStages - 1] > 0 ? r.cpu / r.wall[kStages - 1] : 0);
      s.identical = s.identical && r.identical;
      s.load_max = std::max(s.load_max, r.load_before);
    }
    if (s.runs == 0) continue;
    s.cpu_median = median(cpu);
    s.cpu_per_wall = median(ratio);
    out.push_back(s);
  }
  const Summary& base = out.front();  // threads = 1
  for (Summary& s : out)
    for (std::size_t k = 0; k < kStages; ++k) {
      s.speedup[k] = s.wall_median[k] > 0 ? base.wall_median[k] / s.wall_median[k] : std::nan("");
      s.efficiency[k] = s.speedup[k] / s.threads;
    }
  return out;
}

std::string results_csv(const std::vector<Summary>& summary) {
  std::ostringstream os;
  os.precision(6);
  os << "threads,stage,runs,wall_median_s,wall_min_s,wall_max_s,speedup,efficiency,cpu_median_s,cpu_per_wall,"
        "max_load_before,identical_output\n";
  for (const Summary& s : summary)
    for (std::size_t k = 0; k < kStages; ++k)
      os << s.threads << ',' << kStageNames[k] << ',' << s.runs << ',' << s.wall_median[k] << ',' << s.wall_min[k]
         << ',' << s.wall_max[k] << ',' << s.speedup[k] << ',' << s.efficiency[k] << ',' << s.cpu_median << ','
         << s.cpu_per_wall << ',' << s.load_max << ',' << (s.identical ? "yes" : "no") << '\n';
  return os.str();
}

std::string runs_csv(const std::vector<Run>& runs) {
  std::ostringstream os;
  os.precision(6);
  os << "round,threads,wall_s,cpu_s,cpu_per_wall,load_before,stellar_s,valence_s,smoothing_s,projection_s,"
        "postprocess_s,vertices,faces,o_final,identical_output\n";
  for (const Run& r : runs) {
    const double wall = r.wall[kStages - 1];
    os << r.round << ',' << r.threads << ',' << wall << ',' << r.cpu << ',' << (wall > 0 ? r.cpu / wall : 0) << ','
       << r.load_before;
    for (std::size_t k = 0; k + 1 < kStages; ++k) os << ',' << r.wall[k];
    os << ',' << r.vertices << ',' << r.faces << ',' << r.o_final << ',' << (r.identical ? "yes" : "no") << '\n';
  }
  return os.str();
}

std::string speedup_svg(const std::vector<Summary>& summary, const std::string& title) {
  static const std::array<const char*, kStages> colors = {"#1f77b4", "#ff7f0e", "#2ca02c",
                                                          "#9467bd", "#8c564b", "#000000"};
  plot::LineChart chart;
  chart.title = title;
  chart.x.label = "worker threads";
  chart.y.label = "speed-up against 1 thread (median wall time)";
  const double max_threads = summary.back().threads;
  chart.x.min = 1;
  chart.x.max = std::max(2.0, max_threads);
  chart.y.min = 0;
  double top = max_threads;
  for (const Summary& s : summary)
    for (double v : s.speedup)
      if (std::isfinite(v)) top = std::max(top, v);
  chart.y.max = std::max(2.0, top);
  plot::Series ideal;
  ideal.name = "ideal";
  ideal.x = {1, max_threads};
  ideal.y = {1, max_threads};
  ideal.color = "#999999";
  ideal.dash = "6 4";
  ideal.line_width = 1.2;
  chart.series.push_back(ideal);
  for (std::size_t k = 0; k < kStages; ++k) {
    plot::Series s;
    s.name = kStageNames[k];
    s.color = colors[k];
    s.marker = plot::Marker::kCircle;
    s.line_width = k + 1 == kStages ? 2.6 : 1.6;
    for (const Summary& row : summary) {
      s.x.push_back(row.threads);
      s.y.push_back(row.speedup[k]);
    }
    chart.series.push_back(std::move(s));
  }
  return plot::line_chart_svg(chart);
}

int run_scaling(ScalingArgs& args) {
  install_interrupt_handler();
  check_interval(IntervalArgs{args.emin, args.emax, args.relative_to});
  if (args.repeat < 1) throw InputError("--repeat must be >= 1");
  const int max_threads = current_concurrency();  // the cores this process may use (affinity, cgroup)
  const std::vector<int> counts = thread_counts(args.threads, max_threads);

  const BuildResult built = [&] {
    const ReadResult read = read_mesh(args.input);  // the soup is dropped once the mesh is built
    return build_or_suggest_repair(read.soup, args.input);
  }();
  const Mesh& input = built.mesh;
  RemeshOptions options = args.options;
  // As `evenmesh remesh` resolves it.
  const Interval interval = resolve_interval(IntervalArgs{args.emin, args.emax, args.relative_to}, built);
  options.emin = interval.emin;
  options.emax = interval.emax;
  check_options(options);

  std::printf("evenmesh scaling: %s: %u vertices, %u faces; interval [%.9g, %.9g]; n = %d, k = %d, p = %d\n",
              args.input.c_str(), input.num_vertices(), input.num_faces(), options.emin, options.emax,
              options.iterations, options.rings, options.relax_period);
  std::printf("evenmesh scaling: %d cores available to this process; thread counts", max_threads);
  for (int t : counts) std::printf(" %d", t);
  std::printf("; %d run%s each, interleaved\n", args.repeat, args.repeat == 1 ? "" : "s");
  for (int t : counts)
    if (t > max_threads)
      std::printf("evenmesh scaling: warning: %d threads is more than the %d cores (oversubscribed)\n", t, max_threads);
  std::printf("%5s %6s %9s %9s %7s %6s | %8s %8s %8s %8s %8s | %s\n", "round", "thr", "wall_s", "cpu_s", "cpu/wall",
              "load", "stellar", "valence", "smooth", "project", "post", "output");
  std::fflush(stdout);

  std::vector<Run> runs;
  Snapshot reference;
  bool have_reference = false;
  std::string first_difference;
  const auto callback = [](const ProgressEvent&) { return !interrupted(); };
  for (int round = 1; round <= args.repeat; ++round) {
    for (int t : counts) {
      Run run;
      run.round = round;
      run.threads = t;
      run.load_before = load_average();
      options.threads = t;
      RemeshResult result;
      const double cpu0 = cpu_seconds();
      const auto t0 = Clock::now();
      try {
        result = remesh(input, options, callback);
      } catch (const Cancelled&) {
        std::fprintf(stderr, "evenmesh: interrupted; nothing was written\n");
        return kExitInterrupted;
      }
      run.wall[kStages - 1] = seconds_since(t0);
      run.cpu = cpu_seconds() - cpu0;
      const StageTimes& st = result.stats.times;
      run.wall[0] = st.stellar;
      run.wall[1] = st.valence;
      run.wall[2] = st.smoothing;
      run.wall[3] = st.projection;
      run.wall[4] = st.postprocess;
      run.vertices = result.mesh.num_vertices();
      run.faces = result.mesh.num_faces();
      run.o_final = result.stats.o_final;
      if (!have_reference) {
        reference.positions.assign(result.mesh.positions().begin(), result.mesh.positions().end());
        reference.corners.assign(result.mesh.corner_vertices().begin(), result.mesh.corner_vertices().end());
        have_reference = true;
      } else {
        const std::string diff = compare(reference, result.mesh);
        run.identical = diff.empty();
        if (!diff.empty() && first_difference.empty())
          first_difference = std::to_string(t) + " threads, round " + std::to_string(round) + ": " + diff;
      }
      const double wall = run.wall[kStages - 1];
      std::printf("%5d %6d %9.3f %9.3f %7.2f %6.2f | %8.3f %8.3f %8.3f %8.3f %8.3f | %zu faces, o_final %zu%s\n", round,
                  t, wall, run.cpu, wall > 0 ? run.cpu / wall : 0, run.load_before, run.wall[0], run.wall[1],
                  run.wall[2], run.wall[3], run.wall[4], run.faces, run.o_final, run.identical ? "" : ", DIFFERENT");
      std::fflush(stdout);
      runs.push_back(run);
    }
  }

  const std::vector<Summary> summary = summarize(counts, runs);
  const bool identical = first_difference.empty();
  std::printf("\nmedian wall time [s] (speed-up, efficiency) per stage:\n");
  std::printf("%6s", "thr");
  for (const char* name : kStageNames) std::printf(" %22s", name);
  std::printf(" %9s %8s\n", "cpu_s", "cpu/wall");
  for (const Summary& s : summary) {
    std::printf("%6d", s.threads);
    for (std::size_t k = 0; k < kStages; ++k) {
      char cell[64];
      std::snprintf(cell, sizeof cell, "%.3f (%.2fx, %3.0f%%)", s.wall_median[k], s.speedup[k], 100 * s.efficiency[k]);
      std::printf(" %22s", cell);
    }
    std::printf(" %9.3f %8.2f\n", s.cpu_median, s.cpu_per_wall);
  }
  std::printf(
      "cpu/wall near the thread count means the threads really ran; well below it (with a load average "
      "above 0) means the cores were shared.\n");
  print_paired(counts, runs);
  if (identical)
    std::printf("output identical for every thread count and run: yes (%zu runs)\n", runs.size());
  else
    std::printf("output identical for every thread count and run: NO (first difference: %s)\n",
                first_difference.c_str());

  write_file_atomically(args.output, results_csv(summary));
  std::printf("wrote %s", args.output.c_str());
  if (!args.runs.empty()) {
    write_file_atomically(args.runs, runs_csv(runs));
    std::printf(", %s", args.runs.c_str());
  }
  if (!args.plot.empty()) {
    const std::string name = std::filesystem::path(args.input).filename().string();
    write_file_atomically(args.plot, speedup_svg(summary, "evenmesh strong scaling: " + name));
    std::printf(", %s", args.plot.c_str());
  }
  std::printf("\n");
  if (!identical) {
    std::fprintf(stderr, "evenmesh: error: the output depends on the thread count (%s)\n", first_difference.c_str());
    return kExitError;
  }
  return kExitOk;
}

}  // namespace

void register_scaling(CLI::App& app, int& status) {
  auto a = std::make_shared<ScalingArgs>();
  RemeshOptions& o = a->options;
  CLI::App* cmd = app.add_subcommand("scaling",
                                     "Strong-scaling study of remesh(): time, speed-up and efficiency "
                                     "per stage against the thread count, and an output identity check");
  cmd->add_option("input", a->input, "Input mesh (.obj, .ply, .off, .stl)")->required();
  cmd->add_option("-o,--output", a->output, "Results CSV (one row per thread count and stage)")->required();
  add_job_options(*cmd, a->emin, a->emax, a->relative_to, o);
  cmd->add_option("--threads", a->threads,
                  "Thread counts: a list like 1,2,4,8, or 'all' (every count up to the "
                  "cores); default 1, 2, 4, ... and the number of cores");
  cmd->add_option("--repeat", a->repeat, "Runs per thread count (the median is reported)")
      ->capture_default_str()
      ->check(at_least(1));
  cmd->add_option("--runs", a->runs, "Also write one CSV row per run");
  cmd->add_option("--plot", a->plot, "Write an SVG chart of the speed-up per stage");
  cmd->callback([a, &status] { status = run_scaling(*a); });
}

}  // namespace evenmesh::cli
