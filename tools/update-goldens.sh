#!/usr/bin/env bash
# The one way goldens change: re-runs the golden tests with HALOGEN_UPDATE_GOLDENS=1, which
# rewrites tests/golden/*.png and prints, per golden, whether it is new, unchanged within
# thresholds, or changed (with the figures). Review `git diff --stat tests/golden` after.
# The replays in tests/replays are refreshed by `halogen_replay update` (their state hashes
# re-recorded, their marker goldens rewritten where they changed beyond their thresholds).
# Usage: tools/update-goldens.sh [ctest -R regex]   (default: every test and every replay;
#        with a regex, only the golden tests and replays whose names match)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/build.sh"
build=${HALOGEN_BUILD_DIR:-$root/build}
HALOGEN_UPDATE_GOLDENS=1 ctest --test-dir "$build" -R "${1:-.}" --output-on-failure -V | grep -E "golden .*: (new|changed|unchanged|replaced)" || true
for replay in "$root"/tests/replays/*.hreplay; do
  name=$(basename "$replay" .hreplay)
  if [ -n "${1:-}" ] && ! grep -Eq "$1" <<<"Replay.$name"; then continue; fi
  "$build/sandbox/halogen_replay" update "$replay" --goldens "$root/tests/replays/$name" 2>&1 | grep -v "^halogen info"
done
git -C "$root" status --short tests/golden tests/replays
