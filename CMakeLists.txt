cmake_minimum_required(VERSION 3.25)
project(evenmesh VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Parallel interval-constrained triangle remeshing")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(EVENMESH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(EVENMESH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(EVENMESH_WERROR "Treat compiler warnings as errors" OFF)
set(EVENMESH_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined (empty: none)")

find_package(TBB 2021 CONFIG REQUIRED COMPONENTS tbb)
find_package(embree 3 CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(FastFloat CONFIG REQUIRED)

# Warnings and sanitizers apply to our own targets only, through this interface library.
add_library(evenmesh_build_flags INTERFACE)
target_compile_options(evenmesh_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
if(EVENMESH_WERROR)
  target_compile_options(evenmesh_build_flags INTERFACE -Werror)
endif()
if(EVENMESH_SANITIZE)
  target_compile_options(evenmesh_build_flags INTERFACE -fsanitize=${EVENMESH_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(evenmesh_build_flags INTERFACE -fsanitize=${EVENMESH_SANITIZE})
endif()

include(GNUInstallDirs)
add_subdirectory(engine)
add_subdirectory(tools)
include(cmake/install.cmake)

if(EVENMESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EVENMESH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
