#include "engine/core/process_memory.h"

#include <cstdio>
#include <unistd.h>

namespace evenmesh {

std::size_t resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long size_pages = 0, resident_pages = 0;
  const int read = std::fscanf(f, "%lu %lu", &size_pages, &resident_pages);
  std::fclose(f);
  if (read != 2) return 0;
  const long page = sysconf(_SC_PAGESIZE);
  return page > 0 ? std::size_t(resident_pages) * std::size_t(page) : 0;
}

}  // namespace evenmesh
