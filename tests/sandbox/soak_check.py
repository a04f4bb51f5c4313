#!/usr/bin/env python3
"""soak_check.py SOAK_JSON [RSS_BOUND_MIB] [TIME_RATIO]: the soak's leak check (issue 25).

halogen_sandbox --soak-every N writes soak.json: every N frames the resident memory, the live
Vulkan objects by kind and the median frame time of the last N frames. After a warm-up (the
first quarter of the samples: pipelines made on first use, buffers grown to the level's needs),
the run must be flat:
  - every kind of Vulkan object keeps its count (a leak of one object per frame, or per spawned
    light or decal, shows at once);
  - resident memory grows by at most RSS_BOUND_MIB (default 32) from the end of the warm-up to the
    last sample: allocator noise, the script heap's swings, and a step of about 15 MiB that
    some runs take once in their first 250 frames (run 2 of docs/BENCHMARKS.md "Soak": 400 MiB
    where run 1 stayed at 385; a worker's malloc arena is the likely cause, not proven). A leak
    of 70 KiB a frame fails the 600-frame test;
  - with TIME_RATIO given (the benchmark's use, not the test's: a timed test on a shared machine
    fails for the machine's reasons), the last window's median frame time is at most TIME_RATIO
    times the warm-up's. The frame time is always printed.
Exits 1 with the figures when one fails."""
import json
import sys


def main():
    path = sys.argv[1]
    rss_bound = float(sys.argv[2]) if len(sys.argv) > 2 else 32.0
    time_ratio = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0
    soak = json.load(open(path))
    samples = soak["samples"]
    if len(samples) < 8:
        print(f"FAIL: {path} has {len(samples)} samples, the check needs at least 8")
        return 1
    warm = samples[len(samples) // 4]
    last = samples[-1]
    failures = []
    for kind, count in warm["vulkan_objects"].items():
        counts = [s["vulkan_objects"][kind] for s in samples[len(samples) // 4:]]
        if any(c != count for c in counts):
            failures.append(f"{kind}: {count} after warm-up, then {counts}")
    growth = last["rss_mib"] - warm["rss_mib"]
    if growth > rss_bound:
        failures.append(f"resident memory grew {growth:.1f} MiB ({warm['rss_mib']:.1f} -> {last['rss_mib']:.1f}), "
                        f"bound {rss_bound} MiB")
    if time_ratio > 0 and warm["frame_ms_median"] > 0 and last["frame_ms_median"] > time_ratio * warm["frame_ms_median"]:
        failures.append(f"frame time {warm['frame_ms_median']:.1f} -> {last['frame_ms_median']:.1f} ms, "
                        f"more than {time_ratio}x")
    print(f"{len(samples)} samples every {soak['every']} frames at {soak['width']}x{soak['height']}: "
          f"Vulkan objects {warm['vulkan_objects']['total']} -> {last['vulkan_objects']['total']}, "
          f"resident {warm['rss_mib']:.1f} -> {last['rss_mib']:.1f} MiB, "
          f"frame {warm['frame_ms_median']:.1f} -> {last['frame_ms_median']:.1f} ms")
    for f in failures:
        print("FAIL:", f)
    if not failures:
        print("PASS: flat after warm-up")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
