#!/usr/bin/env bash
# The sanitizer tier: builds the unit and CLI tests with AddressSanitizer and UndefinedBehaviorSanitizer
# (-O1, leak detection on, assertions on: no NDEBUG, so the brute-force tests take their small sizes) in
# build-sanitize and runs them. Any report fails its test: UBSan halts on the
# first error, ASan on every error it knows. Tests too slow under the sanitizers are listed, with the reason,
# in tests/no_sanitizer.txt; the script names them before it runs the others, so none is skipped silently.
# Usage: tools/sanitize.sh [ctest args...]
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh --packages-only
dir=build-sanitize
if [ ! -f "$dir/CMakeCache.txt" ]; then
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1" \
    -DEVENMESH_SANITIZE=address,undefined -DEVENMESH_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$dir" -j"$(nproc)" 2>&1 | grep -E "error" || true
cmake --build "$dir" -j"$(nproc)" >/dev/null
# The tests listed in tests/no_sanitizer.txt (with the reason) are left out, and named here.
names=$(sed -e 's/#.*//' -e 's/[[:space:]]//g' tests/no_sanitizer.txt | grep -v '^$')
echo "sanitize: not run under the sanitizers (tests/no_sanitizer.txt; they run in tools/test.sh):"
echo "$names" | sed 's/^/  /'
exclude="^($(echo "$names" | sed 's/\./\\./g' | paste -sd'|'))\$"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# The whole-model tier (label model) is left out too: it is not in the Release suite either.
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" -E "$exclude" -LE model "$@"
