#!/usr/bin/env python3
"""Plots lightmap_bench's rows: bake time against error (relative RMS luminance error of the
texels against the converged bake), one point per indirect sample count, for each worker count
measured (1 worker only at the smallest and largest counts), log-log.

Usage: /usr/bin/python3 bench/bake/plot_lightmap_bench.py bench/bake/results/lightmap_bench.json docs/images
Writes docs/images/lightmap_bake_time_vs_error.png."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    rows = json.load(open(sys.argv[1]))
    out = sys.argv[2] if len(sys.argv) > 2 else "docs/images"
    converged = next(r for r in rows if r.get("converged"))
    fig, ax = plt.subplots(figsize=(6, 4))
    for workers in sorted({r["workers"] for r in rows if not r.get("converged")}, reverse=True):
        pts = sorted((r for r in rows if not r.get("converged") and r["workers"] == workers), key=lambda r: r["samples"])
        ax.plot([r["seconds"] for r in pts], [100.0 * r["error"] for r in pts], marker="o",
                linestyle="-" if len(pts) > 2 else ":", label=f"{workers} worker{'s' if workers > 1 else ''}")
        if workers == converged["workers"]:
            for r in pts:
                ax.annotate(f'{r["samples"]} paths', (r["seconds"], 100.0 * r["error"]), fontsize=7, xytext=(4, 3),
                            textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"bake time, s ({converged['texels']} texels of {converged['parts']} parts, median)")
    ax.set_ylabel(f"texel error vs {converged['samples']} paths, %")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{out}/lightmap_bake_time_vs_error.png", dpi=110)
    print(f"wrote {out}/lightmap_bake_time_vs_error.png")


if __name__ == "__main__":
    main()
