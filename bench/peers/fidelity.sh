#!/usr/bin/env bash
# Fidelity against CGAL at equal face count: evenmesh and CGAL 5.5 isotropic_remeshing (bench/peers/cgal_remesh.cpp,
# 10 iterations) on the same inputs, CGAL's target length tuned until its output has evenmesh's face count
# (within ±2 %), and both outputs scored by one piece of metric code, `evenmesh evaluate`, against the input and
# evenmesh's interval. Writes bench/results/fidelity.md (header, table, acceptance check) and fidelity.csv.
#
# Usage: bench/peers/fidelity.sh [build-dir]   (default build)
# Runs, per model: L = 1 % and 0.5 % of the input's bounding-box diagonal (evenmesh `--relative-to bbox-diagonal
# --emin 0.8L --emax 1.2L`, default options otherwise), and for igea protocol P1 (README.md: `--relative-to
# mean-edge --emin 0.53333 --emax 0.8 -n 100 -k 2`, L = 0.66667 times the mean input edge). CGAL first runs at
# target L, then at L·sqrt(F_cgal/F_evenmesh), then by secant steps on log F against log L (at most 6 runs);
# the run closest to evenmesh's face count is the one scored. Two to four runs match within ±2 % on every model
# but igea, whose face count under CGAL is not even monotonic in the target near the input's own resolution.
# Environment:
#   EVENMESH=path, CGAL_REMESH=path   use these binaries instead of building the targets in build-dir
#   EVENMESH_COMMIT=hash              the commit EVENMESH was built from, for the header (default: HEAD when built)
#   MODELS="bunny fertility"          a subset of: bunny fertility rocker-arm camelhead fandisk cheese igea cube
#                                     (cube: data/cube-features.obj without its feature lines, 12 triangles, run
#                                     at the absolute interval [0.04, 0.06] alone, L = 1/20 of its side)
#   LEVELS="0.01 0.005"               the L factors of the bbox diagonal (igea always runs P1 alone)
#   WORK=dir                          meshes, logs and JSON (default ${TMPDIR:-/tmp}/evenmesh-fidelity)
#   TABLE=name                        write bench/results/NAME.md and .csv (default fidelity)
#   MATCH_RUNS=n                      at most n CGAL runs per case to match the face count (default 6)
#   EM_ARGS, CGAL_ARGS, EVAL_ARGS     extra arguments (split on blanks) for `evenmesh remesh`, cgal_remesh (before
#                                     IN, e.g. "--sharp 60") and `evenmesh evaluate` (e.g. "--feature-angle 60")
#   TITLE, COMMAND, NOTES             the header's title, reproducing command (default: this script's, with the
#                                     variables above) and extra Markdown lines, for a caller such as features.sh
#   ACCEPTANCE=fidelity|features      the acceptance criteria (default fidelity; features: bench/peers/features.sh)
#   RUN_TIMEOUT=s                     stop an `evenmesh remesh` run after s seconds: that case gets a "did not
#                                     finish" row and no CGAL run, and fails every criterion (default: no limit)
# When evaluate reports "features" (EVAL_ARGS="--feature-angle DEG"), the table gets crease coverage columns.
# Inputs come from data/, else from the folder EVENMESH_BENCH_DATA names (models missing from both are skipped).
# Needs python3, /usr/bin/time and CGAL (tools/setup.sh --peers) unless CGAL_REMESH is given.
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
build_arg="${1:-build}"
build="$(cd "$repo" && realpath -m "$build_arg")"
work="${WORK:-${TMPDIR:-/tmp}/evenmesh-fidelity}"
results="$repo/bench/results"
table="${TABLE:-fidelity}"
mkdir -p "$work" "$results"
die() { echo "fidelity.sh: $*" >&2; exit 1; }
command -v python3 >/dev/null || die "python3 is needed"
[ -x /usr/bin/time ] || die "/usr/bin/time is needed (Debian package 'time')"
start_seconds=$SECONDS
load_start="$(cut -d' ' -f1-3 /proc/loadavg)"

