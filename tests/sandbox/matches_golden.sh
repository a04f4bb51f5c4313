#!/usr/bin/env bash
# matches_golden.sh GOLDEN OUTDIR SANDBOX ARGS...: runs the sandbox headless into OUTDIR and
# compares OUTDIR/frame.png with GOLDEN using the harness's thresholds (docs in
# tests/support/include/halogen/testing/golden.h) through OpenImageIO's idiff.
# HALOGEN_UPDATE_GOLDENS=1 (tools/update-goldens.sh) writes the golden instead.
set -eu
golden=$1 out=$2
shift 2
"$@" --out "$out"
if [ "${HALOGEN_UPDATE_GOLDENS:-0}" = 1 ]; then
  if idiff -fail 0.02 -failpercent 0.1 -hardfail 0.25 "$out/frame.png" "$golden" >/dev/null 2>&1; then
    echo "golden $golden: unchanged within thresholds, kept"
  else
    cp "$out/frame.png" "$golden"
    echo "updated golden $golden: changed or new"
  fi
  exit 0
fi
idiff -fail 0.02 -failpercent 0.1 -hardfail 0.25 "$out/frame.png" "$golden"
