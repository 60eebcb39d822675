add_executable(evenmesh evenmesh_main.cpp)
target_link_libraries(evenmesh PRIVATE evenmesh::engine CLI11::CLI11 nlohmann_json::nlohmann_json evenmesh_build_flags)