if [ -n "${EVENMESH:-}" ]; then
  em="$(realpath "$EVENMESH")"
  [ -x "$em" ] || die "EVENMESH=$EVENMESH is not an executable"
  em_commit="${EVENMESH_COMMIT:-unknown (EVENMESH given)}"
else
  cmake --build "$build" -j"$(nproc)" --target evenmesh >/dev/null || die "cannot build evenmesh in $build_arg"
  em="$build/tools/evenmesh"
  em_commit="$(git -C "$repo" log -1 --format=%h)"
fi
if [ -n "${CGAL_REMESH:-}" ]; then
  cgal="$(realpath "$CGAL_REMESH")"
  [ -x "$cgal" ] || die "CGAL_REMESH=$CGAL_REMESH is not an executable"
else
  cmake --build "$build" -j"$(nproc)" --target cgal_remesh >/dev/null 2>&1 ||
    die "no cgal_remesh target in $build_arg (CGAL not found: run tools/setup.sh --peers, or give CGAL_REMESH=path)"
  cgal="$build/bench/peers/cgal_remesh"
fi

# shellcheck source=bench/peers/inputs.sh
source "$repo/bench/peers/inputs.sh"
read -r -a models <<<"${MODELS:-bunny fertility rocker-arm camelhead fandisk cheese igea}"
read -r -a levels <<<"${LEVELS:-0.01 0.005}"
read -r -a em_extra <<<"${EM_ARGS:-}"
read -r -a cgal_extra <<<"${CGAL_ARGS:-}"
read -r -a eval_extra <<<"${EVAL_ARGS:-}"
acceptance="${ACCEPTANCE:-fidelity}"
[[ "$acceptance" =~ ^(fidelity|features)$ ]] || die "ACCEPTANCE must be fidelity or features"
# The cube: the 12 triangles of data/cube-features.obj, its `l` lines left out so that both remeshers see the
# surface alone (written to WORK when MODELS has it).
inputs[cube]="$work/cube.obj"
match_runs="${MATCH_RUNS:-6}"
em_timeout=()
if [ -n "${RUN_TIMEOUT:-}" ]; then
  [[ "$RUN_TIMEOUT" =~ ^[1-9][0-9]*$ ]] || die "RUN_TIMEOUT must be a positive integer (seconds)"
  # evenmesh stops on TERM between steps; one long step may not see it, hence KILL a minute later.
  em_timeout=(timeout -k 60 "$RUN_TIMEOUT")
fi
[[ "$match_runs" =~ ^[1-9][0-9]*$ ]] || die "MATCH_RUNS must be a positive integer"
for model in "${models[@]}"; do
  [ -n "${inputs[$model]+set}" ] || die "unknown model '$model' (known: ${!inputs[*]})"
done

# py EXPR ARGS...: prints a Python expression over sys.argv[1:] (as a; j(i) loads the JSON file a[i]).
py() {
  local expr="$1"
  shift
  python3 -c "import json, math, sys; a = sys.argv[1:]; j = lambda i: json.load(open(a[i])); print($expr)" "$@"
}

# run_timed NAME CMD...: CMD under /usr/bin/time (wall, user, sys, peak RSS KiB in NAME.time); stops the script
# when CMD fails. `evenmesh remesh` exits 3 when edges are left outside the interval: still a result; so is
# timeout's 124 (137: killed after ignoring TERM for a minute) under RUN_TIMEOUT. The status is left in run_status.
run_timed() {
  local name="$1"
  shift
  local status=0
  /usr/bin/time -f "%e %U %S %M" -o "$work/$name.time" "$@" >"$work/$name.stdout" 2>"$work/$name.stderr" || status=$?
  run_status="$status"
  if [ "$status" -ne 0 ] && [ "$status" -ne 3 ] && { [ -z "${RUN_TIMEOUT:-}" ] || ! [[ "$status" =~ ^(124|137)$ ]]; }; then
    echo "fidelity.sh: $name failed with status $status: $*" >&2
    tail -20 "$work/$name.stderr" >&2
    exit 1
  fi
}

