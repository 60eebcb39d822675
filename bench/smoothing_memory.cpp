// Memory and time of one smoothing step: the paper's explicit k-ring filter (engine/smooth/tangential.h)
// against the linear-system baseline of docs/method.md §2.3 (engine/smooth/linear.h) with Eigen LDL^T, Eigen CG
// and CHOLMOD, for growing N (a bundled scan, 1-to-4 midpoint subdivided) and k = 1..4.
//
// Every configuration runs in a fresh child process (this program re-executed with --child): a process that
// has already run a big solve keeps freed pages in malloc's pools, which would hide the next one's peak.
// The child loads and subdivides the mesh, resets VmHWM to the current RSS (writing "5" to
// /proc/self/clear_refs), runs one step and reports VmHWM − RSS_before: the resident memory the step itself
// added at its peak. The parent enforces a wall-clock timeout and an address-space limit per child, skips a
// configuration whose extrapolation from the previous size exceeds either, and writes CSV, JSON, a Markdown
// table and two SVG charts.
//
// Usage (from the repository root):
//   smoothing_memory [--input data/fertility.off] [--levels 0,1,2,3,4] [--rings 1,2,3,4]
//                    [--approaches explicit,linear-ldlt,linear-cg,linear-cholmod] [--threads 1]
//                    [--timeout 600] [--cpu-limit 60] [--memory-limit-mb 4096] [--out bench/results]
//   smoothing_memory --replot [--out bench/results]   (table and charts again from the JSON of a run)
#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/mesh/subdivide.h"
#include "engine/smooth/linear.h"
#include "engine/smooth/tangential.h"
#include "tools/plot/svg_chart.h"

#include <nlohmann/json.hpp>

#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using evenmesh::Mesh;
using evenmesh::Smoother;
using Json = nlohmann::json;

struct Args {
  std::string input = "data/fertility.off";
  std::vector<int> levels = {0, 1, 2, 3, 4};
  std::vector<int> rings = {1, 2, 3, 4};
  std::vector<std::string> approaches = {"explicit", "linear-ldlt", "linear-cg", "linear-cholmod"};
  int threads = 1;
  double timeout = 600;           // wall-clock seconds per child (a runaway guard: the machine may be shared)
  double cpu_limit = 60;          // skip a configuration whose extrapolated CPU time exceeds this
  double memory_limit_mb = 4096;  // step growth allowed (RLIMIT_AS of the child is this plus the mesh and margin)
  std::string out = "bench/results";
  bool replot = false;  // only rewrite the table and charts from <out>/smoothing_memory.json
  // Child mode.
  bool child = false;
  int level = 0, k = 1;
  std::string approach;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<int> split_ints(const std::string& s) {
  std::vector<int> out;
  for (const auto& item : split(s)) out.push_back(std::stoi(item));
  return out;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw evenmesh::InputError(key + " needs a value");
      return argv[++i];
    };
    if (key == "--input")
      a.input = value();
    else if (key == "--levels")
      a.levels = split_ints(value());
    else if (key == "--rings")
      a.rings = split_ints(value());
    else if (key == "--approaches")
      a.approaches = split(value());
    else if (key == "--threads")
      a.threads = std::stoi(value());
    else if (key == "--timeout")
      a.timeout = std::stod(value());
    else if (key == "--cpu-limit")
      a.cpu_limit = std::stod(value());
    else if (key == "--memory-limit-mb")
      a.memory_limit_mb = std::stod(value());
    else if (key == "--out")
      a.out = value();
    else if (key == "--child")
      a.child = true;
    else if (key == "--replot")
      a.replot = true;
    else if (key == "--level")
      a.level = std::stoi(value());
    else if (key == "--k")
      a.k = std::stoi(value());
    else if (key == "--approach")
      a.approach = value();
    else
      throw evenmesh::InputError("unknown argument " + key);
  }
  return a;
}

Smoother smoother_of(const std::string& name) {
  if (name == "explicit") return Smoother::kExplicit;
  if (name == "linear-ldlt") return Smoother::kLinearLdlt;
  if (name == "linear-cg") return Smoother::kLinearCg;
  if (name == "linear-cholmod") return Smoother::kLinearCholmod;
  throw evenmesh::InputError("unknown approach " + name);
}

/// A "Key:   123 kB" line of /proc/self/status, in kB (-1 when absent).
long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  const std::size_t n = std::strlen(key);
  for (std::string line; std::getline(in, line);)
    if (line.compare(0, n, key) == 0 && line.size() > n && line[n] == ':') return std::stol(line.substr(n + 1));
  return -1;
}

bool reset_hwm() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return bool(out);
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

