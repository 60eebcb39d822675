# Plotting and image output for the figures (SVG charts, PNG renders): a library of its own, used by the
# CLI's figures, by the benchmarks that draw charts and by the tests. Sources relative to tools/.
add_library(evenmesh_plot STATIC
  plot/colormap.cpp
  plot/image.cpp
  plot/remesh_figures.cpp
  plot/render.cpp
  plot/svg_chart.cpp
)
target_include_directories(evenmesh_plot PUBLIC ${PROJECT_SOURCE_DIR})
# PNG encoding: Debian's libstb ships the stb implementations in libstb.so, so nothing defines
# STB_IMAGE_WRITE_IMPLEMENTATION here (exactly one translation unit may define it). The renderer casts rays
# through the engine's Embree wrapper.
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
target_link_libraries(evenmesh_plot
  PUBLIC evenmesh::engine
  PRIVATE PkgConfig::STB FastFloat::fast_float evenmesh_build_flags)
target_link_libraries(evenmesh_cli PUBLIC evenmesh_plot)
