# Sources of the io module (included from engine/CMakeLists.txt; paths relative to engine/).
target_sources(evenmesh_engine PRIVATE
  io/atomic_file.cpp
  io/mesh_io.cpp
  io/obj.cpp
  io/off.cpp
  io/ply.cpp
  io/stl.cpp
  io/text_scanner.cpp
  io/xyz.cpp
)
