#!/usr/bin/env python3
"""Prints the docs/spu_jobs.md table rows from a spu_jobs_bench JSON file (medians of the
repetitions): per-job and per-park costs, and the parallel_for speed-ups over the plain loops."""
import json
import sys

runs = json.load(open(sys.argv[1]))["benchmarks"]
median = {r["run_name"]: r for r in runs if r.get("aggregate_name") == "median"}


def ns(name, per=1.0):
    r = median[name]
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6}[r["time_unit"]]
    return r["real_time"] * scale / per


plain_call = ns("BM_PlainCall", 1000)
print(f"plain call through pointer      {plain_call:8.2f} ns")
for t in (1, 2):
    print(f"empty job, {t} thread(s)          {ns(f'BM_EmptyJob/threads:{t}', 1000):8.2f} ns/job")
print(f"fcontext switch pair            {ns('BM_FcontextSwitchPair'):8.2f} ns")
for t in (1, 2):
    print(f"park/resume, {t} thread(s)        {ns(f'BM_ParkResume/threads:{t}'):8.2f} ns")
for kernel in ("Cull", "Skin"):
    plain = ns(f"BM_{kernel}_PlainLoop")
    for t in (1, 2):
        par = ns(f"BM_{kernel}_ParallelFor/threads:{t}")
        print(f"{kernel.lower()}: plain {plain/1e3:9.1f} us, parallel_for {t}T {par/1e3:9.1f} us, "
              f"speed-up {plain/par:5.2f}x")
