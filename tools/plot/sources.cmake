# Plotting and image output for the figures (SVG charts, PNG renders); sources relative to tools/.
target_sources(evenmesh_cli PRIVATE
  plot/svg_chart.cpp
)