# evaluate OUT IN NAME ARGS...: scores OUT against IN into NAME.eval.json (evaluate's own arguments after NAME).
evaluate() {
  local out="$1" in="$2" name="$3"
  shift 3
  "$em" evaluate "$out" --reference "$in" "$@" --json "$work/$name.eval.json" >"$work/$name.eval.txt" 2>&1 ||
    { echo "fidelity.sh: evenmesh evaluate failed on $out" >&2; tail -20 "$work/$name.eval.txt" >&2; exit 1; }
  [ "$(py 'j(0)["scored"]' "$work/$name.eval.json")" = "True" ] || die "$out was not scored (see $work/$name.eval.txt)"
}

# next_target FE T1 F1 [T2 F2 ...]: the next CGAL target length after runs (T_i, F_i), for FE faces. With faces ∝ T^-alpha:
# after the probe alpha = 2 (T·sqrt(F/FE)); then alpha is the slope of log F against log T between the two runs
# closest to FE on either side of it when the runs bracket FE (regula falsi), else between the last two runs,
# kept within [0.25, 4] (CGAL's count moves less than T^-2 where the target is below the input's own edges).
next_target() {
  python3 - "$@" <<'PY'
import math, sys
fe = int(sys.argv[1])
runs = [(float(t), int(f)) for t, f in zip(sys.argv[2::2], sys.argv[3::2])]
above = [r for r in runs if r[1] > fe]
below = [r for r in runs if r[1] < fe]
if len(runs) == 1:
    pair, alpha = runs, 2.0
else:
    pair = [min(above, key=lambda r: r[1]), max(below, key=lambda r: r[1])] if above and below else runs[-2:]
    (t0, f0), (t1, f1) = pair
    alpha = 2.0 if t0 == t1 or f0 == f1 else min(4.0, max(0.25, -math.log(f1 / f0) / math.log(t1 / t0)))
t, f = min(pair, key=lambda r: abs(math.log(r[1] / fe)))
print(repr(t * (f / fe) ** (1 / alpha)))
PY
}

