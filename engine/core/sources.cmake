# The core module: the foundations: ids, errors, progress, parallel helpers, memory.
# Included from engine/CMakeLists.txt; paths relative to engine/.
evenmesh_module(core
  SOURCES
    core/error.cpp
    core/progress.cpp
    core/huge_pages.cpp
    core/process_memory.cpp
)
target_link_libraries(evenmesh_core PUBLIC Eigen3::Eigen TBB::tbb)
