#!/usr/bin/env bash
# record_then_replay.sh SANDBOX OUT: the sandbox's own recording path. Records 40 headless frames
# of the demo autopilot (79 ticks, with their state hashes) with --record, then plays the file
# back with --replay: it must match the recording at every tick.
set -u
sandbox=$1 out=$2
rm -rf "$out" && mkdir -p "$out"
"$sandbox" --headless --autopilot --frames 40 --width 64 --height 64 --record "$out/run.hreplay" --out "$out/a" \
  > "$out/record.log" 2>&1 || { cat "$out/record.log"; echo "FAIL: recording"; exit 1; }
grep -q "recorded 78 ticks" "$out/record.log" || { cat "$out/record.log"; echo "FAIL: not 78 ticks recorded"; exit 1; }
"$sandbox" --headless --replay "$out/run.hreplay" --width 64 --height 64 --out "$out/b" > "$out/replay.log" 2>&1 \
  || { cat "$out/replay.log"; echo "FAIL: replaying"; exit 1; }
cat "$out/replay.log"
grep -q "the state matched the recording at all 78 ticks" "$out/replay.log" || { echo "FAIL: no match"; exit 1; }
echo PASS
