#!/usr/bin/python3
"""Dynamic resolution in window mode (issue 19): the sandbox in a window under Xvfb playing the
demo replay, once per target frame time, each frame's interval and render scale from
--frame-log. Per target: the median frame time and p95 after the controller's first
`--settle` frames, the share of those frames within 20 % of the target, the median scale; one
run with dynamic resolution off for the frame time at the window's size. JSON and a plot.

  /usr/bin/python3 bench/sandbox/dynres_bench.py --sandbox build/sandbox/halogen_sandbox \
      --targets 33 150 300 --out bench/sandbox/results/dynres

(Debian's xvfb-run and /usr/bin/python3 with python3-matplotlib.) Used for docs/BENCHMARKS.md
"Dynamic resolution".
"""
import argparse
import json
import os
import statistics
import subprocess


def percentile(values, q):
    s = sorted(values)
    k = (len(s) - 1) * q
    lo, hi = int(k), min(int(k) + 1, len(s) - 1)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)


def run(args, target, frames, log):
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 1400x900x24", args.sandbox, "--no-overlay", "--width", str(args.width),
           "--height", str(args.height), "--replay", args.replay, "--window-frames", str(frames),
           "--target-frame-ms", str(target), "--frame-log", log]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(log) as f:
        return json.load(f)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sandbox", required=True)
    p.add_argument("--replay", default="assets/replays/demo.hreplay")
    p.add_argument("--width", type=int, default=1280)
    p.add_argument("--height", type=int, default=720)
    p.add_argument("--targets", type=float, nargs="+", default=[33.0, 150.0, 300.0])
    p.add_argument("--frames", type=int, default=360, help="frames per run (360 at 30 fps: the whole demo replay)")
    p.add_argument("--off-frames", type=int, default=40, help="frames of the run at the window's size")
    p.add_argument("--settle", type=int, default=60, help="first frames left out of the figures")
    p.add_argument("--out", required=True)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    result = {"width": args.width, "height": args.height, "frames": args.frames, "settle": args.settle, "runs": {}}
    off = run(args, 0, args.off_frames, os.path.join(args.out, "off.json"))
    times = [t for t, _ in off["frames"][5:]]
    result["off_frame_ms_median"] = statistics.median(times)
    print(f"off: median {result['off_frame_ms_median']:.1f} ms at {args.width}x{args.height}")
    for target in args.targets:
        log = run(args, target, args.frames, os.path.join(args.out, f"target_{target:g}.json"))
        frames = log["frames"][args.settle:]
        times = [t for t, _ in frames]
        scales = [s for _, s in frames]
        within = sum(1 for t in times if abs(t - target) <= 0.2 * target) / len(times)
        r = {"frame_ms_median": statistics.median(times), "frame_ms_p95": percentile(times, 0.95),
             "within_20_percent": within, "scale_median": statistics.median(scales),
             "scale_min": min(scales), "frames": log["frames"]}
        result["runs"][f"{target:g}"] = r
        print(f"target {target:g} ms: median {r['frame_ms_median']:.1f} ms (p95 {r['frame_ms_p95']:.1f}), "
              f"{100 * within:.0f} % of frames within 20 %, scale median {r['scale_median']:.3f}")
    with open(args.out + ".json", "w") as f:
        json.dump(result, f, indent=1)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        for name, r in result["runs"].items():
            a.plot([t for t, _ in r["frames"]], label=f"target {name} ms")
            a.axhline(float(name), linestyle=":", linewidth=0.8)
            b.plot([s for _, s in r["frames"]], label=f"target {name} ms")
        a.set_ylabel("frame interval (ms)")
        a.set_yscale("log")
        a.legend(fontsize=8)
        b.set_ylabel("render scale")
        b.set_xlabel("frame of the demo replay")
        fig.suptitle(f"dynamic resolution, window {args.width}x{args.height} under Xvfb, lavapipe")
        fig.savefig(args.out + ".png", dpi=90)
    except ImportError:
        print("no matplotlib: no plot")
    print(f"wrote {args.out}.json")


if __name__ == "__main__":
    main()
