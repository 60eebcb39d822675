#include "tools/cli/app.h"

#include <malloc.h>

int main(int argc, char** argv) {
  // The remesher allocates and frees arrays of tens of megabytes every iteration. By default glibc maps
  // such blocks fresh each time, and first-touch page faults then cost more than the work on them. Serving
  // them from the heap and not trimming it keeps the pages; the peak resident size is unchanged.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, -1);
  return evenmesh::cli::run_cli(argc, argv);
}