Mesh load(const Args& a, int level) {
  Mesh mesh = evenmesh::build_mesh(evenmesh::read_mesh(a.input).soup).mesh;
  for (int l = 0; l < level; ++l) mesh = evenmesh::subdivide(mesh);
  return mesh;
}

/// The child: one step of one approach, measured; prints one JSON object on stdout.
int run_child(const Args& a) {
  Json j;
  try {
    Mesh mesh = load(a, a.level);
    const Smoother smoother = smoother_of(a.approach);
    evenmesh::SmoothingOptions options;
    options.smoother = smoother;
    j["vertices"] = mesh.num_vertices();
    const bool reset = reset_hwm();  // VmHWM := the current RSS
    const long rss_before = status_kb("VmRSS");
    const long hwm_before = status_kb("VmHWM");
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    evenmesh::LinearSmoothingStats st;
    {
      evenmesh::SmoothingScratch scratch;  // inside the measured phase: its buffers are part of the cost
      evenmesh::run_with_threads(a.threads, [&] {
        if (smoother == Smoother::kExplicit)
          evenmesh::tangential_smoothing(mesh, a.k, options, scratch);
        else
          st = evenmesh::linear_smoothing(mesh, a.k, options, scratch);
      });
    }
    const double cpu = cpu_seconds() - c0;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long hwm_after = status_kb("VmHWM");
    j["status"] = "ok";
    j["wall_s"] = wall;
    j["cpu_s"] = cpu;
    j["rss_before_kb"] = rss_before;
    j["hwm_reset"] = reset && hwm_before <= rss_before + 64;
    // Without a working reset, VmHWM may still hold the loading phase's peak: then the growth is not known.
    j["hwm_growth_kb"] = j["hwm_reset"].get<bool>() ? hwm_after - rss_before : -1;
    j["free_vertices"] = st.free_vertices;
    j["unknowns"] = st.unknowns;
    j["matrix_nnz"] = st.matrix_nonzeros;
    j["factor_nnz"] = st.factor_nonzeros;
    j["laplacian_nnz"] = st.laplacian_nonzeros;
    j["cg_iterations"] = st.cg_iterations;
    j["assemble_s"] = st.assemble_seconds;
    j["factor_s"] = st.factor_seconds;
    j["solve_s"] = st.solve_seconds;
    j["cholmod_peak_bytes"] = st.solver_peak_bytes;
    j["relative_residual"] = st.relative_residual;
    j["energy_ratio"] = st.energy_before > 0 ? st.energy_after / st.energy_before : 0.0;
  } catch (const std::bad_alloc&) {
    j["status"] = "out-of-memory";
    j["reason"] = "allocation failed under the address-space limit";
  } catch (const std::exception& e) {
    j["status"] = "error";
    j["reason"] = e.what();
  }
  std::printf("%s\n", j.dump().c_str());
  std::fflush(stdout);
  return 0;
}

/// Runs one configuration in a child process with a timeout and an address-space limit.
Json spawn(const Args& a, const std::string& self, int level, int k, const std::string& approach, double as_limit_mb) {
  int fds[2];
  if (pipe(fds) != 0) throw evenmesh::Error("pipe failed");
  std::vector<std::string> argv_s = {
      self,  "--child",         "--input",    a.input,  "--level",   std::to_string(level),
      "--k", std::to_string(k), "--approach", approach, "--threads", std::to_string(a.threads)};
  const pid_t pid = fork();
  if (pid < 0) throw evenmesh::Error("fork failed");
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    const rlim_t bytes = rlim_t(as_limit_mb * 1024 * 1024);
    rlimit lim{bytes, bytes};
    setrlimit(RLIMIT_AS, &lim);
    // CHOLMOD's OpenMP team would otherwise use every core whatever --threads says.
    setenv("OMP_NUM_THREADS", std::to_string(a.threads).c_str(), 1);
    std::vector<char*> argv;
    for (auto& s : argv_s) argv.push_back(s.data());
    argv.push_back(nullptr);
    execv(self.c_str(), argv.data());
    _exit(127);
  }
  close(fds[1]);
  std::string output;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.timeout);
  bool timed_out = false;
  for (;;) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      timed_out = true;
      kill(pid, SIGKILL);
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    if (poll(&p, 1, int(std::min(left, 1.0) * 1000) + 1) > 0) {
      char buf[4096];
      const ssize_t n = read(fds[0], buf, sizeof buf);
      if (n <= 0) break;
      output.append(buf, std::size_t(n));
    }
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  Json j;
  if (timed_out) {
    j["status"] = "timeout";
    j["reason"] = "killed after " + std::to_string(int(a.timeout)) + " s";
  } else if (WIFSIGNALED(status)) {
    j["status"] = "killed";
    j["reason"] = std::string("signal ") + strsignal(WTERMSIG(status));
  } else {
    try {
      j = Json::parse(output);
    } catch (const std::exception&) {
      j["status"] = "error";
      j["reason"] = "unreadable child output";
    }
  }
  return j;
}

