#!/usr/bin/env bash
# expect_success.sh REGEX COMMAND...: passes when COMMAND exits 0, prints no validation message
# and its output matches REGEX (ctest's PASS_REGULAR_EXPRESSION alone would ignore the exit code).
# EXPECT_ALSO (environment), when set, is a second regex the output must match as well.
set -u
regex=$1
shift
output=$("$@" 2>&1)
rc=$?
echo "$output"
echo "exit code: $rc"
if [ "$rc" -ne 0 ]; then echo "FAIL: exit code $rc"; exit 1; fi
if grep -q "vulkan validation" <<<"$output"; then echo "FAIL: validation messages"; exit 1; fi
if ! grep -Eq "$regex" <<<"$output"; then echo "FAIL: output does not match /$regex/"; exit 1; fi
if [ -n "${EXPECT_ALSO:-}" ] && ! grep -Eq "$EXPECT_ALSO" <<<"$output"; then echo "FAIL: output does not match /$EXPECT_ALSO/"; exit 1; fi
echo "PASS"
