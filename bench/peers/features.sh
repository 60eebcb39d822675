#!/usr/bin/env bash
# Sharp features against CGAL at equal face count (issue 15): bench/peers/fidelity.sh with features on both
# sides, scored with crease coverage. Writes bench/results/features.md (header, table, acceptance check) and
# features.csv.
#
# Usage: bench/peers/features.sh [build-dir]   (default build)
# Runs fandisk and cheese at L = 1 % and 0.5 % of the bounding-box diagonal (emin 0.8 L, emax 1.2 L) and the
# 12-triangle unit cube at the absolute interval [0.04, 0.06] (L = 1/20 of its side), with
#   evenmesh remesh ... --feature-angle 60             creases by dihedral angle, kept as curves
#   cgal_remesh --sharp 60 ...                          PMP::detect_sharp_edges at 60° into an
#                                                       edge_is_constrained_map, protect_constraints(false)
#   evenmesh evaluate ... --feature-angle 60            creases of input and output found by one rule, compared
# Environment: EVENMESH, CGAL_REMESH, EVENMESH_COMMIT, MATCH_RUNS, RUN_TIMEOUT, TABLE (default features) as for
# fidelity.sh; WORK (default ${TMPDIR:-/tmp}/evenmesh-features); MODELS (default "fandisk cheese cube"),
# LEVELS (default "0.01 0.005").
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
command_line="bench/peers/features.sh${1:+ $1}"
for v in TABLE RUN_TIMEOUT LEVELS MODELS MATCH_RUNS WORK CGAL_REMESH EVENMESH_COMMIT EVENMESH; do
  [ -n "${!v:-}" ] || continue
  case "$v" in
    EVENMESH | CGAL_REMESH) command_line="$v=…/$(basename "${!v}") $command_line" ;;
    WORK) command_line="WORK=… $command_line" ;;
    *) command_line="$v=\"${!v}\" $command_line" ;;
  esac
done
notes="- features: evenmesh \`--feature-angle 60\` (creases: interior edges whose faces' normals differ by more than 60°, pieces shorter than 5·emax dropped, corners at least 2·emin apart; docs/method.md, \"Features\"); CGAL \`--sharp 60\`: \`PMP::detect_sharp_edges\` at 60° into an \`edge_is_constrained_map\`, passed to \`isotropic_remeshing\` with \`protect_constraints(false)\` so that the constrained polylines are remeshed along themselves (\"CGAL constrained N → M\": constrained edges detected on the input, left in the output)
- crease columns: \`evaluate --feature-angle 60\` finds the creases of the input and of each output with evenmesh's own rule above (\`mark_features\`), samples them every emin/4 and compares them with tolerance 0.05 L, L = (emin + emax) / 2: covered = the fraction of the input's crease length within the tolerance of an output crease; in→out and out→in max = the largest sample distance either way, in units of L (\"none\": that mesh has no crease); a corner is kept when an output corner lies within the tolerance
- cube: the unit cube as 12 triangles (\`data/cube-features.obj\` without its \`l\` lines, so that both remeshers detect its edges), interval [0.04, 0.06] absolute (\"L\" column 1/20 of the side)"
TABLE="${TABLE:-features}" \
  MODELS="${MODELS:-fandisk cheese cube}" \
  LEVELS="${LEVELS:-0.01 0.005}" \
  WORK="${WORK:-${TMPDIR:-/tmp}/evenmesh-features}" \
  EM_ARGS="--feature-angle 60" \
  CGAL_ARGS="--sharp 60" \
  EVAL_ARGS="--feature-angle 60" \
  ACCEPTANCE=features \
  TITLE="Sharp features against CGAL at equal face count" \
  COMMAND="$command_line" \
  NOTES="$notes" \
  exec "$here/fidelity.sh" "$@"