std::string csv_field(const Json& j, const char* key) {
  if (!j.contains(key)) return "";
  const Json& v = j[key];
  if (v.is_string()) return "\"" + v.get<std::string>() + "\"";
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  return v.dump();
}

const char* kColumns[] = {
    "approach",      "rings",    "level",      "vertices",           "threads",           "status",
    "reason",        "wall_s",   "cpu_s",      "hwm_growth_kb",      "rss_before_kb",     "hwm_reset",
    "free_vertices", "unknowns", "matrix_nnz", "factor_nnz",         "laplacian_nnz",     "cg_iterations",
    "assemble_s",    "factor_s", "solve_s",    "cholmod_peak_bytes", "relative_residual", "energy_ratio"};

const std::map<std::string, std::string> kColors = {
    {"explicit", "#2ca02c"}, {"linear-ldlt", "#1f77b4"}, {"linear-cg", "#ff7f0e"}, {"linear-cholmod", "#d62728"}};

/// One panel per k, one line per approach: y(row) against N, on log-log axes (x as log10 N: the chart
/// helper draws log scales on y only).
std::string chart(const std::vector<Json>& rows, const Args& a, const std::string& title, const std::string& y_label,
                  double (*y_of)(const Json&)) {
  std::vector<std::string> panels;
  for (int k : a.rings) {
    evenmesh::plot::LineChart c;
    c.title = "k = " + std::to_string(k);
    c.x.label = "log10 N (vertices)";
    c.y.label = y_label;
    c.y.log = true;
    c.width = 480;
    c.height = 340;
    for (const auto& approach : a.approaches) {
      evenmesh::plot::Series s;
      s.name = approach;
      s.color = kColors.count(approach) ? kColors.at(approach) : "#555555";
      s.marker = evenmesh::plot::Marker::kCircle;
      for (const auto& r : rows)
        if (r["approach"] == approach && r["rings"] == k && r["status"] == "ok") {
          s.x.push_back(std::log10(r["vertices"].get<double>()));
          s.y.push_back(y_of(r));
        }
      if (!s.x.empty()) c.series.push_back(std::move(s));
    }
    panels.push_back(evenmesh::plot::line_chart_svg(c));
  }
  return evenmesh::plot::compose_svg(panels, 2, title);
}

std::string fmt(double v, int precision) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

/// The Markdown table of the README: per N and k, each approach's wall / CPU time and memory growth.
std::string markdown(const std::vector<Json>& rows, const Args& a) {
  std::ostringstream md;
  md << "| N | k |";
  for (const auto& ap : a.approaches) md << ' ' << ap << " wall / CPU s | " << ap << " peak MB |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < a.approaches.size(); ++i) md << "---|---|";
  md << '\n';
  std::map<std::pair<int, int>, std::map<std::string, Json>> table;  // (level, k) -> approach -> row
  for (const auto& r : rows) table[{r["level"].get<int>(), r["rings"].get<int>()}][r["approach"]] = r;
  for (const auto& [key, by_approach] : table) {
    std::string n = "?";
    for (const auto& [ap, r] : by_approach)
      if (r.contains("vertices")) n = std::to_string(r["vertices"].get<long>());
    md << "| " << n << " | " << key.second << " |";
    for (const auto& ap : a.approaches) {
      const auto it = by_approach.find(ap);
      if (it == by_approach.end()) {
        md << " – | – |";
      } else if (it->second["status"] != "ok") {
        md << ' ' << it->second["status"].get<std::string>() << " | – |";
      } else {
        const Json& r = it->second;
        md << ' ' << fmt(r["wall_s"].get<double>(), 3) << " / " << fmt(r["cpu_s"].get<double>(), 3) << " | "
           << (r["hwm_growth_kb"].get<long>() >= 0 ? fmt(double(r["hwm_growth_kb"].get<long>()) / 1024.0, 1) : "n/a")
           << " |";
      }
    }
    md << '\n';
  }
  return md.str();
}

