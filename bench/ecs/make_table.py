#!/usr/bin/env python3
"""Turns halogen_ecs_bench JSON (run with --benchmark_repetitions) into the docs/ecs.md table:
median of each benchmark beside its EnTT anchor and its in-run struct-of-arrays floor."""
import json
import sys

# (benchmark, SoA floor in the same run, EnTT anchor in ms for 1M entities or None, label)
ROWS = [
    ("BM_Iterate1_View", "BM_Iterate1_SoA", 0.41, "iterate 1 comp, view"),
    ("BM_Iterate2_View", "BM_Iterate2_SoA", 1.62, "iterate 2 comp, view"),
    ("BM_Iterate2_Group", "BM_Iterate2_SoA", 0.62, "iterate 2 comp, group"),
    ("BM_Iterate2_ViewUnaligned", "BM_Iterate2_SoAGather", None, "iterate 2 comp, view, shuffled pools"),
    ("BM_Iterate3_View", "BM_Iterate3_SoA", None, "iterate 3 comp, view"),
    ("BM_Iterate3_Group", "BM_Iterate3_SoA", None, "iterate 3 comp, group"),
    ("BM_ExtractChanged1Percent", "BM_Iterate1_SoA", None, "changed<T> scan, 1% of 1M written"),
    ("BM_Create_Registry", "BM_Create_SoA", 39.0, "create 1M"),
    ("BM_Destroy_Registry", "BM_Destroy_SoA", None, "destroy 1M (no components)"),
    ("BM_Destroy_RegistryWith2Components/iterations:5", "BM_Destroy_SoA", None, "destroy 1M (2 components each)"),
]


def main(path):
    data = json.load(open(path))
    med, cv = {}, {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") == "median":
            med[b["run_name"]] = (b["cpu_time"], b["real_time"])
        if b.get("aggregate_name") == "cv":
            cv[b["run_name"]] = b["cpu_time"] * 100
    print("| benchmark (1M entities) | ECS cpu ms | cv | ECS wall ms | anchor ms | ECS / anchor "
          "| SoA floor | floor cpu ms | ECS / floor |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, floor, anchor, label in ROWS:
        if name not in med or floor not in med:
            continue
        cpu, wall = med[name]
        fcpu = med[floor][0]
        a = f"{anchor:g}" if anchor else "—"
        ra = f"{cpu / anchor:.2f}x" if anchor else "—"
        c = f"{cv[name]:.0f}%" if name in cv else "?"
        print(f"| {label} | {cpu:.3f} | {c} | {wall:.3f} | {a} | {ra} | `{floor}` | {fcpu:.3f} | {cpu / fcpu:.2f}x |")
    ticks = med.get("BM_Iterate2_SoAWithTicks")
    if ticks:
        print(f"\n`BM_Iterate2_SoAWithTicks` (the 2-component floor plus the 4-byte change-tick store): "
              f"{ticks[0]:.3f} ms cpu.")
    ctx = data["context"]
    print(f"\nMachine: {ctx.get('num_cpus')} x {ctx.get('mhz_per_cpu')} MHz, load average at start "
          f"{', '.join(f'{x:.2f}' for x in ctx.get('load_avg', []))}.")


if __name__ == "__main__":
    main(sys.argv[1])
