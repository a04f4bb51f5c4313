#!/usr/bin/env bash
# msaa_auto.sh SANDBOX OUT: the sandbox's --msaa auto (MSAA's default from measurement,
# render::pick_sample_count). A budget no frame fits keeps one sample and measures no other
# count; a budget every frame fits takes the largest count the device has up to 8 (4 on
# lavapipe, 1 where it has only 1x). Each run's choice is the summary's "msaa". Fails on any
# validation message.
set -euo pipefail
sandbox=$1 out=$2
run() {  # run BUDGET DIR: prints the "msaa auto:" line
  local log
  log=$("$sandbox" --headless --msaa auto --target-frame-ms "$1" --frames 1 --width 160 --height 90 --out "$2" 2>&1)
  if grep -q "vulkan validation" <<<"$log"; then echo "$log"; echo "FAIL: validation messages"; exit 1; fi
  grep "msaa auto:" <<<"$log"
}
tight=$(run 0.001 "$out/tight")
echo "$tight"
[[ $tight =~ took\ 1x\ [0-9]+\ ms\ against.*:\ 1\ sample$ ]] || { echo "FAIL: a budget no frame fits measured more or kept more"; exit 1; }
grep -q '"msaa": 1,' "$out/tight/summary.json" || { echo "FAIL: summary.json does not say 1"; exit 1; }
loose=$(run 9000 "$out/loose")
echo "$loose"
largest=$(grep -o '[0-9]x ' <<<"$loose" | tail -1 | tr -d 'x ')
chosen=$(sed -n 's/.*budget: \([0-9]*\) sample.*/\1/p' <<<"$loose")
[ "$chosen" = "$largest" ] || { echo "FAIL: chose $chosen, the largest measured is $largest"; exit 1; }
grep -q "\"msaa\": $chosen," "$out/loose/summary.json" || { echo "FAIL: summary.json does not say $chosen"; exit 1; }
echo PASS
