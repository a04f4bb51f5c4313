#!/usr/bin/env bash
# expect_failure.sh REGEX COMMAND...: passes when COMMAND exits non-zero without a crash
# (no signal) and its output matches REGEX. Used for the bad-input checks of the executables.
set -u
regex=$1
shift
output=$("$@" 2>&1)
rc=$?
echo "$output"
echo "exit code: $rc"
if [ "$rc" -eq 0 ]; then echo "FAIL: expected a non-zero exit"; exit 1; fi
if [ "$rc" -ge 128 ]; then echo "FAIL: crashed (signal $((rc - 128)))"; exit 1; fi
if ! grep -Eq "$regex" <<<"$output"; then echo "FAIL: output does not match /$regex/"; exit 1; fi
echo "PASS"
