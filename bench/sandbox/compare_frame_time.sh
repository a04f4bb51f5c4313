#!/usr/bin/env bash
# compare_frame_time.sh BASE_SANDBOX NEW_SANDBOX [RUNS] [FRAMES] [SIZES...]
# Side by side on this machine: runs two halogen_sandbox builds alternately (base, new, base,
# new, ...) over the demo replay, headless, at each size (default 640x360 1280x720), and prints
# each run's median frame time and per-pass GPU medians from its summary.json, then the median
# over runs and the ratio new / base. Alternating keeps the machine's load shift (this machine
# is shared) from landing on one build only. Used for docs/BENCHMARKS.md "Frame graph" and
# "Frames in flight". BASE_ARGS and NEW_ARGS (environment) add arguments to each side's runs, so
# one build can be compared with itself: BASE_ARGS="--frames-in-flight 1" NEW_ARGS="--frames-in-flight 2".
# METRIC (environment) picks the summary.json figure: frame_ms_median (default: submit to fence,
# per frame), frame_interval_ms_median (wall time between frames finishing: throughput; builds
# with frames in flight only) or wall_ms_per_frame (the whole process's wall time over the frame
# count, start-up and loading included: comparable across any two builds).
set -euo pipefail
base=$1
new=$2
runs=${3:-3}
frames=${4:-120}
shift $(( $# < 4 ? $# : 4 ))
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(640x360 1280x720)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for size in "${sizes[@]}"; do
  w=${size%x*}
  h=${size#*x}
  for r in $(seq 1 "$runs"); do
    for which in base new; do
      bin=$base
      args=${BASE_ARGS:-}
      [ "$which" = new ] && bin=$new && args=${NEW_ARGS:-}
      start=$(date +%s.%N)
      # shellcheck disable=SC2086  # the extra arguments split into words on purpose
      "$bin" --headless --width "$w" --height "$h" --frames "$frames" --out "$out/$which-$size-$r" $args >/dev/null
      end=$(date +%s.%N)
      python3 -c "
import json, sys
s = json.load(open(sys.argv[1]))
s['wall_ms_per_frame'] = 1000.0 * (float(sys.argv[7]) - float(sys.argv[6])) / int(sys.argv[8])
print(sys.argv[2], sys.argv[3], sys.argv[4], round(s[sys.argv[5]], 2))" \
        "$out/$which-$size-$r/summary.json" "$size" "$which" "$r" "${METRIC:-frame_ms_median}" "$start" "$end" "$frames"
    done
  done
done | tee "$out/runs.txt"
python3 - "$out/runs.txt" <<'PY'
import statistics, sys, collections
runs = collections.defaultdict(list)
for line in open(sys.argv[1]):
    size, which, _, ms = line.split()
    runs[(size, which)].append(float(ms))
for size in sorted({k[0] for k in runs}, key=lambda s: int(s.split('x')[0])):
    b, n = statistics.median(runs[(size, 'base')]), statistics.median(runs[(size, 'new')])
    print(f"{size}: base median {b:.1f} ms, new median {n:.1f} ms, new/base {n / b:.3f} "
          f"(runs: base {runs[(size, 'base')]}, new {runs[(size, 'new')]})")
PY
