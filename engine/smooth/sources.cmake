# The smooth module: the low-pass filters.
# Included from engine/CMakeLists.txt; paths relative to engine/.
evenmesh_module(smooth
  DEPENDS geometry
  SOURCES
    smooth/tangential.cpp
    smooth/linear.cpp
)

# CHOLMOD (SuiteSparse) is optional: with it the linear smoother gains Smoother::kLinearCholmod (supernodal
# LLT through Eigen's CholmodSupport). Debian 12's libsuitesparse-dev ships no CMake package, so the header
# and library are found directly. EVENMESH_WITH_CHOLMOD=OFF builds without it even when it is installed.
option(EVENMESH_WITH_CHOLMOD "Use CHOLMOD (SuiteSparse) for the linear-system smoother when found" ON)
if(EVENMESH_WITH_CHOLMOD)
  find_path(EVENMESH_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(EVENMESH_CHOLMOD_LIBRARY cholmod)
  find_library(EVENMESH_SUITESPARSECONFIG_LIBRARY suitesparseconfig)
  if(EVENMESH_CHOLMOD_INCLUDE_DIR AND EVENMESH_CHOLMOD_LIBRARY AND EVENMESH_SUITESPARSECONFIG_LIBRARY)
    message(STATUS "evenmesh: CHOLMOD found (${EVENMESH_CHOLMOD_LIBRARY}); Smoother::kLinearCholmod enabled")
    # Only linear.cpp includes the CHOLMOD headers, so the definition and include path stay private.
    target_compile_definitions(evenmesh_smooth PRIVATE EVENMESH_HAVE_CHOLMOD=1)
    target_include_directories(evenmesh_smooth SYSTEM PRIVATE ${EVENMESH_CHOLMOD_INCLUDE_DIR})
    target_link_libraries(evenmesh_smooth PRIVATE ${EVENMESH_CHOLMOD_LIBRARY} ${EVENMESH_SUITESPARSECONFIG_LIBRARY})
  else()
    message(STATUS "evenmesh: CHOLMOD not found; the linear smoother has LDLT and CG only")
  endif()
endif()
