# Tests of the command-line tool's code (included from tests/CMakeLists.txt; paths relative to tests/).
# The figure code lives in the evenmesh_plot library (tools/plot/).
evenmesh_add_test(tools_render_test tools/render_test.cpp)
target_link_libraries(tools_render_test PRIVATE evenmesh_plot)
evenmesh_add_test(tools_remesh_figures_test tools/remesh_figures_test.cpp)
target_link_libraries(tools_remesh_figures_test PRIVATE evenmesh_plot)
