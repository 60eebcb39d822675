#include "tools/cli/process_info.h"

#include <unistd.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "engine/core/error.h"

#include <atomic>
#include <filesystem>

#include <sys/resource.h>

#include <thread>

namespace evenmesh::cli {

std::size_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return std::size_t(u.ru_maxrss) * 1024;  // Linux reports KiB
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

int hardware_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n ? int(n) : 1;
}

void check_writable(const std::string& path, const char* what) {
  if (path.empty()) return;
  const std::filesystem::path p(path);
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw IoError(std::string(what) + " " + path + ": folder " + dir.string() + " does not exist");
  // Files are written to a temporary name in that folder and renamed onto the path (engine/io/atomic_file.h):
  // the folder must take new files, and the path must not be a folder.
  if (std::filesystem::is_directory(p, ec))
    throw IoError(std::string(what) + " " + path + " is a folder, not a file name");
  if (access(dir.c_str(), W_OK | X_OK) != 0)
    throw IoError(std::string(what) + " " + path + ": folder " + dir.string() + " is not writable");
}

namespace {
std::atomic<bool> g_huge_pages{false};
}  // namespace

bool huge_pages_for_large_blocks() { return g_huge_pages.load(std::memory_order_relaxed); }

void heap_for_speed() {
  g_huge_pages.store(false, std::memory_order_relaxed);
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, -1);
#endif
}

void heap_for_memory() {
  g_huge_pages.store(true, std::memory_order_relaxed);
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, int(kHugePageAdviceBytes));
  mallopt(M_TRIM_THRESHOLD, 128 << 10);  // glibc's default
#endif
}

}  // namespace evenmesh::cli