/// Writes every output file from the rows so far (after each configuration, so that an interrupted run
/// still leaves what it measured).
void write_results(const std::vector<Json>& rows, const Args& a) {
  const std::filesystem::path out(a.out);
  std::ostringstream csv;
  for (std::size_t c = 0; c < std::size(kColumns); ++c) csv << (c ? "," : "") << kColumns[c];
  csv << '\n';
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < std::size(kColumns); ++c) csv << (c ? "," : "") << csv_field(r, kColumns[c]);
    csv << '\n';
  }
  evenmesh::write_file_atomically(out / "smoothing_memory.csv", csv.str());
  evenmesh::write_file_atomically(out / "smoothing_memory.json", Json(rows).dump(1) + "\n");
  evenmesh::write_file_atomically(out / "smoothing_memory.md", markdown(rows, a));
  evenmesh::write_file_atomically(
      out / "smoothing_memory_peak.svg",
      chart(rows, a, "Peak memory of one smoothing step (VmHWM growth)", "MB",
            [](const Json& r) { return std::max(0.01, double(r["hwm_growth_kb"].get<long>()) / 1024.0); }));
  evenmesh::write_file_atomically(out / "smoothing_memory_time.svg",
                                  // CPU time: on a shared machine the wall time mostly measures the neighbours.
                                  chart(rows, a, "CPU time of one smoothing step", "CPU seconds",
                                        [](const Json& r) { return r["cpu_s"].get<double>(); }));
}

int run_parent(const Args& a) {
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  std::filesystem::create_directories(a.out);
  std::vector<Json> rows;
  // The last measured row of each (approach, k), to extrapolate to the next size.
  std::map<std::pair<std::string, int>, Json> last;
  std::map<std::pair<std::string, int>, std::string> stopped;  // why larger sizes are not tried
  for (int level : a.levels) {
    const std::size_t vertices = load(a, level).num_vertices();
    for (int k : a.rings) {
      for (const auto& approach : a.approaches) {
        Json row;
        const auto key = std::make_pair(approach, k);
        if (approach == "linear-cholmod" && !evenmesh::linear_smoothing_has_cholmod()) {
          row = Json{{"status", "skipped"}, {"reason", "built without CHOLMOD"}};
        } else if (stopped.count(key)) {
          row = Json{{"status", "skipped"}, {"reason", stopped[key]}};
        } else {
          bool skip = false;
          if (last.count(key)) {
            // Extrapolate from the previous size: memory ~ N^1.25 and time ~ N^1.5 are conservative for the
            // fill-in of surface-graph factorisations (and generous for the explicit filter's linear cost).
            // CPU time, not wall time: on a shared machine the wall time says more about the neighbours.
            const Json& prev = last[key];
            const double ratio = double(vertices) / prev["vertices"].get<double>();
            const double mem_mb = double(prev["hwm_growth_kb"].get<long>()) / 1024.0 * std::pow(ratio, 1.25);
            const double time_s = prev["cpu_s"].get<double>() * std::pow(ratio, 1.5);
            if (mem_mb > a.memory_limit_mb) {
              row = Json{{"status", "skipped"},
                         {"reason", "predicted " + std::to_string(long(mem_mb)) + " MB > limit " +
                                        std::to_string(long(a.memory_limit_mb)) + " MB"}};
              skip = true;
            } else if (time_s > a.cpu_limit) {
              row = Json{{"status", "skipped"},
                         {"reason", "predicted " + std::to_string(long(time_s)) + " s CPU > limit " +
                                        std::to_string(long(a.cpu_limit)) + " s"}};
              skip = true;
            }
          }
          if (!skip) {
            // Address space: the limit for the step, plus what the loaded mesh and the libraries need.
            const double as_limit_mb = a.memory_limit_mb + 1024 + double(vertices) * 2e-3;
            std::fprintf(stderr, "smoothing_memory: N = %zu, k = %d, %s ...", vertices, k, approach.c_str());
            row = spawn(a, self, level, k, approach, as_limit_mb);
            std::fprintf(stderr, " %s\n", row["status"].get<std::string>().c_str());
          }
        }
        row["approach"] = approach;
        row["rings"] = k;
        row["level"] = level;
        row["vertices"] = vertices;
        row["threads"] = a.threads;
        if (row["status"] == "ok" && row["hwm_growth_kb"].get<long>() >= 0) {
          last[key] = row;
        } else if (row["status"] != "ok" && !stopped.count(key)) {
          stopped[key] = "not tried: " + row["status"].get<std::string>() + " at N = " + std::to_string(vertices);
        }
        rows.push_back(row);
        write_results(rows, a);
      }
    }
  }

  write_results(rows, a);
  std::fprintf(stderr, "smoothing_memory: wrote %s/smoothing_memory.{csv,json,md} and two SVG charts\n", a.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args a = parse(argc, argv);
    if (a.replot) {
      std::ifstream in(std::filesystem::path(a.out) / "smoothing_memory.json");
      if (!in) throw evenmesh::IoError("cannot read " + a.out + "/smoothing_memory.json");
      write_results(Json::parse(in).get<std::vector<Json>>(), a);
      return 0;
    }
    return a.child ? run_child(a) : run_parent(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "smoothing_memory: %s\n", e.what());
    return 1;
  }
}
