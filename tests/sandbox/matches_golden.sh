#!/usr/bin/env bash
# matches_golden.sh GOLDEN OUTDIR SANDBOX ARGS...: runs the sandbox headless into OUTDIR and
# compares OUTDIR/frame.png with GOLDEN using the harness's thresholds (docs in
# tests/support/include/halogen/testing/golden.h) through OpenImageIO's idiff.
set -eu
golden=$1 out=$2
shift 2
"$@" --out "$out"
idiff -fail 0.02 -failpercent 0.1 -hardfail 0.25 "$out/frame.png" "$golden"
