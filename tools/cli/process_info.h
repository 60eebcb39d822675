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

/// The heap policy of this process (glibc malloc; elsewhere these do nothing). main() starts with
/// heap_for_speed(): large blocks come from the heap and freed pages are kept, because on meshes of a few
/// hundred thousand faces the first-touch page faults of freshly mapped blocks cost more than the work on
/// them. A command about to remesh a large mesh switches to heap_for_memory(): blocks of 4 MB and more are
/// mapped on their own and returned when freed, so that freed arrays do not stay resident behind smaller
/// ones. That lowers the peak of a large run for some of its time; the huge pages below win back most of
/// the page faults the fresh mappings cost (bench/README.md, "Large models").
void heap_for_speed();
void heap_for_memory();
/// Whether heap_for_memory() is in force: the executable's operator new then advises transparent huge
/// pages for blocks of kHugePageAdviceBytes and more (which are mapped fresh, see above).
bool huge_pages_for_large_blocks();
inline constexpr std::size_t kHugePageAdviceBytes = std::size_t{4} << 20;

/// Number of hardware threads.
int hardware_threads();

using Clock = std::chrono::steady_clock;

/// Wall seconds since t0 (for the time_seconds entries of the reports).
inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Fails early (before any work) when an output could not be written at the end: throws IoError naming
/// `what` and the path when its folder does not exist. Empty paths (output not asked for) pass.
void check_writable(const std::string& path, const char* what);

}  // namespace evenmesh::cli
