# Plotting and image output for the figures (SVG charts, PNG renders); sources relative to tools/.
target_sources(evenmesh_cli PRIVATE
  plot/colormap.cpp
  plot/image.cpp
  plot/remesh_figures.cpp
  plot/render.cpp
  plot/svg_chart.cpp
)
# PNG encoding: Debian's libstb ships the stb implementations in libstb.so, so nothing defines
# STB_IMAGE_WRITE_IMPLEMENTATION here (exactly one translation unit may define it). The renderer casts rays through the engine's Embree wrapper.
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
target_link_libraries(evenmesh_cli PRIVATE PkgConfig::STB FastFloat::fast_float)
