# The io module: readers and writers of OBJ, PLY, OFF, STL and XYZ.
# Included from engine/CMakeLists.txt; paths relative to engine/.
evenmesh_module(io
  DEPENDS mesh
  SOURCES
    io/atomic_file.cpp
    io/mesh_io.cpp
    io/obj.cpp
    io/off.cpp
    io/ply.cpp
    io/stl.cpp
    io/text_scanner.cpp
    io/xyz.cpp
)
target_link_libraries(evenmesh_io PRIVATE FastFloat::fast_float)
