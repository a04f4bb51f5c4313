#!/usr/bin/env bash
# lod_within_flip.sh FLIP GOLDEN BOUND OUTDIR SANDBOX ARGS...: runs the sandbox (LODs on) into
# OUTDIR; fails unless it drew fewer triangles than the full-detail mesh (the golden's frame,
# rendered without LODs) and its frame is within mean FLIP BOUND of GOLDEN.
set -eu
flip=$1 golden=$2 bound=$3 out=$4
shift 4
log=$("$@" --out "$out")
echo "$log"
triangles=$(echo "$log" | sed -n 's/.* \([0-9][0-9]*\) triangles).*/\1/p' | tail -1)
full=$("$@" --out "$out-full" --lod-bias 1e6 | sed -n 's/.* \([0-9][0-9]*\) triangles).*/\1/p' | tail -1)
echo "triangles: $triangles with LODs, $full at full detail"
if [ -z "$triangles" ] || [ -z "$full" ] || [ "$triangles" -ge "$full" ]; then
  echo "FAILURE: the LODs drew no fewer triangles"
  exit 1
fi
"$flip" "$golden" "$out/frame.png" --max-mean "$bound"
