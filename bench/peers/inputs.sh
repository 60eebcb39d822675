# Sourced by the peer scripts (compare.sh, fidelity.sh) with $repo set: fills the associative array `inputs`
# (model name -> file) with the developer mesh set's copy when it sits next to the repository (../shared/data),
# else the repository's own copy in data/, else "" (the model is skipped).
shared="$(realpath -m "$repo/../shared/data")"
# find_input FILE...: the first that exists, or "".
find_input() {
  local f
  for f in "$@"; do [ -f "$f" ] && { echo "$f"; return; }; done
  echo ""
}
declare -A inputs=(
  [bunny]="$(find_input "$shared/stanford-bunny.obj" "$repo/data/bunny.ply")"
  [fertility]="$(find_input "$shared/fertility.off" "$repo/data/fertility.off")"
  [rocker-arm]="$(find_input "$shared/rocker-arm.obj" "$repo/data/rocker-arm.ply")"
  [camelhead]="$(find_input "$shared/camelhead.off" "$repo/data/camelhead.off")"
  [fandisk]="$(find_input "$shared/fandisk.obj" "$repo/data/fandisk.ply")"
  [cheese]="$(find_input "$shared/cheese.off" "$repo/data/cheese.ply")"
  [igea]="$(find_input "$shared/igea.ply" "$repo/data/igea.ply")"
)
