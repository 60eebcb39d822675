# evenmesh-mpi (tools/mpi; included from tests/CMakeLists.txt). The partition is tested without MPI; the
# whole tool runs under mpirun on 2 ranks (oversubscribed: CI has 2 cores) when it was built and mpirun is
# there.
evenmesh_add_test(mpi_slabs_test mpi/slabs_test.cpp)
target_link_libraries(mpi_slabs_test PRIVATE evenmesh_mpi_partition)

find_program(EVENMESH_MPIRUN NAMES mpirun mpiexec)
if(TARGET evenmesh-mpi AND EVENMESH_MPIRUN)
  add_test(NAME mpi_two_ranks_conform
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/two_ranks.sh ${EVENMESH_MPIRUN} $<TARGET_FILE:evenmesh-mpi>
                   $<TARGET_FILE:evenmesh> ${PROJECT_SOURCE_DIR}/data/fertility.off ${CMAKE_CURRENT_BINARY_DIR}/mpi_out)
  set_tests_properties(mpi_two_ranks_conform PROPERTIES TIMEOUT 300)
  add_test(NAME mpi_bad_input_is_named
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/bad_input.sh ${EVENMESH_MPIRUN} $<TARGET_FILE:evenmesh-mpi>
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi_bad)
  set_tests_properties(mpi_bad_input_is_named PROPERTIES TIMEOUT 120)
endif()
