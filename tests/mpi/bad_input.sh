#!/bin/sh
# evenmesh-mpi on bad inputs, 2 ranks: a PLY without faces, a quad in a PLY read by parts, a missing file.
# Each must exit with status 1, name the problem on one line, and write no output file (nor a .partial).
# Usage: bad_input.sh MPIRUN EVENMESH_MPI OUTDIR
set -u
mpirun=$1 mpi=$2 out=$3
mkdir -p "$out"
rm -f "$out"/*.ply "$out"/*.partial
if [ -n "${ASAN_OPTIONS:-}" ]; then export ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0"; fi  # two_ranks.sh says why
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n' > "$out/empty.ply"
# Four vertices, then a triangle and a quad (13 and 17 bytes): the second face is not a triangle.
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n' > "$out/quad.ply"
python3 - "$out/quad.ply" <<'PY'
import struct, sys
with open(sys.argv[1], "ab") as f:
    for v in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)]:
        f.write(struct.pack("<3f", *v))
    f.write(struct.pack("<B3i", 3, 0, 1, 2))
    f.write(struct.pack("<B4i", 4, 0, 1, 3, 2))
PY
status=0
check() {  # input, expected text
  "$mpirun" --oversubscribe --allow-run-as-root -np 2 "$mpi" remesh "$1" -o "$out/out.ply" --emin 0.1 --emax 0.2 \
    -q > "$out/log.txt" 2>&1
  rc=$?
  if [ "$rc" -eq 0 ] || ! grep -q "evenmesh-mpi: error: .*$2" "$out/log.txt" || ls "$out"/out.ply* > /dev/null 2>&1; then
    echo "FAILED on $1 (exit $rc):"; cat "$out/log.txt"; status=1
  else
    echo "ok: $1: $(grep 'evenmesh-mpi: error' "$out/log.txt")"
  fi
}
check "$out/empty.ply" "the input has no faces"
check "$out/quad.ply" "face 1 has 4 corners"
check "$out/missing.ply" "cannot open the file"
exit $status
