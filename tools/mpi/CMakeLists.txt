# evenmesh-mpi: one mesh remeshed by several MPI processes (docs/distributed.md). Built when MPI is found
# (Debian: libopenmpi-dev openmpi-bin, which tools/setup.sh installs).
add_library(evenmesh_mpi_partition STATIC slabs.cpp)
target_include_directories(evenmesh_mpi_partition PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evenmesh_mpi_partition PUBLIC evenmesh::engine PRIVATE evenmesh_build_flags)

find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_executable(evenmesh-mpi mpi_main.cpp)
  target_link_libraries(evenmesh-mpi PRIVATE evenmesh_mpi_partition evenmesh_cli MPI::MPI_CXX evenmesh_build_flags)
  message(STATUS "evenmesh-mpi: building it against MPI ${MPI_CXX_VERSION}")
else()
  message(STATUS "evenmesh-mpi: not built (no MPI found; Debian: libopenmpi-dev openmpi-bin)")
endif()
