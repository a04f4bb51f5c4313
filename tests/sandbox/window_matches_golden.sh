#!/usr/bin/env bash
# window_matches_golden.sh GOLDEN SHOT SANDBOX ARGS...: runs the sandbox in window mode (ctest
# runs this under xvfb-run), has it write its last window image to SHOT and close, then
# compares SHOT with GOLDEN (the headless golden of the same frames: window mode must draw
# exactly what headless mode draws). Fails on a non-zero exit or any validation message.
set -u
golden=$1 shot=$2
shift 2
rm -f "$shot"
output=$("$@" --screenshot "$shot" 2>&1)
rc=$?
echo "$output"
if [ "$rc" -ne 0 ]; then echo "FAIL: exit code $rc"; exit 1; fi
if grep -q "vulkan validation" <<<"$output"; then echo "FAIL: validation messages"; exit 1; fi
if ! grep -q "window closed" <<<"$output"; then echo "FAIL: the window did not close cleanly"; exit 1; fi
if grep -q -- "--resize-test" <<<"$*" && ! grep -q "resized back" <<<"$output"; then echo "FAIL: no resize happened"; exit 1; fi
idiff -fail 0.02 -failpercent 0.1 -hardfail 0.25 "$shot" "$golden"
