#!/usr/bin/env bash
# README command 2 (and what .ci/run calls): set up, build, and run the whole test suite.
#   scripts/test.sh [ctest options, e.g. -L unit]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/scripts/setup.sh" --test-tools
ctest --test-dir "$here/build" --output-on-failure -j "$(nproc)" "$@"
