#!/usr/bin/env python3
"""Plots probe_bench's rows: bake time against error (relative RMS irradiance error against the
converged bake), one point per sample count, default worker count, log-log.

Usage: /usr/bin/python3 bench/bake/plot_probe_bench.py bench/bake/results/probe_bench.json docs/images
Writes docs/images/probe_bake_time_vs_error.png."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    rows = json.load(open(sys.argv[1]))
    out = sys.argv[2] if len(sys.argv) > 2 else "docs/images"
    converged = next(r for r in rows if r.get("converged"))
    workers = converged["workers"]
    pts = sorted((r for r in rows if not r.get("converged") and r["workers"] == workers), key=lambda r: r["samples"])
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot([r["seconds"] for r in pts], [100.0 * r["error"] for r in pts], marker="o")
    for r in pts:
        ax.annotate(f'{r["samples"]} samples', (r["seconds"], 100.0 * r["error"]), fontsize=7, xytext=(4, 3), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"bake time, s ({pts[0]['probes']} probes, {workers} workers, median)")
    ax.set_ylabel(f"irradiance error vs {converged['samples']} samples, %")
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(f"{out}/probe_bake_time_vs_error.png", dpi=110)
    print(f"wrote {out}/probe_bake_time_vs_error.png")


if __name__ == "__main__":
    main()
