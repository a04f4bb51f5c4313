#!/usr/bin/env bash
# README's test command: install what is missing, configure, build, and run every test under
# ctest (the render tests run with the Vulkan validation layer on and fail on any error), then
# the sanitizer builds and the fuzzers (tools/sanitize.sh).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/build.sh"
build=${HALOGEN_BUILD_DIR:-$root/build}
ctest --test-dir "$build" --output-on-failure --parallel "$(nproc)" "$@"
# Sanitizers and fuzzing (docs/SECURITY.md); HALOGEN_SANITIZERS=0 skips them.
"$root/tools/sanitize.sh"
