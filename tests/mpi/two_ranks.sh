#!/bin/sh
# mpirun -np 2 evenmesh-mpi on a closed model, then `evenmesh evaluate` of the output: every edge inside the
# interval, no border edge, the input's genus and one component, no self-intersection created, and the
# same output for a second run. Usage: two_ranks.sh MPIRUN EVENMESH_MPI EVENMESH INPUT OUTDIR
set -eu
mpirun=$1 mpi=$2 em=$3 input=$4 out=$5
mkdir -p "$out"
# Under tools/sanitize.sh, leak checking is off for the ranks (address and UB checks stay on): OpenMPI's own
# start-up allocations are never freed, and its plugins are unloaded by MPI_Finalize, so LeakSanitizer can
# neither name nor suppress them. A program that only calls MPI_Init and MPI_Finalize reports the same leaks.
if [ -n "${ASAN_OPTIONS:-}" ]; then export ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0"; fi
run() {
  # --oversubscribe: more ranks than cores; --allow-run-as-root: CI runs as root (OpenMPI refuses otherwise).
  "$mpirun" --oversubscribe --allow-run-as-root -np 2 "$mpi" remesh "$input" -o "$1" \
    --relative-to bbox-diagonal --emin 0.008 --emax 0.012 --report "$1.json" -q
}
run "$out/a.ply"
run "$out/b.ply"
cmp "$out/a.ply" "$out/b.ply" || { echo "two runs with 2 ranks differ"; exit 1; }
# Read by parts and read whole give the same output: a.ply (binary PLY, double coordinates) is read by
# offsets; its OFF copy (shortest round-trip text, the same doubles) is read whole.
"$em" convert "$out/a.ply" "$out/a.off" > /dev/null
"$mpirun" --oversubscribe --allow-run-as-root -np 2 "$mpi" remesh "$out/a.ply" -o "$out/parts.ply" \
  --relative-to bbox-diagonal --emin 0.008 --emax 0.012 -q
"$mpirun" --oversubscribe --allow-run-as-root -np 2 "$mpi" remesh "$out/a.off" -o "$out/whole.ply" \
  --relative-to bbox-diagonal --emin 0.008 --emax 0.012 -q
cmp "$out/parts.ply" "$out/whole.ply" || { echo "reading by parts and reading whole differ"; exit 1; }
"$em" evaluate "$out/a.ply" --reference "$input" --relative-to bbox-diagonal --emin 0.008 --emax 0.012 \
  --json "$out/a.eval.json" > "$out/a.eval.txt"
cat "$out/a.eval.txt"
python3 - "$out/a.eval.json" "$out/a.ply.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[1])); r = json.load(open(sys.argv[2]))
m = e["mesh"]
checks = {
    "two ranks": r["ranks"] == 2 and len(r["per_rank"]) == 2,
    "every edge inside": m["short_edges"] + m["long_edges"] == 0,
    "no border edge": m["boundary_loops"] == 0,
    "genus 4, one component": m["genus"] == 4 and m["components"] == 1,
    "no crossing created": e["self_intersections"]["created"] == 0,
    "faces as reported": m["faces"] == r["faces"],
    "no edge outside reported": r["edges_outside"] == 0 and all(p["edges_outside"] == 0 for p in r["per_rank"]),
}
bad = [k for k, ok in checks.items() if not ok]
print("failed:", bad) if bad else print("all checks pass")
sys.exit(1 if bad else 0)
PY
