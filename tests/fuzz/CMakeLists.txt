# libFuzzer harnesses (configure with clang: tools/fuzz.sh). The readers, the soup analysis, building and
# repair are compiled again here with coverage instrumentation and ASan+UBSan, apart from the engine
# library, so that the harnesses need neither Embree nor the remeshing code.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "EVENMESH_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()

set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_library(evenmesh_fuzz_core STATIC
  ${PROJECT_SOURCE_DIR}/engine/core/error.cpp
  ${PROJECT_SOURCE_DIR}/engine/core/huge_pages.cpp
  ${PROJECT_SOURCE_DIR}/engine/mesh/mesh.cpp
  ${PROJECT_SOURCE_DIR}/engine/mesh/build.cpp
  ${PROJECT_SOURCE_DIR}/engine/mesh/repair.cpp
  ${PROJECT_SOURCE_DIR}/engine/mesh/validate.cpp
  ${PROJECT_SOURCE_DIR}/engine/io/atomic_file.cpp
  ${PROJECT_SOURCE_DIR}/engine/io/mesh_io.cpp
  ${PROJECT_SOURCE_DIR}/engine/io/obj.cpp
  ${PROJECT_SOURCE_DIR}/engine/io/off.cpp
  ${PROJECT_SOURCE_DIR}/engine/io/ply.cpp
  ${PROJECT_SOURCE_DIR}/engine/io/stl.cpp
  ${PROJECT_SOURCE_DIR}/engine/io/text_scanner.cpp
)
target_include_directories(evenmesh_fuzz_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(evenmesh_fuzz_core PUBLIC -g ${sanitizers} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(evenmesh_fuzz_core PUBLIC ${sanitizers})
target_link_libraries(evenmesh_fuzz_core PUBLIC Eigen3::Eigen TBB::tbb PRIVATE FastFloat::fast_float)

# evenmesh_fuzzer(<name> <source> [definitions...])
function(evenmesh_fuzzer name source)
  add_executable(${name} ${source})
  target_compile_definitions(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE evenmesh_fuzz_core)
  add_dependencies(fuzzers ${name})
endfunction()

add_custom_target(fuzzers)
evenmesh_fuzzer(fuzz_obj fuzz_read.cpp EVENMESH_FUZZ_FORMAT=kObj)
evenmesh_fuzzer(fuzz_ply fuzz_read.cpp EVENMESH_FUZZ_FORMAT=kPly)
evenmesh_fuzzer(fuzz_off fuzz_read.cpp EVENMESH_FUZZ_FORMAT=kOff)
evenmesh_fuzzer(fuzz_stl fuzz_read.cpp EVENMESH_FUZZ_FORMAT=kStl)
evenmesh_fuzzer(fuzz_soup fuzz_soup.cpp)
