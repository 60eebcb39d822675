#pragma once
// Facts about the running process that reports include.

#include <chrono>
#include <cstddef>
#include <string>

namespace evenmesh::cli {

/// Peak resident set size of this process so far, in bytes (getrusage).
std::size_t peak_rss_bytes();

/// User plus system CPU time of this process so far, in seconds.
double cpu_seconds();

/// Number of hardware threads.
int hardware_threads();

using Clock = std::chrono::steady_clock;

/// Wall seconds since t0 (for the time_seconds entries of the reports).
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Fails early (before any work) when an output could not be written at the end: throws IoError naming
/// `what` and the path when its folder does not exist. Empty paths (output not asked for) pass.
void check_writable(const std::string& path, const char* what);

}  // namespace evenmesh::cli
