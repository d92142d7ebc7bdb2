#!/usr/bin/env bash
# README command 2 (and what .ci/run calls): set up, build, and run the whole test suite.
#   scripts/test.sh [--sanitize] [ctest options, e.g. -L unit]
# --sanitize: a separate build (build-sanitize/, RelWithDebInfo) with AddressSanitizer, LeakSanitizer and
# UndefinedBehaviorSanitizer, and the suite run on it; any sanitizer report fails the test that caused it.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  bash "$here/scripts/setup.sh" --test-tools --deps-only
  build="$here/build-sanitize"
  cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTDB_SANITIZE=ON >&2
  cmake --build "$build" -j "$(nproc)" >&2
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
  export LSAN_OPTIONS="suppressions=$here/scripts/sanitizer-suppressions.txt:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)" "$@"
  exit
fi
bash "$here/scripts/setup.sh" --test-tools
ctest --test-dir "$here/build" --output-on-failure -j "$(nproc)" "$@"
