#!/usr/bin/env bash
# Sets up and builds evenmesh, then runs the test suite: every test but the whole-model tier (CTest label
# `model`: real models at the benchmarks' resolutions, minutes each on CI's machines).
# Usage: tools/test.sh [--models] [ctest args...]
#   --models  runs the whole-model tier instead (about a minute on 2 cores): before a change to the method is
#             merged, beside bench/peers/fidelity.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
tier=(-LE model)
if [ "${1:-}" = "--models" ]; then
  tier=(-L model)
  shift
fi
tools/setup.sh build
ctest --test-dir build --output-on-failure -j"$(nproc)" "${tier[@]}" "$@"
