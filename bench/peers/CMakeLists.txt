# Peers of evenmesh, for bench/peers/compare.sh only. Built only on request (`--target cgal_remesh`) and only
# when CGAL is installed (`tools/setup.sh --peers`): the main build and the tests never need it.
find_package(CGAL 5.5 CONFIG QUIET)
if(CGAL_FOUND)
  add_executable(cgal_remesh EXCLUDE_FROM_ALL cgal_remesh.cpp)
  # CGAL's headers are not warning-clean under our flags, so evenmesh_build_flags is not applied here.
  target_link_libraries(cgal_remesh PRIVATE CGAL::CGAL)
  target_compile_definitions(cgal_remesh PRIVATE NDEBUG)
endif()
