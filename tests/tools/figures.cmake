# End-to-end tests of `evenmesh figures` (included from tests/tools/cli.cmake, which defines evenmesh_cli_test,
# EM, DATA and OUT). Small images keep them fast; what they check is that real files come out and that bad
# input is refused with a clear message and exit status 1.
set(FIG ${OUT}/figures)
file(MAKE_DIRECTORY ${FIG})

# figure_file_test(<name> <depends-on test or ""> <file> <png|svg>): the file exists and is a PNG (signature
# bytes) or an SVG document.
function(figure_file_test name depends file kind)
  if(kind STREQUAL "png")
    set(check "test \"$(od -An -tx1 -N8 '${file}' | tr -d ' \\n')\" = 89504e470d0a1a0a")
  else()
    set(check "head -c 200 '${file}' | grep -q '<svg' && tail -c 8 '${file}' | grep -q '</svg>'")
  endif()
  add_test(NAME cli_${name} COMMAND sh -c "${check} || { echo '${file} is not a ${kind} file'; exit 1; }")
  if(depends)
    set_tests_properties(cli_${name} PROPERTIES DEPENDS ${depends})
  endif()
endfunction()

# From the fertility run of cli.cmake (its log and report).
evenmesh_cli_test(figures_progression 0 "wrote .*progression.svg"
                  ${EM} figures progression ${OUT}/fertility.csv --report ${OUT}/fertility.json -o ${FIG}/progression)
set_tests_properties(cli_figures_progression PROPERTIES DEPENDS cli_remesh_meets_the_interval)
figure_file_test(figures_progression_is_svg cli_figures_progression ${FIG}/progression/progression.svg svg)
evenmesh_cli_test(figures_histogram 0 "wrote .*histogram.svg"
                  ${EM} figures histogram ${OUT}/fertility-remeshed.ply --report ${OUT}/fertility.json
                  -o ${FIG}/histogram.svg)
set_tests_properties(cli_figures_histogram PROPERTIES DEPENDS cli_remesh_meets_the_interval)
figure_file_test(figures_histogram_is_svg cli_figures_histogram ${FIG}/histogram.svg svg)

evenmesh_cli_test(figures_render 0 "wrote .*fertility.png"
                  ${EM} figures render ${DATA}/fertility.off -o ${FIG}/fertility.png --size 96x64 --samples 1)
figure_file_test(figures_render_is_png cli_figures_render ${FIG}/fertility.png png)
evenmesh_cli_test(figures_render_side_by_side 0 "wrote .*compare.png"
                  ${EM} figures render ${DATA}/fertility.off ${DATA}/rocker-arm.ply --caption a --caption b
                  -o ${FIG}/compare.png --size 64x48 --samples 1 --view front --shading smooth)
figure_file_test(figures_render_side_by_side_is_png cli_figures_render_side_by_side ${FIG}/compare.png png)
evenmesh_cli_test(figures_dual_lj 0 "Lennard-Jones U from -?[0-9]"
                  ${EM} figures dual-lj ${DATA}/fertility.off -o ${FIG}/dual.png --size 96x64 --samples 1)
figure_file_test(figures_dual_lj_is_png cli_figures_dual_lj ${FIG}/dual.png png)

# Bad input: exit 1 and a message that names the problem.
evenmesh_cli_test(figures_render_missing_mesh 1 "evenmesh: error: .*missing.ply"
                  ${EM} figures render ${DATA}/missing.ply -o ${FIG}/never.png)
evenmesh_cli_test(figures_render_wrong_extension 1 "must end in .png"
                  ${EM} figures render ${DATA}/fertility.off -o ${FIG}/never.jpg)
evenmesh_cli_test(figures_render_bad_size 1 "--size: .10by10. is not WIDTHxHEIGHT"
                  ${EM} figures render ${DATA}/fertility.off -o ${FIG}/never.png --size 10by10)
evenmesh_cli_test(figures_render_bad_view 1 "--view: .sideways. is not of the form"
                  ${EM} figures render ${DATA}/fertility.off -o ${FIG}/never.png --view sideways)
evenmesh_cli_test(figures_render_missing_folder 1 "does not exist"
                  ${EM} figures render ${DATA}/fertility.off -o ${FIG}/no/such/never.png)
evenmesh_cli_test(figures_histogram_needs_interval 1 "the interval is needed"
                  ${EM} figures histogram ${DATA}/fertility.off -o ${FIG}/never.svg)
evenmesh_cli_test(figures_progression_not_a_log 1 "no column .iteration."
                  ${EM} figures progression ${DATA}/README.md -o ${FIG}/never)
evenmesh_cli_test(figures_dual_lj_non_manifold 1 "not a 2-manifold"
                  ${EM} figures dual-lj ${DATA}/beetle.obj -o ${FIG}/never.png)
evenmesh_cli_test(figures_needs_a_mode 2 ""
                  ${EM} figures)
