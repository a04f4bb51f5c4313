#!/usr/bin/env bash
# rerun_goldens.sh CTEST BUILD NAMES: Goldens.HoldWithOneLavapipeThread. Reruns every test that
# carries the ctest label `golden` (tests/CMakeLists.txt, halogen_golden_tests) in this build,
# with the environment it is given (LP_NUM_THREADS=1: lavapipe rasterises on one thread).
# Fails when a name in NAMES (the GoogleTest golden tests named in CMake) is no test, when the
# label selects no test, or when any of them fails.
set -u
ctest=$1 build=$2 names=$3
listed=$("$ctest" --test-dir "$build" -N -L '^golden$' 2>&1)
missing=0
while IFS= read -r name; do
  [ -n "$name" ] || continue
  if ! grep -Eq "Test +#[0-9]+: $name\$" <<<"$listed"; then
    echo "FAIL: '$name' is named in a halogen_golden_tests call but no test labelled golden has that name"
    missing=1
  fi
done < "$names"
[ "$missing" -eq 0 ] || exit 1
count=$(grep -Ec "Test +#[0-9]+: " <<<"$listed")
echo "rerunning the $count tests labelled golden with LP_NUM_THREADS=${LP_NUM_THREADS:-unset}"
"$ctest" --test-dir "$build" -L '^golden$' --no-tests=error --output-on-failure
rc=$?
[ "$rc" -eq 0 ] && echo "PASS: $count golden tests" || echo "FAIL: ctest -L golden exited $rc"
exit "$rc"
