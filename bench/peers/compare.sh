#!/usr/bin/env bash
# evenmesh and its peers side by side: each remesher runs on the same inputs with the same target
# (emin = 0.8 L, emax = 1.2 L, L = 1 % of the input's bounding-box diagonal; CGAL gets the target length L),
# under /usr/bin/time for wall, CPU and peak RSS, and every output is scored by `evenmesh evaluate` against
# its input, so all rows come from one metric code. Writes bench/results/peers.md and peers.csv.
#
# Usage: bench/peers/compare.sh [build-dir]   (default build; env WORK=folder for the meshes, /tmp/... default)
# Needs the `evenmesh` target and, for the CGAL rows, CGAL (tools/setup.sh --peers); without CGAL only the
# evenmesh rows are written. Inputs come from data/, else from the folder
# EVENMESH_BENCH_DATA names (bench/peers/inputs.sh; models missing from both are skipped).
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "$repo" && realpath -m "${1:-build}")"
work="${WORK:-${TMPDIR:-/tmp}/evenmesh-peers}"
results="$repo/bench/results"
mkdir -p "$work" "$results"
command -v python3 >/dev/null || { echo "compare.sh: python3 is needed for the table" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "compare.sh: /usr/bin/time is needed (Debian package 'time')" >&2; exit 1; }

cmake --build "$build" -j"$(nproc)" --target evenmesh >/dev/null
em="$build/tools/evenmesh"
cgal=""
if cmake --build "$build" -j"$(nproc)" --target cgal_remesh >/dev/null 2>&1; then
  cgal="$build/bench/peers/cgal_remesh"
else
  echo "compare.sh: no cgal_remesh target (CGAL not found: tools/setup.sh --peers); evenmesh rows only" >&2
fi

# shellcheck source=bench/peers/inputs.sh
source "$repo/bench/peers/inputs.sh"
models=(bunny fertility rocker-arm fandisk)
threads_list="${THREADS_LIST:-1 2}"

rows="$work/rows.tsv"
: >"$rows"
# run_timed NAME CMD...: runs CMD under /usr/bin/time; leaves wall, user, sys, maxrss_kib in NAME.time.
run_timed() {
  local name="$1"
  shift
  local status=0
  /usr/bin/time -f "%e %U %S %M" -o "$work/$name.time" "$@" >"$work/$name.stdout" 2>"$work/$name.stderr" || status=$?
  # evenmesh remesh exits 3 when edges are left outside: still a result to score.
  [ "$status" -eq 0 ] || [ "$status" -eq 3 ] || { echo "compare.sh: $name failed ($status)" >&2; cat "$work/$name.stderr" >&2; return 1; }
}

for model in "${models[@]}"; do
  in="${inputs[$model]}"
  [ -n "$in" ] || { echo "compare.sh: $model not found, skipped" >&2; continue; }
  diag="$("$em" info --json "$in" | python3 -c 'import json,sys; print(repr(json.load(sys.stdin)["bbox_diagonal"]))')"
  target="$(python3 -c "print(repr(0.01 * $diag))")"
  echo "compare.sh: $model ($in): L = $target" >&2
  for t in $threads_list; do
    name="$model.evenmesh.t$t"
    run_timed "$name" "$em" remesh "$in" -o "$work/$name.ply" --relative-to bbox-diagonal --emin 0.008 --emax 0.012 -t "$t"
    # The remeshing alone, as the tool prints it ("remeshing took 1.23s on 2 threads").
    remesh_s="$(sed -n 's/.*remeshing took \([0-9.]*\)s.*/\1/p' "$work/$name.stderr")"
    "$em" evaluate "$work/$name.ply" --reference "$in" --relative-to bbox-diagonal --emin 0.008 --emax 0.012 \
      --json "$work/$name.eval.json" >/dev/null
    printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$model" "evenmesh" "$t" "$remesh_s" "$(tail -1 "$work/$name.time")" \
      "$work/$name.eval.json" >>"$rows"
  done
  if [ -n "$cgal" ]; then
    name="$model.cgal"
    run_timed "$name" "$cgal" "$in" "$work/$name.off" "$target" 10
    remesh_s="$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["remesh_seconds"])' "$work/$name.stdout")"
    "$em" evaluate "$work/$name.off" --reference "$in" --relative-to bbox-diagonal --emin 0.008 --emax 0.012 \
      --json "$work/$name.eval.json" >/dev/null
    printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$model" "CGAL 5.5 isotropic_remeshing" 1 "$remesh_s" "$(tail -1 "$work/$name.time")" \
      "$work/$name.eval.json" >>"$rows"
  fi
done

PYTHONPATH="$repo/bench" python3 - "$rows" "$results/peers.md" "$results/peers.csv" <<'EOF'
import json, sys
from write_table import write_table  # bench/write_table.py
rows_path, md_path, csv_path = sys.argv[1:4]
header = ["model", "tool", "threads", "faces", "inside %", "short", "long", "valence-6 % (interior)",
          "min / max angle", "Hausdorff % diag", "mean dist % diag", "genus / loops (ref)", "remesh s",
          "wall s", "CPU s", "peak RSS MiB"]
table = []
for line in open(rows_path):
    model, tool, threads, remesh_s, timing, eval_path = line.rstrip("\n").split("\t")
    wall, user, sys_s, rss_kib = timing.split()
    e = json.load(open(eval_path))
    m, r, d = e["mesh"], e["reference"], e["distance"]
    table.append([model, tool, threads, f'{m["faces"]:,}', f'{m["inside_interval_percent"]:.2f}',
                  f'{m["short_edges"]:,}', f'{m["long_edges"]:,}', f'{m["valence6_interior_percent"]:.1f}',
                  f'{m["min_angle_deg"]:.1f}° / {m["max_angle_deg"]:.1f}°', f'{100 * d["hausdorff_relative"]:.2f}',
                  f'{100 * d["mean_relative"]:.3f}',
                  f'{m["genus"]} / {m["boundary_loops"]} ({r["genus"]} / {r["boundary_loops"]})',
                  f'{float(remesh_s):.2f}', wall, f'{float(user) + float(sys_s):.2f}', f'{int(rss_kib) / 1024:.0f}'])
write_table(md_path, csv_path, header, table)
EOF
echo "compare.sh: wrote $results/peers.md and peers.csv (meshes in $work)" >&2
