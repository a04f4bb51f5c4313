#!/usr/bin/env python3
"""Prints the docs/spu_jobs.md table rows from a spu_jobs_bench JSON file (medians of the
repetitions): per-job and per-park costs, and the parallel_for speed-ups over the plain loops."""
import json
import sys

runs = json.load(open(sys.argv[1]))["benchmarks"]
median = {r["run_name"].replace("/real_time", ""): r for r in runs if r.get("aggregate_name") == "median"}


def ns(name, per=1.0):
    r = median[name]
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6}[r["time_unit"]]
    return r["real_time"] * scale / per


plain_call = ns("BM_PlainCall", 1000)
print(f"plain call through pointer      {plain_call:8.2f} ns")
for t in (1, 2):
    print(f"empty job, {t} thread(s)          {ns(f'BM_EmptyJob/threads:{t}', 1000):8.2f} ns/job")
print(f"fcontext switch pair            {ns('BM_FcontextSwitchPair'):8.2f} ns")
print(f"core-to-core round trip         {ns('BM_CoreToCoreRoundTrip'):8.2f} ns (floor of a cross-thread hand-off)")
for t in (1, 2):
    print(f"park/resume, {t} thread(s)        {ns(f'BM_ParkResume/threads:{t}'):8.2f} ns")
cases = [("cull 1M", "BM_Cull_PlainLoop/spheres:1048576", "BM_Cull_ParallelFor/threads:{t}/spheres:1048576/chunks:64",
          "BM_Cull_TwoStdThreads"),
         ("cull 64k", "BM_Cull_PlainLoop/spheres:65536", "BM_Cull_ParallelFor/threads:{t}/spheres:65536/chunks:64", None),
         ("skin 100k", "BM_Skin_PlainLoop", "BM_Skin_ParallelFor/threads:{t}", "BM_Skin_TwoStdThreads")]
for label, plain_name, par_name, std_name in cases:
    plain = ns(plain_name)
    line = f"{label:10s} plain {plain/1e3:8.0f} us"
    for t in (1, 2):
        par = ns(par_name.format(t=t))
        line += f" | parallel_for {t}T {par/1e3:8.0f} us = {plain/par:4.2f}x"
    if std_name:
        line += f" | 2 std::threads {ns(std_name)/1e3:8.0f} us = {plain/ns(std_name):4.2f}x"
    print(line)
for kernel in ("Cull", "Skin"):
    for t in (1, 2):
        name = f"BM_{kernel}_SideBySide/threads:{t}"
        if name in median:
            r = median[name]
            print(f"side by side {kernel.lower()} {t}T: plain {r['plain_us']:8.0f} us, "
                  f"parallel_for {r['parallel_us']:8.0f} us, speed-up {r['speedup']:4.2f}x")
