#!/usr/bin/env bash
# The one way goldens change: re-runs the tests labelled `golden` (tests/CMakeLists.txt) with
# HALOGEN_UPDATE_GOLDENS=1, which rewrites tests/golden/*.png and prints, per golden, whether it
# is new, unchanged within thresholds, or changed (with the figures), followed by each test's
# verdict. A test that fails any other assertion fails the run: the script names it, exits
# non-zero, and its golden may have been rewritten all the same (check before committing).
# Review `git diff --stat tests/golden` after.
# The replays in tests/replays are refreshed by `halogen_replay update` (their state hashes
# re-recorded, their marker goldens rewritten where they changed beyond their thresholds).
# Usage: tools/update-goldens.sh [ctest -R regex]   (default: every golden test and every
#        replay; with a regex, only the golden tests and replays whose names match)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/build.sh"
build=${HALOGEN_BUILD_DIR:-$root/build}
log=$(mktemp)
trap 'rm -f "$log"' EXIT
failed=0
status=0
HALOGEN_UPDATE_GOLDENS=1 ctest --test-dir "$build" -L '^golden$' -R "${1:-.}" -V >"$log" 2>&1 || status=$?
# Each golden's line and each test's verdict (ctest -V prefixes a test's output with its number).
grep -E "golden .*: (new|changed|unchanged|replaced)|Test +#[0-9]+: " "$log" || true
verdicts="Test +#[0-9]+: .*(Passed|Failed|Not Run|Exception|Timeout)"
ran=$(grep -Ec "$verdicts" "$log" || true)
if [ "$status" -ne 0 ]; then
  echo "update-goldens: FAILED: these golden tests failed (ctest exit $status); goldens they wrote may be wrong:"
  grep -E "Test +#[0-9]+: " "$log" | grep -Ev "Passed" | grep -E "$verdicts" || tail -20 "$log"
  # The end of each failing test's own output.
  for n in $(grep -E "Test +#[0-9]+: " "$log" | grep -Ev "Passed" | grep -E "$verdicts" | sed -E 's/.*Test +#([0-9]+):.*/\1/'); do
    echo "--- test #$n, last lines:"
    grep -E "^$n: " "$log" | tail -15
  done
  failed=1
fi
replays=0
# Each replay's goldens (tests/replays/NAME), and the goldens of the same replay seen through a
# post file (tests/replays/NAME_graded, whose checks.json names it).
for goldens in "$root"/tests/replays/*/; do
  name=$(basename "$goldens")
  replay=$root/tests/replays/${name%_graded}.hreplay
  if [ ! -f "$replay" ]; then continue; fi
  if [ -n "${1:-}" ] && ! grep -Eq "$1" <<<"Replay.$name"; then continue; fi
  replays=$((replays + 1))
  rc=0
  output=$("$build/sandbox/halogen_replay" update "$replay" --goldens "$root/tests/replays/$name" 2>&1) || rc=$?
  grep -v "^halogen info" <<<"$output" || true
  if [ "$rc" -ne 0 ]; then
    echo "update-goldens: FAILED: halogen_replay update $replay exited $rc"
    failed=1
  fi
done
if [ "$ran" -eq 0 ] && [ "$replays" -eq 0 ]; then
  echo "update-goldens: FAILED: no golden test and no replay matches '${1:-.}'"
  failed=1
fi
git -C "$root" status --short tests/golden tests/replays
if [ "$failed" -ne 0 ]; then exit 1; fi
echo "update-goldens: $ran golden tests and $replays replays, all passed"
