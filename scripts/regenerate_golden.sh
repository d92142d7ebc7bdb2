#!/usr/bin/env bash
# Rewrite the golden metrics of tests/regression/golden/ from the current build, then show their diff for review.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/scripts/setup.sh"
TDB_REGENERATE_GOLDEN=1 "$here/build/tests/paper_regression_test" >/dev/null
git -C "$here" diff --stat -- tests/regression/golden