rows="$work/$table.rows.tsv"
converted=""
cgal_tool="cgal_remesh (not run)"  # its own name for itself, from its first JSON line
: >"$rows"
for model in "${models[@]}"; do
  in="${inputs[$model]}"
  [ -n "$in" ] || { echo "fidelity.sh: $model not found in data/ or $EVENMESH_BENCH_DATA, skipped" >&2; continue; }
  [ "$model" != cube ] || grep -v '^l ' "$repo/data/cube-features.obj" >"$in"
  if [ "$model" = igea ]; then
    runs=("P1")
  elif [ "$model" = cube ]; then
    runs=("cube")
  else
    runs=("${levels[@]}")
  fi
  for level in "${runs[@]}"; do
    if [ "$level" = P1 ]; then
      label="P1"
      interval=(--relative-to mean-edge --emin 0.53333 --emax 0.8)
      em_args=("${interval[@]}" -n 100 -k 2)
    elif [ "$level" = cube ]; then
      label="1/20"
      interval=(--emin 0.04 --emax 0.06)
      em_args=("${interval[@]}")
    else
      label="$(py '"%g %%" % (100 * float(a[0]))' "$level")"
      interval=(--relative-to bbox-diagonal --emin "$(py '"%.10g" % (0.8 * float(a[0]))' "$level")"
                --emax "$(py '"%.10g" % (1.2 * float(a[0]))' "$level")")
      em_args=("${interval[@]}")
    fi
    em_args+=("${em_extra[@]}")
    interval+=("${eval_extra[@]}")  # evaluate's arguments from here on
    # CGAL's PLY reader takes faces only, not triangle strips (igea.ply): it gets the triangles evenmesh reads,
    # written by `evenmesh convert`. Both outputs are scored against the original file.
    cgal_in="$in"
    if [[ "$in" == *.ply ]] && head -c 4096 "$in" | grep -aq '^element tristrips'; then
      cgal_in="$work/$model.triangles.ply"
      "$em" convert "$in" "$cgal_in" >"$work/$model.convert.log" 2>&1 ||
        { cat "$work/$model.convert.log" >&2; die "evenmesh convert failed on $in"; }
      converted="${converted:+$converted, }$model"
    fi
    base="$model.$level"
    name="$base.evenmesh"
    echo "fidelity.sh: $model ($in), L = $label: evenmesh ${em_args[*]}" >&2
    run_timed "$name" "${em_timeout[@]}" "$em" remesh "$in" -o "$work/$name.ply" "${em_args[@]}"
    if [ -n "${RUN_TIMEOUT:-}" ] && [[ "$run_status" =~ ^(124|137)$ ]]; then
      echo "fidelity.sh: $name did not finish in $RUN_TIMEOUT s (RUN_TIMEOUT): no CGAL run for it" >&2
      printf '%s\t%s\tevenmesh\t-\t-\t-\t-\t-\t%s\tunfinished:%s\t-\n' "$model" "$label" \
        "$(tail -1 "$work/$name.time")" "$RUN_TIMEOUT" >>"$rows"
      continue
    fi
    remesh_s="$(sed -n 's/.*remeshing took \([0-9.]*\)s on \([0-9]*\) threads.*/\1 \2/p' "$work/$name.stderr")"
    [ -n "$remesh_s" ] || die "no 'remeshing took' line in $work/$name.stderr"
    evaluate "$work/$name.ply" "$in" "$name" "${interval[@]}"
    faces_em="$(py 'j(0)["mesh"]["faces"]' "$work/$name.eval.json")"
    # L in absolute units, from the interval evaluate resolved on the input: emin = 0.8 L, emax = 1.2 L.
    length="$(py 'repr((j(0)["interval"]["emin"] + j(0)["interval"]["emax"]) / 2)' "$work/$name.eval.json")"
    printf '%s\t%s\tevenmesh\t%s\t%s\t-\t-\t%s\t%s\t%s\t-\n' "$model" "$label" "$length" "$length" "$remesh_s" \
      "$(tail -1 "$work/$name.time")" "$work/$name.eval.json" >>"$rows"

    # CGAL at equal face count: probe at L, then faces ∝ L^-alpha (alpha = 2 at first, then the secant slope).
    target="$length"
    history=() best="" best_err="" trail=""
    for ((try = 1; try <= match_runs; try++)); do
      cname="$base.cgal.try$try"
      echo "fidelity.sh:   CGAL run $try: target $target (evenmesh has $faces_em faces)" >&2
      run_timed "$cname" "$cgal" "${cgal_extra[@]}" "$cgal_in" "$work/$cname.off" "$target" 10
      faces="$(py 'j(0)["output_faces"]' "$work/$cname.stdout")"
      err="$(py 'abs(int(a[0]) / int(a[1]) - 1)' "$faces" "$faces_em")"
      trail="${trail:+$trail }$faces"
      if [ -z "$best" ] || py 'float(a[0]) < float(a[1])' "$err" "$best_err" | grep -q True; then
        best="$try" best_err="$err" best_target="$target"
      fi
      py 'float(a[0]) <= 0.02' "$err" | grep -q True && break
      [ "$try" -lt "$match_runs" ] || break
      history+=("$target" "$faces")
      target="$(next_target "$faces_em" "${history[@]}")"
    done
    name="$base.cgal"
    for ext in off time stdout stderr; do cp "$work/$base.cgal.try$best.$ext" "$work/$name.$ext"; done
    cremesh_s="$(py 'j(0)["remesh_seconds"]' "$work/$name.stdout")"
    cgal_tool="$(py 'j(0)["tool"]' "$work/$name.stdout")"
    evaluate "$work/$name.off" "$in" "$name" "${interval[@]}"
    printf '%s\t%s\tCGAL\t%s\t%s\t%s\t%s\t%s 1\t%s\t%s\t%s\n' "$model" "$label" "$length" "$best_target" "$try" \
      "$trail" "$cremesh_s" "$(tail -1 "$work/$name.time")" "$work/$name.eval.json" "$work/$name.stdout" >>"$rows"
  done
