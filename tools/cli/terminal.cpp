#include "tools/cli/terminal.h"

#include "tools/cli/commands.h"

#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>

namespace evenmesh::cli {
namespace {

std::atomic<bool> g_interrupted{false};  // process-wide state, owned by the tool, not the engine

/// The time the run has to reach a progress report after the first signal before the process ends anyway:
/// a stage without reports (the linear smoother's LDLT factorisation on a large mesh) must not make a
/// single SIGTERM, as `timeout` or a batch system sends it, go unanswered.
constexpr long kGraceMicroseconds = 500'000;

/// Ends the process at once with the interrupted status (write and _exit are async-signal-safe).
[[noreturn]] void end_interrupted() {
  static const char message[] = "\nevenmesh: interrupted; no file was left half-written\n";
  [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, message, sizeof message - 1);
  _exit(kExitInterrupted);
}

/// The grace period is over.
extern "C" void on_grace_over(int) { end_interrupted(); }

// The first SIGINT / SIGTERM asks the run to stop at the next progress report (a clean exit, no output
// written) and arms an alarm of kGraceMicroseconds; a second one, or the alarm, ends the process at once, with
// the same status 130. The output files are written to a temporary name and renamed when complete
// (engine/io/atomic_file.h), so an ended process leaves no half-written file under the output's name.
// signal and setitimer are plain system calls, safe in a signal handler.
extern "C" void on_signal(int) {
  if (g_interrupted.exchange(true)) end_interrupted();
  std::signal(SIGALRM, on_grace_over);
  itimerval grace{};
  grace.it_value.tv_usec = kGraceMicroseconds;
  setitimer(ITIMER_REAL, &grace, nullptr);
}

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void install_interrupt_handler() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupted() { return g_interrupted.load(); }

ProgressPrinter::ProgressPrinter(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0), start_(now_seconds()) {}

ProgressPrinter::~ProgressPrinter() { finish(); }

bool ProgressPrinter::operator()(const ProgressEvent& e) {
  if (interrupted()) return false;
  if (quiet_) return true;
  note_far_from_interval(e);
  const double t = now_seconds();
  const bool milestone = !e.in_progress && (e.stage == Stage::kIteration || e.stage == Stage::kPostConstrained ||
                                            e.stage == Stage::kPostFree || e.stage == Stage::kDone);
  // A log gets the milestones at most every 5 s, and a heartbeat from inside a long stage (the
  // post-processing of a mesh far from the interval takes minutes) every 30 s, so that it shows work goes on.
  if (!tty_ && e.stage != Stage::kDone && (milestone ? t - last_print_ < 5.0 : t - last_print_ < 30.0))
    return true;
  if (tty_ && t - last_print_ < 0.1 && !milestone) return true;
  last_print_ = t;
  char line[200];
  if (e.iteration > 0) {
    std::snprintf(line, sizeof line, "[%6.1fs] iteration %d/%d  %-10s vertices %zu  out-of-interval %zu", t - start_,
                  e.iteration, e.iterations, std::string(stage_name(e.stage)).c_str(), e.vertices, e.bad_edges);
  } else {
    char round[40] = "";
    if (e.round > 0) std::snprintf(round, sizeof round, " before round %d", e.round);
    std::snprintf(line, sizeof line, "[%6.1fs] %-16s vertices %zu  out-of-interval %zu%s", t - start_,
                  std::string(stage_name(e.stage)).c_str(), e.vertices, e.bad_edges,
                  !e.in_progress ? "" : e.round > 0 ? round : " at its start, running");
  }
  if (tty_) {
    std::fprintf(stderr, "\r%-90s", line);
    open_line_ = true;
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
  return true;
}

// The post-processing fixes the edges the iterations left outside one neighbourhood at a time, for the few
// a converged run leaves (the cheese at L = 1 % with the default 100 iterations: about 10 % of its edges).
// With too few iterations for the input's refinement it gets most of the mesh and takes long (the cheese
// with -n 5: 131 s against 5 s; bench/README.md, "Too few iterations"). The iterations now go on past -n
// while the mesh refines (--max-extra-iterations), so this shows when those are off or used up. A triangle
// mesh has about 3 edges per vertex.
void ProgressPrinter::note_far_from_interval(const ProgressEvent& e) {
  if (e.stage == Stage::kIteration && !e.in_progress) {
    const double share = double(e.bad_edges) / std::max(1.0, 3.0 * double(e.vertices));
    last_was_fewest_ = share <= least_bad_share_;
    if (last_was_fewest_) least_bad_share_ = share;
    return;
  }
  if (post_seen_ || e.iteration > 0 || (e.stage != Stage::kPostConstrained && e.stage != Stage::kEnforce)) return;
  post_seen_ = true;
  // Only a run still gaining at its last iteration would get closer with more of them; one that stalled
  // earlier (the cheese at L = 3 % with --on-divergence stop: best at iteration 84 of 100, 26 % outside)
  // would not.
  // Nor would one that backed off to relaxation: its iterations did not settle on the input.
  if (!last_was_fewest_ || e.backed_off) return;
  const double edges = 3.0 * double(e.vertices);
  if (edges <= 0 || double(e.bad_edges) < 0.25 * edges) return;
  finish();
  std::fprintf(stderr,
               "evenmesh: note: the kept iteration leaves %zu edges outside the interval (about %.0f %% of them); "
               "the post-processing, made for a few, will be slow: more iterations (-n) get there sooner\n",
               e.bad_edges, std::min(100.0, 100.0 * double(e.bad_edges) / edges));
}

void ProgressPrinter::finish() {
  if (open_line_) {
    std::fprintf(stderr, "\n");
    open_line_ = false;
  }
}

}  // namespace evenmesh::cli
