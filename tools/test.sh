#!/usr/bin/env bash
# README's test command: install what is missing, configure, build, and run every test under
# ctest (the render tests run with the Vulkan validation layer on and fail on any error).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/build.sh"
build=${HALOGEN_BUILD_DIR:-$root/build}
ctest --test-dir "$build" --output-on-failure --parallel "$(nproc)" "$@"
