#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz with clang (ASan+UBSan) and runs each from its seed corpus.
# Usage: tools/fuzz.sh [--seconds S | --runs N] [harness...]    (default: --seconds 60, every harness)
# Harnesses: obj ply off stl soup. A crash, a run over 10 s or over 2 GB stops the harness and fails the
# script; libFuzzer leaves the input that did it in the work folder, named crash-*, timeout-* or oom-*.
# New corpus entries go to the work folder (EVENMESH_FUZZ_WORK, default build-fuzz/work), never into
# tests/fuzz/corpus.
set -euo pipefail
cd "$(dirname "$0")/.."
limit=(-max_total_time=60)
if [ "${1:-}" = "--seconds" ]; then limit=(-max_total_time="$2"); shift 2
elif [ "${1:-}" = "--runs" ]; then limit=(-runs="$2"); shift 2
fi
harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && harnesses=(obj ply off stl soup)

tools/setup.sh --packages-only clang-14 libclang-rt-14-dev
if [ ! -f build-fuzz/CMakeCache.txt ]; then
  cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++-14 -DEVENMESH_FUZZ=ON \
    -DEVENMESH_BUILD_TESTS=OFF -DEVENMESH_BUILD_BENCH=OFF >/dev/null
fi
cmake --build build-fuzz --target fuzzers -j"$(nproc)" >/dev/null

work="${EVENMESH_FUZZ_WORK:-build-fuzz/work}"
status=0
for h in "${harnesses[@]}"; do
  mkdir -p "$work/$h/corpus"
  cp -n tests/fuzz/corpus/"$h"/* "$work/$h/corpus/" 2>/dev/null || true
  echo "fuzz: $h (${limit[*]})"
  if (cd "$work/$h" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
        "$OLDPWD/build-fuzz/tests/fuzz/fuzz_$h" corpus "${limit[@]}" -timeout=10 -rss_limit_mb=2048 \
        -max_len=65536 -print_final_stats=1 > log.txt 2>&1); then
    grep -E "^stat::number_of_executed_units|^Done" "$work/$h/log.txt" | tr '\n' ' '; echo
  else
    status=1
    tail -40 "$work/$h/log.txt"
    echo "fuzz: $h FAILED; reproducer in $work/$h (crash-*, timeout-*, oom-*)"
  fi
done
exit $status
