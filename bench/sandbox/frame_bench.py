#!/usr/bin/python3
"""The frame benchmark (issue 19): two configurations of the sandbox side by side over the demo
replay, headless, alternating runs (base, new, base, new, ...) so the machine's load shifts land on
both. Per size: each run's per-frame times from its summary.json; over all runs of a side the
median and p95 frame time, the median interval between finished frames and each pass's median
GPU time; the ratio new / base. Writes the JSON and a plot of frame time over the replay.

  /usr/bin/python3 bench/sandbox/frame_bench.py --sandbox build/sandbox/halogen_sandbox \
      --base-args="--lod-bias 1e6" --new-args="" --runs 3 --out bench/sandbox/results/frame_bench
  /usr/bin/python3 bench/sandbox/frame_bench.py --replot bench/sandbox/results/frame_bench

(Debian's /usr/bin/python3 has python3-matplotlib for the plot.)

Base and new may be two builds (--base-sandbox) or one build with two sets of arguments (the
defaults before and after a change that has a switch). Used for docs/BENCHMARKS.md "Frame
benchmark".
"""
import argparse
import json
import os
import shlex
import statistics
import subprocess
import sys
import tempfile


def percentile(values, q):
    s = sorted(values)
    if not s:
        return 0.0
    k = (len(s) - 1) * q
    lo, hi = int(k), min(int(k) + 1, len(s) - 1)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)


def run(binary, args, size, frames, out):
    w, h = size.split("x")
    cmd = [binary, "--headless", "--width", w, "--height", h, "--out", out] + shlex.split(args)
    if frames:
        cmd += ["--frames", str(frames)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def summarise(runs):
    frames = [t for r in runs for t in r["frame_ms"]]
    intervals = [t for r in runs for t in r["frame_interval_ms"]]
    passes = {}
    for r in runs:
        for name, times in r["pass_gpu_ms"].items():
            passes.setdefault(name, []).extend(times)
    return {
        "frames": len(frames),
        "frame_ms_median": statistics.median(frames),
        "frame_ms_p95": percentile(frames, 0.95),
        "frame_interval_ms_median": statistics.median(intervals),
        "run_medians_ms": [statistics.median(r["frame_ms"]) for r in runs],
        "pass_gpu_ms_median": {n: statistics.median(t) for n, t in passes.items() if max(t) > 0.0},
        # Frame time over the replay: per frame, the median over the runs.
        "frame_ms_by_frame": [statistics.median(ts) for ts in zip(*[r["frame_ms"] for r in runs])],
    }


def plot(result, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no plot", file=sys.stderr)
        return
    sizes = list(result["sizes"].keys())
    fig, axes = plt.subplots(len(sizes), 1, figsize=(9, 3.2 * len(sizes)), squeeze=False)
    for ax, size in zip(axes[:, 0], sizes):
        for side, style in (("base", "-"), ("new", "-")):
            s = result["sizes"][size][side]
            ax.plot(s["frame_ms_by_frame"], style, label="%s (%s): median %.1f ms" % (side, result[side + "_args"] or "defaults", s["frame_ms_median"]))
        ax.axhline(33.3, color="grey", linestyle=":", label="30 fps")
        ax.set_title("%s, demo replay, median of %d runs per frame" % (size, result["runs"]))
        ax.set_xlabel("frame")
        ax.set_ylabel("frame time (ms)")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--replot", metavar="OUT", help="only draw OUT.png again from OUT.json")
    p.add_argument("--sandbox", help="the new side's halogen_sandbox")
    p.add_argument("--base-sandbox", help="the base side's build (default: the same binary)")
    p.add_argument("--base-args", default="")
    p.add_argument("--new-args", default="")
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--frames", type=int, default=0, help="frames per run (0: the whole replay)")
    p.add_argument("--sizes", nargs="+", default=["640x360", "1280x720"])
    p.add_argument("--out", help="writes OUT.json and OUT.png")
    a = p.parse_args()
    if a.replot:
        with open(a.replot + ".json") as f:
            plot(json.load(f), a.replot + ".png")
        return
    if not a.sandbox or not a.out:
        p.error("--sandbox and --out are required")
    result = {"runs": a.runs, "base_args": a.base_args, "new_args": a.new_args,
              "base_sandbox": a.base_sandbox or a.sandbox, "new_sandbox": a.sandbox, "sizes": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for size in a.sizes:
            runs = {"base": [], "new": []}
            for r in range(a.runs):
                for side in ("base", "new"):
                    binary = (a.base_sandbox or a.sandbox) if side == "base" else a.sandbox
                    args = a.base_args if side == "base" else a.new_args
                    s = run(binary, args, size, a.frames, os.path.join(tmp, "%s-%s-%d" % (side, size, r)))
                    runs[side].append(s)
                    print("%s %s run %d: median %.1f ms" % (size, side, r + 1, statistics.median(s["frame_ms"])), flush=True)
            entry = {side: summarise(rs) for side, rs in runs.items()}
            entry["ratio_new_over_base"] = {
                k: entry["new"][k] / entry["base"][k] for k in ("frame_ms_median", "frame_ms_p95", "frame_interval_ms_median")}
            result["sizes"][size] = entry
            print("%s: base %.1f ms (p95 %.1f), new %.1f ms (p95 %.1f), new/base %.3f" % (
                size, entry["base"]["frame_ms_median"], entry["base"]["frame_ms_p95"], entry["new"]["frame_ms_median"],
                entry["new"]["frame_ms_p95"], entry["ratio_new_over_base"]["frame_ms_median"]), flush=True)
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out + ".json", "w") as f:
        json.dump(result, f, indent=1)
    plot(result, a.out + ".png")
    print("wrote %s.json and %s.png" % (a.out, a.out))


if __name__ == "__main__":
    main()
