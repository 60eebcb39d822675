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
evenmesh_cli_test(remesh_refuses_unknown_format 1 "out.xyz"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/out.xyz --emin 2 --emax 3)
evenmesh_cli_test(remesh_refuses_non_manifold_input 1 "not a 2-manifold"
                  ${EM} remesh ${DATA}/beetle.obj -o ${OUT}/beetle.ply --emin 0.02 --emax 0.03)
evenmesh_cli_test(remesh_refuses_absurd_output_size 1 "would give about"
                  ${EM} remesh ${DATA}/fertility.off -o ${OUT}/huge.ply --emin 0.0001 --emax 0.00015)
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
         COMMAND sh -c "for k in contract_met o_iter o_cpp o_enforce o_final hausdorff_relative valence6_percent peak_rss_bytes time_seconds out_of_interval_edges; do grep -q \"\\\"$k\\\"\" ${OUT}/fertility.json || { echo missing $k; exit 1; }; done; head -1 ${OUT}/fertility.csv | grep -q '^iteration,vertices,faces,mean,std'")
set_tests_properties(cli_report_has_documented_keys PROPERTIES DEPENDS cli_remesh_meets_the_interval)
