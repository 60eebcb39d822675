#pragma once
// Facts about the running process that reports include.

#include <cstddef>

namespace evenmesh::cli {

/// Peak resident set size of this process so far, in bytes (getrusage).
std::size_t peak_rss_bytes();

/// User plus system CPU time of this process so far, in seconds.
double cpu_seconds();

/// Number of hardware threads.
int hardware_threads();

}  // namespace evenmesh::cli