done
[ -s "$rows" ] || die "no model was run"

# The header: where, when, what, how.
command_line="bench/peers/fidelity.sh${1:+ $1}"
for v in RUN_TIMEOUT ACCEPTANCE EVAL_ARGS CGAL_ARGS EM_ARGS TABLE WORK MATCH_RUNS LEVELS MODELS CGAL_REMESH EVENMESH_COMMIT EVENMESH; do
  [ -n "${!v:-}" ] || continue
  case "$v" in
    EVENMESH | CGAL_REMESH) command_line="$v=…/$(basename "${!v}") $command_line" ;;
    WORK) command_line="WORK=… $command_line" ;;
    *) command_line="$v=\"${!v}\" $command_line" ;;
  esac
done
command_line="${COMMAND:-$command_line}"
cpu_model="$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)"
mem_total="$(awk '/^MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo)"
em_version="$("$em" --version 2>/dev/null | head -1 || true)"
dirty=""
[ -z "$(git -C "$repo" status --porcelain --untracked-files=no)" ] || dirty=" (working tree with uncommitted changes)"
inputs_used=""
for model in "${models[@]}"; do
  if [ "$model" = cube ]; then
    inputs_used="${inputs_used:+$inputs_used, }cube: \`data/cube-features.obj\` without its \`l\` lines"
    continue
  fi
  if [ -n "${inputs[$model]}" ]; then
    # Inside the repository: its relative path; else the folder's variable, not this machine's layout.
    shown="$(realpath -m --relative-to="$repo" "${inputs[$model]}")"
    case "$shown" in ../*) shown="\$EVENMESH_BENCH_DATA/$(basename "${inputs[$model]}")" ;; esac
    inputs_used="${inputs_used:+$inputs_used, }$model: \`$shown\`"
  fi
done
elapsed=$((SECONDS - start_seconds))
export FIDELITY_HEADER
FIDELITY_HEADER="# ${TITLE:-Fidelity against CGAL at equal face count}

Written by \`bench/peers/fidelity.sh\` on $(date -u '+%Y-%m-%d %H:%M') UTC, in ${elapsed} s for all of it.

- command: \`$command_line\` (from the repository root)
- machine: $(nproc) CPUs ($cpu_model), $mem_total; load average $load_start at the start, $(cut -d' ' -f1-3 /proc/loadavg) at the end; shared with other jobs
- evenmesh: commit $em_commit ($em_version), \`$(basename "$em")\` with default options and threads${EM_ARGS:+, plus \`$EM_ARGS\`}; repository at commit $(git -C "$repo" log -1 --format=%h)$dirty
- peer: $cgal_tool (\`bench/peers/cgal_remesh.cpp\`${CGAL_ARGS:+ \`$CGAL_ARGS\`}), 10 iterations, target length matched to evenmesh's face count (±2 %, at most $match_runs runs)
- inputs: $inputs_used${converted:+ (CGAL reads a triangle copy of $converted, written by \`evenmesh convert\`: its PLY reader does not take triangle strips)}
- every output scored by \`evenmesh evaluate OUT --reference IN${EVAL_ARGS:+ $EVAL_ARGS}\` with evenmesh's interval (emin = 0.8 L, emax = 1.2 L); distances in % of the input's bounding-box diagonal; \"n/a\": the evaluate binary does not report it${NOTES:+
$NOTES}"
export ACCEPTANCE="$acceptance"

PYTHONPATH="$repo/bench" python3 - "$rows" "$results/$table.md" "$results/$table.csv" <<'EOF'
import json, os, sys
from write_table import write_table  # bench/write_table.py
rows_path, md_path, csv_path = sys.argv[1:4]

header = ["model", "L", "remesher", "faces", "CGAL target / L (faces per run)", "Hausdorff % diag",
          "out→in max % diag", "in→out max % diag", "mean dist % diag", "area ratio", "self-intersections created",
          "edges outside", "valence-6 % (interior)", "min angle °", "remesh s", "threads", "wall s", "CPU s",
          "peak RSS MiB", "Hausdorff evenmesh/CGAL", "mean evenmesh/CGAL"]
# With evaluate's "features" (--feature-angle): crease coverage and distances, in units of L (tolerance 0.05 L).
feature_header = ["creases covered % (within 0.05 L)", "crease in→out max / L", "crease out→in max / L",
                  "crease edges in / out", "corners kept / in (out)"]


def area_ratio(e):
    """area_ratio, or mesh.area / reference.area, when this evaluate reports them."""
    for where in (e, e.get("mesh", {}), e.get("distance", {})):
        if isinstance(where.get("area_ratio"), (int, float)):
            return float(where["area_ratio"])
    ma, ra = e.get("mesh", {}).get("area"), e.get("reference", {}).get("area")
    if isinstance(ma, (int, float)) and isinstance(ra, (int, float)) and ra > 0:
        return ma / ra
    return None


def created_self_intersections(e):
    for where in (e, e.get("mesh", {})):
        s = where.get("self_intersections")
        if isinstance(s, dict) and isinstance(s.get("created"), (int, float)):
            return int(s["created"])
    return None


runs = []
for line in open(rows_path):
    model, label, tool, length, target, tries, trail, remesh, timing, eval_path, peer_path = line.rstrip("\n").split("\t")
    wall, user, sys_s, rss_kib = timing.split()
    if eval_path.startswith("unfinished:"):  # RUN_TIMEOUT stopped it
        runs.append(dict(model=model, label=label, tool=tool, unfinished=eval_path.split(":")[1], wall=float(wall),
                         cpu=float(user) + float(sys_s), rss_mib=int(rss_kib) / 1024))
        continue
    remesh_s, threads = remesh.split()
    e = json.load(open(eval_path))
    m, d, diag = e["mesh"], e["distance"], e["reference"]["bbox_diagonal"]
    runs.append(dict(model=model, label=label, tool=tool, length=float(length), target=float(target), tries=tries,
                     trail=trail, remesh_s=float(remesh_s), threads=threads, wall=float(wall),
                     cpu=float(user) + float(sys_s), rss_mib=int(rss_kib) / 1024, faces=m["faces"],
                     hausdorff=100 * d["hausdorff_relative"], out_in=100 * d["output_to_input"]["max"] / diag,
                     in_out=100 * d["input_to_output"]["max"] / diag, mean=100 * d["mean_relative"],
                     area=area_ratio(e), created=created_self_intersections(e),
                     outside=m["short_edges"] + m["long_edges"], short=m["short_edges"], long=m["long_edges"],
                     valence6=m["valence6_interior_percent"], min_angle=m["min_angle_deg"],
                     features=e.get("features"), diag=diag,
                     peer=json.load(open(peer_path)) if peer_path != "-" else None))
any_features = any(r.get("features") for r in runs)
if any_features:
    header += feature_header
pairs = {}
for r in runs:
    pairs.setdefault((r["model"], r["label"]), {})[r["tool"]] = r

na = "n/a"


def small(x, digits):
    """x with `digits` decimals, or in e-notation when that would round it to 0 (the cube's distances)."""
    return f"{x:.{digits}f}" if x == 0 or x >= 10 ** -digits else f"{x:.2e}"


def over_length(x, length):
    return "none" if x is None else f"{x / length:.3f}"  # None: that side has no crease to measure against


def feature_cells(r):
    f = r["features"]
    if not f:
        return [na] * len(feature_header)
    c = f["corners"]
    edges = f'{f["input_edges"]:,} / {f["output_edges"]:,}'
    if r["peer"] and r["peer"].get("sharp_deg") is not None:
        edges += f' (CGAL constrained {r["peer"]["constrained_edges"]:,} → {r["peer"]["constrained_edges_out"]:,})'
    return [f'{100 * f["covered"]:.2f}', over_length(f["input_to_output"]["max"], r["length"]),
            over_length(f["output_to_input"]["max"], r["length"]), edges,
            f'{c["kept"]} / {c["input"]} ({c["output"]})']


table = []
for r in runs:
    if r.get("unfinished"):
        cells = ["–"] * len(header)
        cells[:4] = [r["model"], r["label"], "evenmesh", f'did not finish in {r["unfinished"]} s']
        for key, col in (("wall", "wall s"), ("cpu", "CPU s")):
            cells[header.index(col)] = f"{r[key]:.2f}"
        cells[header.index("peak RSS MiB")] = f'{r["rss_mib"]:.0f}'
        table.append(cells)
        continue
    other = pairs[(r["model"], r["label"])]
    em, cg = other.get("evenmesh"), other.get("CGAL")
    if r["tool"] == "CGAL":
        trail = " → ".join(f"{int(f):,}" for f in r["trail"].split())
        match = f'{r["target"] / r["length"]:.3f} ({trail}'
        if em:
            off = 100 * (r["faces"] / em["faces"] - 1)
            match += f'; {off:+.1f} %' + ("" if abs(off) <= 2 else ", not within ±2 %")
        match += ")"
        tool = "CGAL 5.5"
    else:
        match, tool = "–", "evenmesh"
    ratios = ["–", "–"]
    if r["tool"] == "evenmesh" and cg:
        ratios = [f'{r[k] / cg[k]:.2f}' if cg[k] > 0 else "–" for k in ("hausdorff", "mean")]
    outside = f'{r["outside"]:,}' + (f' ({r["short"]:,} short, {r["long"]:,} long)' if r["outside"] else "")
    table.append([r["model"], r["label"], tool, f'{r["faces"]:,}', match, small(r["hausdorff"], 3),
                  small(r["out_in"], 3), small(r["in_out"], 3), small(r["mean"], 4),
                  na if r["area"] is None else f'{r["area"]:.4f}',
                  na if r["created"] is None else f'{r["created"]:,}', outside, f'{r["valence6"]:.1f}',
                  f'{r["min_angle"]:.1f}', f'{r["remesh_s"]:.2f}', r["threads"], f'{r["wall"]:.2f}',
                  f'{r["cpu"]:.2f}', f'{r["rss_mib"]:.0f}'] + ratios + (feature_cells(r) if any_features else []))

# The acceptance check, per evenmesh run against the CGAL run at the same face count.
criteria = [
    ("0 edges outside the interval", lambda e, c: e["outside"] == 0),
    ("Hausdorff ≤ CGAL's", lambda e, c: e["hausdorff"] <= c["hausdorff"]),
    ("mean distance ≤ CGAL's", lambda e, c: e["mean"] <= c["mean"]),
    ("area ratio within 1 ± 1 % or as near 1 as CGAL's",
     lambda e, c: None if e["area"] is None else
     abs(e["area"] - 1) <= 0.01 or (c["area"] is not None and abs(e["area"] - 1) <= abs(c["area"] - 1))),
    ("0 self-intersections created", lambda e, c: None if e["created"] is None else e["created"] == 0),
    ("valence-6 ≥ 85 % (interior vertices)", lambda e, c: e["valence6"] >= 85),
    ("min angle ≥ 35°", lambda e, c: e["min_angle"] >= 35),
]
# ACCEPTANCE=features (bench/peers/features.sh, issue 15). A third element says which models a criterion is
# for (default all); SKIP marks the others.
SKIP = "skip"
cube, not_cube = (lambda m: m == "cube"), (lambda m: m != "cube")
feature = lambda e, test: None if not e["features"] else test(e["features"])
if os.environ.get("ACCEPTANCE") == "features":
    criteria = [
        ("0 edges outside the interval", lambda e, c: e["outside"] == 0),
        ("Hausdorff ≤ CGAL's (with features; not the cube)", lambda e, c: e["hausdorff"] <= c["hausdorff"], not_cube),
        ("mean distance ≤ CGAL's (not the cube)", lambda e, c: e["mean"] <= c["mean"], not_cube),
        ("creases covered 100 % within 0.05 L", lambda e, c: feature(e, lambda f: f["covered"] >= 1)),
        ("0 self-intersections created", lambda e, c: None if e["created"] is None else e["created"] == 0),
        ("valence-6 ≥ 80 % (interior vertices)", lambda e, c: e["valence6"] >= 80),
        ("cube: Hausdorff ≤ 1e-5 of the diagonal", lambda e, c: e["hausdorff"] <= 1e-3, cube),
        ("cube: 8 corners kept", lambda e, c: feature(e, lambda f: f["corners"]["kept"] == 8), cube),
    ]
criteria = [(x[0], x[1], x[2] if len(x) > 2 else (lambda m: True)) for x in criteria]
checked = [(k, p["evenmesh"], p["CGAL"]) for k, p in pairs.items() if "evenmesh" in p and "CGAL" in p]
unfinished = [k for k, p in pairs.items() if p.get("evenmesh", {}).get("unfinished")]
mark = {True: "pass", False: "**fail**", None: "n/a", SKIP: "–"}
lines = ["## Acceptance check (evenmesh against CGAL at the same face count)", "",
         "| criterion | runs passing | failing runs |", "|---|---|---|"]
grid = ["| run | " + " | ".join(name for name, _, _ in criteria) + " |", "|---|" + "---|" * len(criteria)]
# In table order; a run that did not finish fails every criterion that is for it.
evaluated = {k: (e, c) for k, e, c in checked}
results = {k: [(test(*evaluated[k]) if k in evaluated else False) if applies(k[0]) else SKIP
               for _, test, applies in criteria] for k in pairs if k in evaluated or k in unfinished}
for i, (name, _, _) in enumerate(criteria):
    got = [(k, v[i]) for k, v in results.items() if v[i] is not SKIP]
    passing = sum(1 for _, v in got if v is True)
    measured = sum(1 for _, v in got if v is not None)
    failing = ", ".join(f"{m} {l}" for (m, l), v in got if v is False) or "–"
    if measured < len(got):
        failing += f" ({len(got) - measured} not measured by this evaluate)"
    verdict = "n/a" if not got else "PASS" if passing == len(got) else "n/a" if measured == 0 else "FAIL"
    lines.append(f"| {name} | {verdict}: {passing} of {len(got)} | {failing} |")
    print(f"acceptance: {verdict:4}  {name}: " + ("not measured by this evaluate" if measured == 0 else
          f"{passing} of {len(got)} runs" + ("" if failing == "–" else f"; failing: {failing}")), file=sys.stderr)
for (m, l), v in results.items():
    grid.append(f"| {m} {l} | " + " | ".join(mark[x] for x in v) + " |")
if unfinished:
    lines += ["", "Did not finish within RUN_TIMEOUT (no CGAL run, every criterion failed): " +
              ", ".join(f"{m} {l}" for m, l in unfinished) + "."]
write_table(md_path, csv_path, header, table, preamble=os.environ["FIDELITY_HEADER"],
            epilogue="\n".join(lines + [""] + grid))
EOF
echo "fidelity.sh: wrote $results/$table.md and $table.csv in $((SECONDS - start_seconds)) s (meshes in $work)" >&2
