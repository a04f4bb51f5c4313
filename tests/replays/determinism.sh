#!/usr/bin/env bash
# determinism.sh TOOL REPLAY GOLDENS OUT: the replay's determinism matrix, frame half. Runs
# `TOOL check` twice in separate processes: 1 job worker with LP_NUM_THREADS=1 (lavapipe
# rasterising on one thread) and 1 frame in flight, then 3 workers with LP_NUM_THREADS=2 and 2
# frames in flight (the simulation runs on while the device renders a marker's frame). Both must
# pass, and their per-tick state hashes and marker frames must be byte-identical.
set -u
tool=$1 replay=$2 goldens=$3 out=$4
rm -rf "$out" && mkdir -p "$out"
run() {  # run NAME WORKERS LP_THREADS FRAMES_IN_FLIGHT
  LP_NUM_THREADS=$3 "$tool" check "$replay" --goldens "$goldens" --workers "$2" --frames-in-flight "$4" \
    --frames-out "$out/$1" --hashes-out "$out/$1.hashes" > "$out/$1.log" 2>&1
  local rc=$?
  cat "$out/$1.log"
  if [ $rc -ne 0 ]; then echo "FAIL: $1 (workers $2, LP_NUM_THREADS $3, $4 frames in flight) exited $rc"; exit 1; fi
}
run a 1 1 1
run b 3 2 2
if ! cmp "$out/a.hashes" "$out/b.hashes"; then echo "FAIL: the state hashes differ"; exit 1; fi
frames=0
for f in "$out"/a/*.png; do
  frames=$((frames + 1))
  if ! cmp "$f" "$out/b/$(basename "$f")"; then echo "FAIL: $(basename "$f") differs between the runs"; exit 1; fi
done
if [ $frames -eq 0 ]; then echo "FAIL: no frames captured"; exit 1; fi
echo "PASS: $(wc -l < "$out/a.hashes") tick hashes and $frames frames identical (1 worker/LP_NUM_THREADS=1/1 frame in flight vs 3 workers/LP_NUM_THREADS=2/2 frames in flight)"
