#!/usr/bin/env bash
# Sets up and builds evenmesh, then remeshes the bundled Stanford bunny (a real scan with five holes) so that
# every edge lies within [0.8 L, 1.2 L], L = 1% of its bounding-box diagonal. Prints where the output went.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh build
mkdir -p out
status=0
build/tools/evenmesh remesh data/bunny.ply -o out/bunny-remeshed.ply \
  --relative-to bbox-diagonal --emin 0.008 --emax 0.012 \
  --report out/bunny-report.json --log out/bunny-log.csv || status=$?
echo
echo "demo: output mesh  $(pwd)/out/bunny-remeshed.ply"
echo "demo: report       $(pwd)/out/bunny-report.json"
echo "demo: iteration log $(pwd)/out/bunny-log.csv"
case $status in
  0) echo "demo: every output edge is inside the interval" ;;
  3) echo "demo: finished, but some edges are outside the interval (listed in the report)" ;;
  *) echo "demo: failed with status $status"; exit "$status" ;;
esac
