#pragma once
// Terminal-side helpers of the command-line tool: the progress line and Ctrl-C handling.

#include "engine/core/progress.h"

#include <limits>
#include <string>

namespace evenmesh::cli {

/// Installs a SIGINT/SIGTERM handler that only sets a flag; interrupted() reads it. The remesher's progress
/// callback returns false once it is set, so an interrupted run stops cleanly and writes nothing. A second
/// signal ends the process at once (the default action), and so does the first one if the run has not
/// stopped 5 seconds later (a stage that does not report for a long time).
void install_interrupt_handler();
bool interrupted();

/// Prints progress to stderr: one self-overwriting line on a terminal, a line every few seconds otherwise.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet);
  ~ProgressPrinter();
  /// The callback to hand to the engine (returns false on interruption).
  bool operator()(const ProgressEvent& event);
  /// Ends the progress line (before other output).
  void finish();

 private:
  /// Warns once, as the post-processing starts, when the kept iteration left many edges outside.
  void note_far_from_interval(const ProgressEvent& event);

  bool quiet_;
  bool tty_;
  bool open_line_ = false;
  bool post_seen_ = false;
  // The iterations' shares of edges outside (about 3 edges per vertex), as their milestone reports give
  // them: the least, and whether the last iteration reported had it (the run was still gaining when its
  // iterations ran out).
  double least_bad_share_ = std::numeric_limits<double>::infinity();
  bool last_was_fewest_ = false;
  double last_print_ = -1e9;
  double start_;
};

}  // namespace evenmesh::cli
