#!/usr/bin/env bash
# Bit for bit across a change: the images of every test labelled `golden` (tests/CMakeLists.txt),
# compared with no threshold at all (HALOGEN_GOLDEN_STRICT=1, tests/support/golden.cpp), against
# a set rendered before the change instead of tests/golden (whose files are kept while within
# their thresholds, so they need not be exact). For refactors that must not change a pixel (the
# MSAA path at one sample, docs/plans/msaa.md):
#   tools/golden-identity.sh record DIR   on the commit before: every golden test's image into DIR
#   tools/golden-identity.sh check DIR    on the change: fails naming each image that differs
# Both use the build in build/ (HALOGEN_BUILD_DIR); build it first (tools/build.sh).
# The replays' marker frames (label `golden` too) keep their own thresholds.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${HALOGEN_BUILD_DIR:-$root/build}
mode=${1:-} dir=${2:-}
if [ -z "$dir" ] || { [ "$mode" != record ] && [ "$mode" != check ]; }; then
  echo "usage: tools/golden-identity.sh record|check DIR" >&2
  exit 2
fi
dir=$(mkdir -p "$dir" && cd "$dir" && pwd)
if [ "$mode" = record ]; then
  rm -f "$dir"/*.png
  HALOGEN_GOLDEN_DIR="$dir" HALOGEN_GOLDEN_STRICT=1 HALOGEN_UPDATE_GOLDENS=1 \
    ctest --test-dir "$build" -L '^golden$' --parallel "$(nproc)" >/dev/null
  echo "golden-identity: recorded $(ls "$dir"/*.png | wc -l) images in $dir"
else
  HALOGEN_GOLDEN_DIR="$dir" HALOGEN_GOLDEN_STRICT=1 \
    ctest --test-dir "$build" -L '^golden$' --parallel "$(nproc)" --output-on-failure
  echo "golden-identity: every golden image is bit for bit the one in $dir"
fi
