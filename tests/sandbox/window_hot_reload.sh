#!/usr/bin/env bash
# window_hot_reload.sh LEVELS_DIR SCRATCH SANDBOX ARGS...: plays a copy of the example glTF level
# (blockout.json, .gltf, .bin, and the decal set) in window mode (ctest runs this under xvfb-run) with a reload
# look every frame, breaks the level file on disk, waits for the error naming it, then saves a
# good edit and waits for the reload; the run must then close cleanly, without a validation
# message. Each wait gives up after 120 s.
set -u
levels=$1 scratch=$2
shift 2
rm -rf "$scratch"
mkdir -p "$scratch/levels"
cp "$levels/blockout.json" "$levels/blockout.gltf" "$levels/blockout.bin" "$scratch/levels/"
cp -r "$levels/../decals" "$scratch/decals"  # the decal set the level file names (../decals)
log="$scratch/run.log"
stdbuf -oL "$@" --scene "$scratch/levels/blockout.json" >"$log" 2>&1 &
pid=$!
wait_for() {  # wait_for REGEX WHAT
  for _ in $(seq 1200); do
    if grep -Eq "$1" "$log"; then return 0; fi
    if ! kill -0 "$pid" 2>/dev/null; then break; fi
    sleep 0.1
  done
  cat "$log"
  echo "FAIL: $2"
  kill "$pid" 2>/dev/null
  exit 1
}
wait_for "^hot reload: watching [0-9]+ files of '.*blockout.json' every 1 frames" "the sandbox did not watch the level"
echo '{"gltf_level": "blockout.gltf", "seed": ' >"$scratch/levels/blockout.json"  # saved half-way
wait_for "error: level '.*blockout.json' not reloaded, the running level is kept: scene '.*blockout.json' is not valid JSON" \
  "the broken edit was not reported"
sed 's/"seed": 11/"seed": 12/' "$levels/blockout.json" >"$scratch/levels/blockout.json"
wait_for "level '.*blockout.json' reloaded \\(changed: .*blockout.json\\)" "the fixed edit was not reloaded"
wait "$pid"
rc=$?
cat "$log"
if [ "$rc" -ne 0 ]; then echo "FAIL: exit code $rc"; exit 1; fi
if grep -q "vulkan validation" "$log"; then echo "FAIL: validation messages"; exit 1; fi
if ! grep -q "window closed" "$log"; then echo "FAIL: the window did not close cleanly"; exit 1; fi
echo "PASS"
