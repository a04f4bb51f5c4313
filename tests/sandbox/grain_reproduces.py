#!/usr/bin/env python3
"""grain_reproduces.py SANDBOX LEVEL POST OUT: film grain (issue 23) reproduces across processes.

Runs halogen_sandbox headless on LEVEL with the post-processing file POST (which must turn grain
on) in separate processes, writing every frame (--frame-every 1):
  a  1 job worker, LP_NUM_THREADS=1 (lavapipe rasterising on one thread), 1 frame in flight;
  b  3 job workers, LP_NUM_THREADS=3, 2 frames in flight;
  c  as a, with POST's grain removed (written into OUT).
Every frame of a must be byte-identical to b's (the grain is a hash of the pixel and the frame
index, so neither thread counts nor the pipelining may change a bit), and every frame of a must
differ from c's (the grain is there to reproduce). Exits non-zero naming every failed check.
"""
import json
import os
import subprocess
import sys

FRAMES, WIDTH, HEIGHT = 4, 320, 180


def run(sandbox, level, post, out, workers, lp_threads, in_flight):
    env = dict(os.environ, LP_NUM_THREADS=str(lp_threads))
    cmd = [sandbox, "--headless", "--frames", str(FRAMES), "--frame-every", "1", "--width", str(WIDTH),
           "--height", str(HEIGHT), "--scene", level, "--post", post, "--workers", str(workers),
           "--frames-in-flight", str(in_flight), "--out", out]
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if p.returncode != 0 or "vulkan validation" in p.stdout + p.stderr:
        sys.stdout.write(p.stdout + p.stderr)
        sys.exit(f"FAIL: {' '.join(cmd)} exited {p.returncode} (or printed a validation message)")
    frames = sorted(f for f in os.listdir(os.path.join(out, "frames")) if f.endswith(".png"))
    if len(frames) != FRAMES:
        sys.exit(f"FAIL: {out}/frames holds {len(frames)} frames, expected {FRAMES}")
    return {f: open(os.path.join(out, "frames", f), "rb").read() for f in frames}


def main():
    sandbox, level, post, out = sys.argv[1:5]
    os.makedirs(out, exist_ok=True)
    with open(post) as f:
        settings = json.load(f)
    if "grain" not in settings.get("post", {}):
        sys.exit(f"FAIL: {post} has no post.grain block: nothing to test")
    del settings["post"]["grain"]
    no_grain = os.path.join(out, "no_grain.post.json")
    with open(no_grain, "w") as f:
        json.dump(settings, f)

    a = run(sandbox, level, post, os.path.join(out, "a"), 1, 1, 1)
    b = run(sandbox, level, post, os.path.join(out, "b"), 3, 3, 2)
    c = run(sandbox, level, no_grain, os.path.join(out, "c"), 1, 1, 1)
    failures = []
    for name in a:
        if b.get(name) != a[name]:
            failures.append(f"{name}: differs between 1 worker/LP_NUM_THREADS=1/1 frame in flight and "
                            f"3 workers/LP_NUM_THREADS=3/2 frames in flight")
        if c.get(name) == a[name]:
            failures.append(f"{name}: identical with and without grain (the grain did not show)")
    for line in failures:
        print("FAIL: " + line)
    if failures:
        sys.exit(1)
    print(f"PASS: {len(a)} grained frames byte-identical across worker counts, lavapipe threads and frames in "
          f"flight, each differing from the frame without grain")


main()
