#!/usr/bin/env bash
# The one way goldens change: re-runs the golden tests with HALOGEN_UPDATE_GOLDENS=1, which
# rewrites tests/golden/*.png and prints, per golden, whether it is new, unchanged within
# thresholds, or changed (with the figures). Review `git diff --stat tests/golden` after.
# Usage: tools/update-goldens.sh [ctest -R regex]   (default: every test; only golden checks write)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/build.sh"
build=${HALOGEN_BUILD_DIR:-$root/build}
HALOGEN_UPDATE_GOLDENS=1 ctest --test-dir "$build" -R "${1:-.}" --output-on-failure -V | grep -E "golden .*: (new|changed|unchanged|replaced)" || true
git -C "$root" status --short tests/golden
