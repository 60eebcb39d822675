#!/usr/bin/env bash
# Large inputs: igea (igea.ply from the folder EVENMESH_BENCH_DATA names, 268,686 faces) subdivided 1-to-4 once, twice and three times
# (about 1M, 4M and 17M faces; the surface does not move), each remeshed at the input's own resolution:
#   evenmesh remesh BIG -o OUT --relative-to mean-edge --emin 0.8 --emax 1.2 -n 10 --report R.json
# Records wall, CPU, peak RSS (from /usr/bin/time and from the report), output faces, bytes of peak RSS per
# output face, o_final and the per-stage seconds, with the load average before each run (the development
# machine is shared). Writes bench/results/large_models.csv and large_models.md.
#
# Usage: bench/large_models.sh [build-dir] [levels...]   (default: build, levels 1 2 3)
# Env: WORK=folder for the big meshes (default /tmp/evenmesh-large; the 17M input is ~0.5 GB, keep it out of
# the repository), INPUT=another closed mesh, THREADS (default 0 = all cores), TIMEOUT seconds per remesh
# (default 1800).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
build="$(cd "$repo" && realpath -m "${1:-build}")"
shift || true
levels=("$@")
[ ${#levels[@]} -gt 0 ] || levels=(1 2 3)
work="${WORK:-${TMPDIR:-/tmp}/evenmesh-large}"
input="${INPUT:-${EVENMESH_BENCH_DATA:-/nonexistent}/igea.ply}"
threads="${THREADS:-0}"
limit="${TIMEOUT:-1800}"
results="$repo/bench/results"
[ -f "$input" ] || { echo "large_models.sh: $input not found (set INPUT=mesh); nothing to do" >&2; exit 0; }
command -v python3 >/dev/null || { echo "large_models.sh: python3 is needed for the table" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "large_models.sh: /usr/bin/time is needed (Debian package 'time')" >&2; exit 1; }
mkdir -p "$work" "$results"
cmake --build "$build" -j"$(nproc)" --target evenmesh >/dev/null
em="$build/tools/evenmesh"
base="$(basename "${input%.*}")"
# One row file per input, so levels run separately (one big job at a time) still end up in one table.

for level in "${levels[@]}"; do
  big="$work/$base-l$level.ply"
  if [ ! -f "$big" ]; then
    echo "large_models.sh: subdividing $input $level time(s)" >&2
    "$em" subdivide "$input" -o "$big" --levels "$level" -t "$threads" >&2
  fi
  name="$base-l$level"
  load="$(cut -d' ' -f1-3 /proc/loadavg)"
  echo "large_models.sh: remeshing $big (load $load)" >&2
  status=0
  /usr/bin/time -f "%e %U %S %M" -o "$work/$name.time" \
    timeout "$limit" "$em" remesh "$big" -o "$work/$name-out.ply" --relative-to mean-edge --emin 0.8 --emax 1.2 \
    -n 10 -t "$threads" --report "$work/$name.json" -q || status=$?
  if [ "$status" -ne 0 ] && [ "$status" -ne 3 ]; then
    echo "large_models.sh: $name failed or timed out (status $status)" >&2
    printf '%s\t%s\t%s\t%s\t%s\n' "$name" "$load" "$(tail -1 "$work/$name.time")" "$status" "" >"$work/$name.row"
    continue
  fi
  printf '%s\t%s\t%s\t%s\t%s\n' "$name" "$load" "$(tail -1 "$work/$name.time")" "$status" "$work/$name.json" >"$work/$name.row"
  rm -f "$work/$name-out.ply"  # only the report is kept; the output mesh is as large as the input
done

PYTHONPATH="$repo/bench" python3 - "$results/large_models.md" "$results/large_models.csv" "$work"/*.row <<'EOF'
import json, sys
from write_table import write_table  # bench/write_table.py
md_path, csv_path, row_paths = sys.argv[1], sys.argv[2], sys.argv[3:]
header = ["input", "input faces", "output faces", "threads", "load avg (1/5/15 min)", "wall s", "CPU s",
          "remesh s", "peak RSS MiB", "bytes / output face", "o_final", "read", "build", "setup", "stellar",
          "valence", "smoothing", "projection", "postprocess", "metrics", "write"]
table = []
for line in (open(p).read() for p in row_paths):
    name, load, timing, status, report = line.rstrip("\n").split("\t")
    wall, user, sys_s, rss_kib = timing.split()
    cpu = float(user) + float(sys_s)
    rss = int(rss_kib) * 1024
    if not report:
        table.append([name, "", f"failed (status {status})", "", load, wall, f"{cpu:.1f}", "", f"{rss / 2**20:.0f}"]
                     + [""] * (len(header) - 9))
        continue
    r = json.load(open(report))
    t = r["time_seconds"]
    out_faces = r["output"]["faces"]
    table.append([name, f'{r["input"]["faces"]:,}', f"{out_faces:,}", str(r["threads"]), load, wall, f"{cpu:.1f}",
                  f'{t["remesh"]:.1f}', f"{rss / 2**20:.0f}", f"{rss / out_faces:.0f}", str(r["o_final"])]
                 + [f'{t[k]:.1f}' for k in ["read", "build", "setup", "stellar", "valence", "smoothing",
                                            "projection", "postprocess", "metrics", "write"]])
write_table(md_path, csv_path, header, table)
EOF
echo "large_models.sh: wrote $results/large_models.md and .csv (inputs and reports in $work)" >&2
