# End-to-end tests of the `evenmesh` command: exit statuses, messages, files (included from tests/CMakeLists.txt).
set(EM $<TARGET_FILE:evenmesh>)
set(DATA ${PROJECT_SOURCE_DIR}/data)
set(OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
file(MAKE_DIRECTORY ${OUT})

# evenmesh_cli_test(<name> <expected exit status> <extended regex the output must match, or ""> <command...>)
# Both the status and the output are checked (CTest's PASS_REGULAR_EXPRESSION would ignore the status).
function(evenmesh_cli_test name status regex)
  add_test(NAME cli_${name}
           COMMAND sh -c "\"$0\" \"$@\" > ${OUT}/${name}.log 2>&1; s=$?; cat ${OUT}/${name}.log; \
test $s -eq ${status} || { echo \"exit status $s, expected ${status}\"; exit 1; }; \
grep -qE -- '${regex}' ${OUT}/${name}.log || { echo 'output does not match: ${regex}'; exit 1; }"
                   ${ARGN})
  set_tests_properties(cli_${name} PROPERTIES TIMEOUT 300)
endfunction()

evenmesh_cli_test(info_beetle_is_reported 0 "NOT a 2-manifold.*47 non-manifold edges"
                  ${EM} info ${DATA}/beetle.obj)
evenmesh_cli_test(info_json_bunny 0 "\"boundary_loops\": 5"
                  ${EM} info --json ${DATA}/bunny.ply)
evenmesh_cli_test(info_missing_file 1 "evenmesh: error: .*missing.ply"
                  ${EM} info ${DATA}/missing.ply)
evenmesh_cli_test(remesh_refuses_nonpositive_emin 1 "--emin must be > 0"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/never.ply --emin 0 --emax 1)
evenmesh_cli_test(remesh_refuses_reversed_interval 1 "--emax must be greater than --emin"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/never.ply --emin 2 --emax 1)
evenmesh_cli_test(remesh_refuses_missing_folder 1 "does not exist"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/no/such/dir/out.ply --emin 2 --emax 3)
# An output path that is a folder is refused before any work.
file(MAKE_DIRECTORY ${OUT}/folder.ply)
evenmesh_cli_test(remesh_refuses_a_folder_as_output 1 "is a folder, not a file name"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/folder.ply --emin 2 --emax 3)
evenmesh_cli_test(remesh_refuses_unknown_format 1 "out.xyz"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/out.xyz --emin 2 --emax 3)
evenmesh_cli_test(remesh_refuses_non_manifold_input 1 "not a 2-manifold.*--repair"
                  ${EM} remesh ${DATA}/beetle.obj -o ${OUT}/beetle.ply --emin 0.02 --emax 0.03)
# --repair: the beetle's 47 non-manifold edges are cut into sheets, the components too small for the
# interval are dropped, and every edge ends inside (status 0; bench/README.md, "Repair").
evenmesh_cli_test(remesh_repairs_the_beetle 0
                  "repair: .*47 non-manifold edges cut.*components too small for the interval dropped"
                  ${EM} remesh ${DATA}/beetle.obj -o ${OUT}/beetle-remeshed.ply --repair --relative-to bbox-diagonal
                  --emin 0.008 --emax 0.012 --report ${OUT}/beetle-remeshed.json)
# The output of that run is a 2-manifold, and its report holds the repairs.
evenmesh_cli_test(remesh_repaired_beetle_is_manifold 0 "euler characteristic"
                  ${EM} info ${OUT}/beetle-remeshed.ply)
set_tests_properties(cli_remesh_repaired_beetle_is_manifold PROPERTIES DEPENDS cli_remesh_repairs_the_beetle)
add_test(NAME cli_remesh_report_has_repairs
         COMMAND sh -c "grep -A3 '\"cut_edges\"' ${OUT}/beetle-remeshed.json | grep -q '\"count\": 47'")
set_tests_properties(cli_remesh_report_has_repairs PROPERTIES DEPENDS cli_remesh_repairs_the_beetle)
# There the careful post-processing (crossings put back, attempts that gain nothing taken back) leaves 4
# edges outside, and the plain one, run again from the same mesh, none: its result is kept, and said so.
add_test(NAME cli_remesh_beetle_keeps_the_plain_post_process
         COMMAND sh -c "grep -q '\"plain_post_process\": true' ${OUT}/beetle-remeshed.json")
set_tests_properties(cli_remesh_beetle_keeps_the_plain_post_process PROPERTIES DEPENDS cli_remesh_repairs_the_beetle)
# A whole-model run (10 s here, minutes on CI's machines): in the model tier (tools/test.sh --models), with
# the two that read its output. The repair alone is checked in the default suite (cli_repair_*, and the Python
# module's test_repair_drops_what_the_cli_drops).
set_tests_properties(cli_remesh_repairs_the_beetle cli_remesh_repaired_beetle_is_manifold
                     cli_remesh_report_has_repairs cli_remesh_beetle_keeps_the_plain_post_process
                     PROPERTIES LABELS model)
# `repair` writes the repaired input alone; `info --repair` describes it as remesh would see it.
evenmesh_cli_test(repair_writes_a_manifold 0 "wrote .*beetle-repaired.ply"
                  ${EM} repair ${DATA}/beetle.obj -o ${OUT}/beetle-repaired.ply --report ${OUT}/beetle-repaired.json)
evenmesh_cli_test(repair_output_is_manifold 0 "euler characteristic"
                  ${EM} info ${OUT}/beetle-repaired.ply)
set_tests_properties(cli_repair_output_is_manifold PROPERTIES DEPENDS cli_repair_writes_a_manifold)
# With an interval, `repair` drops what remesh --repair drops: the fins and pockets too small for it (the
# input's 2,053 faces less theirs); --keep-narrow-components keeps all 2,053.
evenmesh_cli_test(repair_drops_components_too_small_for_the_interval 0
                  "wrote .*beetle-narrow.ply \\([0-9]+ vertices, 20[0-4][0-9] triangles"
                  ${EM} repair ${DATA}/beetle.obj -o ${OUT}/beetle-narrow.ply --relative-to bbox-diagonal
                  --emin 0.008 --emax 0.012)
evenmesh_cli_test(repair_keeps_narrow_components_when_asked 0 "wrote .*beetle-kept.ply \\([0-9]+ vertices, 2053 triangles"
                  ${EM} repair ${DATA}/beetle.obj -o ${OUT}/beetle-kept.ply --relative-to bbox-diagonal
                  --emin 0.008 --emax 0.012 --keep-narrow-components)
evenmesh_cli_test(repair_refuses_a_reversed_interval 1 "--emax must be greater than --emin"
                  ${EM} repair ${DATA}/beetle.obj -o ${OUT}/never.ply --emin 0.02 --emax 0.01)
evenmesh_cli_test(info_repair_describes_the_repaired_mesh 0 "repaired first .*47 non-manifold edges cut"
                  ${EM} info ${DATA}/beetle.obj --repair)
evenmesh_cli_test(repair_refuses_unknown_output_format 1 "out.xyz"
                  ${EM} repair ${DATA}/beetle.obj -o ${OUT}/out.xyz)
evenmesh_cli_test(remesh_refuses_absurd_output_size 1 "would give about"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/huge.ply --emin 0.0001 --emax 0.00015)
# The free mode's offset bound is a distance: a negative one is refused before any work.
evenmesh_cli_test(remesh_refuses_a_negative_free_offset 2 "--free-max-offset: Value -1 not in range"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/never.ply --emin 1 --emax 2 --free-max-offset -1)
evenmesh_cli_test(remesh_usage_error 2 ""
                  ${EM} remesh ${DATA}/fertility.off --emin 1 --emax 2)
# Nothing to fix the edges with: the run finishes with edges outside and says so (exit 3), listing them.
evenmesh_cli_test(remesh_reports_out_of_interval_edges 3 "edges are outside"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/raw.ply --emin 3 --emax 3.5 -n 0
                  --no-postprocess --no-enforce --report ${OUT}/raw.json)
evenmesh_cli_test(remesh_meets_the_interval 0 "wrote .*fertility-remeshed.ply"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/fertility-remeshed.ply --relative-to bbox-diagonal
                  --emin 0.008 --emax 0.012 -n 20 --report ${OUT}/fertility.json --log ${OUT}/fertility.csv)
# The report and log of the run above: documented keys are present.
add_test(NAME cli_report_has_documented_keys
         COMMAND sh -c "for k in contract_met o_iter o_cpp o_enforce o_final hausdorff_relative valence6_percent peak_rss_bytes time_seconds out_of_interval_edges self_intersections created area area_ratio; do grep -q \"\\\"$k\\\"\" ${OUT}/fertility.json || { echo missing $k; exit 1; }; done; head -1 ${OUT}/fertility.csv | grep -q '^iteration,vertices,faces,mean,std'")
set_tests_properties(cli_report_has_documented_keys PROPERTIES DEPENDS cli_remesh_meets_the_interval)
# `evaluate` scores the output of the run above against its input with the same interval: it must agree
# with remesh that every edge is inside.
evenmesh_cli_test(evaluate_agrees_with_remesh 0 "inside the interval +[0-9]+ of [0-9]+ edges \\(100\\.000%\\); 0 short, 0 long"
                  ${EM} evaluate ${OUT}/fertility-remeshed.ply --reference ${DATA}/fertility.off
                  --relative-to bbox-diagonal --emin 0.008 --emax 0.012 --distance-samples 20000)
set_tests_properties(cli_evaluate_agrees_with_remesh PROPERTIES DEPENDS cli_remesh_meets_the_interval)
# A mesh scored against itself has its own topology (JSON on stdout).
evenmesh_cli_test(evaluate_json_self 0 "\"same_topology\": true"
                  ${EM} evaluate ${DATA}/fertility.off --reference ${DATA}/fertility.off --relative-to mean-edge
                  --emin 0.5 --emax 2 --distance-samples 5000 --json)
# Self-intersections: none in fertility, so none created against itself.
evenmesh_cli_test(evaluate_counts_self_intersections 0 "self-intersections +0 \\(reference 0, created 0;"
                  ${EM} evaluate ${DATA}/fertility.off --reference ${DATA}/fertility.off --relative-to mean-edge
                  --emin 0.5 --emax 2 --distance-samples 5000)
# --listed-intersections: the camel's input crosses itself in 5 pairs; the first two are listed, with a place.
evenmesh_cli_test(evaluate_lists_intersecting_pairs 0 "\"at\": \\["
                  ${EM} evaluate ${DATA}/camelhead.off --reference ${DATA}/camelhead.off --relative-to bbox-diagonal
                  --emin 0.008 --emax 0.012 --distance-samples 5000 --listed-intersections 2 --json)
# The same in the JSON: the area ratio of a mesh to itself is 1.
evenmesh_cli_test(evaluate_json_area_ratio 0 "\"area_ratio\": 1\\.0"
                  ${EM} evaluate ${DATA}/fertility.off --reference ${DATA}/fertility.off --relative-to mean-edge
                  --emin 0.5 --emax 2 --distance-samples 5000 --json)
evenmesh_cli_test(evaluate_reports_non_manifold_mesh 1 "beetle.obj is not a 2-manifold"
                  ${EM} evaluate ${DATA}/beetle.obj --reference ${DATA}/fertility.off --emin 1 --emax 2)

# `dual`: the dual polygon mesh, its Lennard-Jones potential and atoms (docs/dual.md).
evenmesh_cli_test(dual_bunny_writes_mesh_report_and_atoms 0 "wrote .*bunny-dual.ply, atoms .*bunny-dual.xyz, report"
                  ${EM} dual ${DATA}/bunny.ply -o ${OUT}/bunny-dual.ply --lj --report ${OUT}/bunny-dual.json
                  --xyz ${OUT}/bunny-dual.xyz -t 2)
# The files of the run above: documented report keys, the potential as a PLY vertex property, an XYZ file
# whose count line matches its atom lines.
add_test(NAME cli_dual_outputs_have_documented_keys
         COMMAND sh -c "for k in faces_by_size pentagons hexagons heptagons other_faces hexagon_percent bonds bond_length bond_length_scaled scale factor reference_mean_edge lj epsilon sigma cutoff_length pairs min max mean ply_property options placement boundary time_seconds; do grep -q \"\\\"$k\\\"\" ${OUT}/bunny-dual.json || { echo missing $k; exit 1; }; done; \
head -c 400 ${OUT}/bunny-dual.ply | grep -q 'property float lj_potential' || { echo no lj_potential property; exit 1; }; \
n=$(head -1 ${OUT}/bunny-dual.xyz); test $(wc -l < ${OUT}/bunny-dual.xyz) -eq $((n + 2)) || { echo bad xyz line count; exit 1; }; \
sed -n 3p ${OUT}/bunny-dual.xyz | grep -qE '^C -?[0-9]' || { echo bad xyz atom line; exit 1; }")
set_tests_properties(cli_dual_outputs_have_documented_keys PROPERTIES DEPENDS cli_dual_bunny_writes_mesh_report_and_atoms)
evenmesh_cli_test(dual_closed_circumcenter_obj 0 "boundary close.*hexagons"
                  ${EM} dual ${DATA}/camelhead.off -o ${OUT}/camelhead-dual.obj --placement circumcenter --boundary close)
# A genus-1 closed mesh: the same length scale whether the reference is implicit or named.
evenmesh_cli_test(dual_scale_reference_is_the_input_by_default 0 "length scale x187\\.50"
                  ${EM} dual ${DATA}/rocker-arm.ply -o ${OUT}/rocker-dual.ply --lj --scale-reference ${DATA}/rocker-arm.ply)
evenmesh_cli_test(dual_bad_placement_is_a_usage_error 2 "placement"
                  ${EM} dual ${DATA}/bunny.ply -o ${OUT}/never.ply --placement incenter)
evenmesh_cli_test(dual_lj_parameter_needs_lj 2 "requires --lj"
                  ${EM} dual ${DATA}/bunny.ply -o ${OUT}/never.ply --sigma 1)
evenmesh_cli_test(dual_refuses_bad_sigma 1 "sigma must be"
                  ${EM} dual ${DATA}/bunny.ply -o ${OUT}/never.ply --lj --sigma -1)
evenmesh_cli_test(dual_refuses_stl_output 1 "STL holds only triangles"
                  ${EM} dual ${DATA}/bunny.ply -o ${OUT}/never.stl)
evenmesh_cli_test(dual_refuses_non_manifold_input 1 "not a 2-manifold"
                  ${EM} dual ${DATA}/beetle.obj -o ${OUT}/never.ply)
evenmesh_cli_test(dual_scale_excludes_scale_reference 2 "excludes"
                  ${EM} dual ${DATA}/bunny.ply -o ${OUT}/never.ply --lj --scale 2 --scale-reference ${DATA}/bunny.ply)

# `evenmesh figures` (its own file, so the figure tests stay together).
include(${CMAKE_CURRENT_LIST_DIR}/figures.cmake)
# The linear-system smoother of docs/method.md §2.3 runs the whole pipeline (k = 1 keeps the LDL^T factor small).
evenmesh_cli_test(remesh_linear_smoother 0 "out-of-interval edges: .* 0 final"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/fertility-linear.ply --relative-to mean-edge
                  --emin 0.8 --emax 1.2 -n 3 -k 1 --smoother linear-ldlt)
evenmesh_cli_test(remesh_unknown_smoother 2 "--smoother"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/never.ply --emin 1 --emax 2 --smoother gauss-seidel)
# The demo's job (tools/demo.sh) on the bundled bunny: its five holes need boundary chains respaced by the
# interval enforcement before every edge is inside.
evenmesh_cli_test(remesh_bundled_bunny_meets_the_interval 0 "0 final"
                  ${EM} remesh ${DATA}/bunny.ply -o ${OUT}/bunny-remeshed.ply --relative-to bbox-diagonal
                  --emin 0.008 --emax 0.012)
# More threads than cores: the run uses them (oversubscribed) without a word on stderr (TBB capped such an
# arena at the cores and printed a warning), says so in its report, and gives the same mesh as one thread.
evenmesh_cli_test(remesh_more_threads_than_cores_gives_the_same_mesh 0 "^identical .threads.: 9$"
                  sh -c "\"$1\" remesh \"$2\" -o \"$3/threads-1.ply\" --relative-to bbox-diagonal --emin 0.016 \
--emax 0.024 -n 20 -q -t 1 && \"$1\" remesh \"$2\" -o \"$3/threads-9.ply\" --relative-to bbox-diagonal \
--emin 0.016 --emax 0.024 -n 20 -q -t 9 --report \"$3/threads-9.json\" 2> \"$3/threads-9.err\" && \
test ! -s \"$3/threads-9.err\" && cmp \"$3/threads-1.ply\" \"$3/threads-9.ply\" && printf 'identical ' && \
grep -o '.threads.: [0-9]*' \"$3/threads-9.json\""
                  sh ${EM} ${DATA}/fertility.off ${OUT})
# The scaling study: identical outputs across thread counts, and the pairs of each round.
evenmesh_cli_test(scaling_pairs_rounds 0 "2 threads: speed-up median [0-9.]+x \\(.*2 pairs\\)"
                  ${EM} scaling ${DATA}/fertility.off -o ${OUT}/scaling.csv --threads 1,2 --repeat 2 -n 2
                  --relative-to mean-edge --emin 1.5 --emax 2.5)

# Coordinates of 1e300 overflow every length: refused with the coordinates named, before any estimate.
file(WRITE ${OUT}/huge.obj "v 0 0 0\nv 1e300 0 0\nv 0 1e300 0\nf 1 2 3\n")
evenmesh_cli_test(remesh_refuses_coordinates_too_large 1 "coordinates up to 1e\\+300 in absolute value are too large"
                  ${EM} remesh ${OUT}/huge.obj -o ${OUT}/never.ply --emin 0.01 --emax 0.02 --relative-to bbox-diagonal)
# `--open-wedges`: fandisk has one crease that leaves a corner at 19° from another; it is opened.
evenmesh_cli_test(remesh_opens_narrow_wedges 0 "opened 1 narrow wedges between creases"
                  ${EM} remesh ${DATA}/fandisk.ply -o ${OUT}/fandisk-wedges.ply --relative-to bbox-diagonal
                  --emin 0.008 --emax 0.012 -n 20 --feature-angle 60 --open-wedges)
# The enforcement's crossing guard never costs the interval: on camelhead at 1 % with creases the guarded
# passes leave 4 edges outside, and the chain runs again without the guard (docs/method.md, "Fidelity to
# the input").
evenmesh_cli_test(remesh_crossing_guard_keeps_the_interval 0 "wrote .*camelhead-creases.ply"
                  ${EM} remesh ${DATA}/camelhead.off -o ${OUT}/camelhead-creases.ply --relative-to bbox-diagonal
                  --emin 0.008 --emax 0.012 --feature-angle 60)
# Creases are detected by default: the plain 12-triangle cube keeps its 12 edges and 8 corners. A scan's
# sharp folds of noise are not kept (the bunny at L = 1 %: all in short or rough pieces), and said so.
evenmesh_cli_test(remesh_detects_creases_by_default 0 "kept 12 feature edges of the input as curves, with 8 corners"
                  ${EM} remesh ${CMAKE_CURRENT_SOURCE_DIR}/tools/cube.off -o ${OUT}/cube-detected.ply --emin 0.08
                  --emax 0.12 -n 20)
evenmesh_cli_test(remesh_says_which_sharp_edges_it_drops 0
                  "[0-9]+ sharp edges were not kept as creases: [0-9]+ in pieces shorter than 10·emax or zigzags, [1-9][0-9]* with rough flanks"
                  ${EM} remesh ${DATA}/bunny.ply -o ${OUT}/bunny-noise.ply --relative-to bbox-diagonal --emin 0.004
                  --emax 0.006 -n 10)
# User-given features (docs/method.md, "Features"): an OBJ's `l` lines are feature edges; a --features file
# that names no edge, or a bad index, is refused with its file and line.
evenmesh_cli_test(remesh_obj_lines_are_features 0 "kept 12 feature edges of the input as curves, with 8 corners"
                  ${EM} remesh ${DATA}/cube-features.obj -o ${OUT}/cube-features.ply --emin 0.08 --emax 0.12 -n 20)
evenmesh_cli_test(remesh_features_file_not_an_edge 1 "cube-not-an-edge.txt: feature edge 1 3 is not an edge"
                  ${EM} remesh ${DATA}/cube-features.obj -o ${OUT}/never.ply --emin 0.08 --emax 0.12
                  --features ${CMAKE_CURRENT_SOURCE_DIR}/tools/cube-not-an-edge.txt)
evenmesh_cli_test(remesh_features_file_bad_index 1 "cube-bad-index.txt:2: invalid vertex index .x."
                  ${EM} remesh ${DATA}/cube-features.obj -o ${OUT}/never.ply --emin 0.08 --emax 0.12
                  --features ${CMAKE_CURRENT_SOURCE_DIR}/tools/cube-bad-index.txt)
# `evaluate --feature-angle`: the cube's 12 edges are creases of its own (8 corners, all kept), and those of
# the remeshed cube above (user-given features) cover the input's whole crease length.
evenmesh_cli_test(evaluate_features_self 0 "\"kept\": 8"
                  ${EM} evaluate ${DATA}/cube-features.obj --reference ${DATA}/cube-features.obj --emin 0.04
                  --emax 0.06 --feature-angle 60 --distance-samples 2000 --json)
evenmesh_cli_test(evaluate_features_cover_the_input 0 "creases covered +100\\.000% of the reference.s"
                  ${EM} evaluate ${OUT}/cube-features.ply --reference ${DATA}/cube-features.obj --emin 0.08
                  --emax 0.12 --feature-angle 60 --distance-samples 5000)
set_tests_properties(cli_evaluate_features_cover_the_input PROPERTIES DEPENDS cli_remesh_obj_lines_are_features)
evenmesh_cli_test(evaluate_refuses_bad_feature_angle 1 "--feature-angle must be in"
                  ${EM} evaluate ${DATA}/cube-features.obj --reference ${DATA}/cube-features.obj --emin 0.04
                  --emax 0.06 --feature-angle 180)

# --write-features: the output's feature edges go into its PLY `edge` element, and a PLY input's `edge`
# element gives features (the remeshed cube, remeshed again, still has its 8 corners); OFF cannot hold them.
evenmesh_cli_test(remesh_writes_features_to_ply 0 "kept 12 feature edges of the input as curves, with 8 corners"
                  ${EM} remesh ${DATA}/cube-features.obj -o ${OUT}/cube-written.ply --emin 0.08 --emax 0.12 -n 20
                  --write-features)
evenmesh_cli_test(remesh_reads_ply_edge_element 0 "kept [0-9]{3} feature edges of the input as curves, with 8 corners.* cover 100.0%"
                  ${EM} remesh ${OUT}/cube-written.ply -o ${OUT}/cube-rewritten.obj --emin 0.08 --emax 0.12 -n 20
                  --write-features)
set_tests_properties(cli_remesh_reads_ply_edge_element PROPERTIES DEPENDS cli_remesh_writes_features_to_ply)
evenmesh_cli_test(remesh_write_features_refuses_off 1 "--write-features: OFF cannot hold feature edges"
                  ${EM} remesh ${DATA}/cube-features.obj -o ${OUT}/never.off --emin 0.08 --emax 0.12 --write-features)

# SIGTERM stops a long run with status 130 and no output file; the linear smoother's LDLT factorisation
# reports no progress, so this also exercises the half-second grace period when the signal lands in it.
add_test(NAME cli_remesh_sigterm_stops_with_130
         COMMAND sh -c "rm -f ${OUT}/sigterm.ply; \"$0\" remesh ${DATA}/fertility.off -o ${OUT}/sigterm.ply --relative-to mean-edge \
--emin 0.4 --emax 0.6 -n 1000 --smoother linear-ldlt -k 3 2> ${OUT}/sigterm.log & pid=$!; sleep 2; kill -TERM $pid; wait $pid; s=$?; \
cat ${OUT}/sigterm.log; test $s -eq 130 || { echo exit status $s, expected 130; exit 1; }; \
test ! -e ${OUT}/sigterm.ply || { echo output written; exit 1; }" ${EM})

# Parameter errors name the limit and the value, as the interval errors do.
evenmesh_cli_test(remesh_rings_limit_is_named 2 "--rings: must be between 1 and 10, got 11"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/never.ply --emin 1 --emax 2 -k 11)
evenmesh_cli_test(remesh_negative_iterations_are_named 2 "--iterations: must be >= 0, got -1"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/never.ply --emin 1 --emax 2 -n -1)
evenmesh_cli_test(remesh_lambda_range_is_named 2 "--lambda: must be > 0, got 0"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/never.ply --emin 1 --emax 2 --lambda 0)
# A PLY property name that is not UTF-8 is replaced by U+FFFD in the JSON instead of failing the report.
evenmesh_cli_test(info_json_replaces_bytes_that_are_not_utf8 0 "skipped vertex properties: q.+uality"
                  ${EM} info --json ${CMAKE_CURRENT_SOURCE_DIR}/tools/non-utf8-property.ply)

# Too few iterations: the kept mesh is far from the interval, and the run says what that costs (iteration 1
# leaves the cube 14 vertices, 36 of its 42 edges outside; the post-processing then leaves 10: status 3).
evenmesh_cli_test(remesh_notes_too_few_iterations 3 "note: the kept iteration leaves 36 edges outside the interval \\(about 86 %"
                  ${EM} remesh ${DATA}/cube-features.obj -o ${OUT}/cube-n1.ply --emin 0.2 --emax 0.3 -n 1
                  --max-extra-iterations 0)
# By default the iterations go on while the mesh is still refining, and the run says so.
evenmesh_cli_test(remesh_runs_past_n_while_refining 0 "ran [0-9]+ iterations past -n 1: the mesh was still refining"
                  ${EM} remesh ${DATA}/cube-features.obj -o ${OUT}/cube-n1-extra.ply --emin 0.2 --emax 0.3 -n 1)

# Budgets: a run past --max-vertices stops after the stage that crossed it, with status 1 and no output file.
add_test(NAME cli_remesh_vertex_budget_stops_the_run
         COMMAND sh -c "rm -f ${OUT}/budget.ply; \"$0\" remesh ${DATA}/fertility.off -o ${OUT}/budget.ply --relative-to mean-edge \
--emin 0.3 --emax 0.5 --max-vertices 20000 > ${OUT}/budget.log 2>&1; s=$?; cat ${OUT}/budget.log; \
test $s -eq 1 || { echo exit status $s, expected 1; exit 1; }; \
grep -q 'vertex budget exceeded: [0-9]* vertices after the stellar stage of iteration [0-9]*, budget 20000' ${OUT}/budget.log \
|| { echo no budget message; exit 1; }; \
test ! -e ${OUT}/budget.ply || { echo output written; exit 1; }" ${EM})
evenmesh_cli_test(remesh_memory_budget_stops_the_run 1 "memory budget exceeded: [0-9]+ MiB resident after the setup stage, budget 1 MiB"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/never.ply --relative-to mean-edge --emin 0.3 --emax 0.5
                  --max-memory 1M)
