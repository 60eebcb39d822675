# Sourced by the peer scripts (compare.sh, fidelity.sh) with $repo set: fills the associative array `inputs`
# (model name -> file) with the repository's own copy in data/, else the original in the folder named by
# EVENMESH_BENCH_DATA (a mesh set outside the repository, for models data/ does not bundle, such as igea),
# else "" (the model is skipped).
shared="${EVENMESH_BENCH_DATA:-/nonexistent}"
# find_input FILE...: the first that exists, or "".
find_input() {
  local f
  for f in "$@"; do [ -f "$f" ] && { echo "$f"; return; }; done
  echo ""
}
declare -A inputs=(
  [bunny]="$(find_input "$repo/data/bunny.ply" "$shared/stanford-bunny.obj")"
  [fertility]="$(find_input "$repo/data/fertility.off" "$shared/fertility.off")"
  [rocker-arm]="$(find_input "$repo/data/rocker-arm.ply" "$shared/rocker-arm.obj")"
  [camelhead]="$(find_input "$repo/data/camelhead.off" "$shared/camelhead.off")"
  [fandisk]="$(find_input "$repo/data/fandisk.ply" "$shared/fandisk.obj")"
  [cheese]="$(find_input "$repo/data/cheese.ply" "$shared/cheese.off")"
  [igea]="$(find_input "$repo/data/igea.ply" "$shared/igea.ply")"
)
