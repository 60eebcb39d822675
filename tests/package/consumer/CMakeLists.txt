# A program that embeds evenmesh the way a user's project would: through the installed package only (no path
# into the evenmesh source tree). Built and run by the test package_find_and_link (tests/package/tests.cmake).
cmake_minimum_required(VERSION 3.25)
project(evenmesh_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(evenmesh 0.1 CONFIG REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE evenmesh::engine)
