#!/usr/bin/env python3
"""Plots light_scaling_bench's rows: GPU frame time against light count, one line per
lighting method, one panel per size and floor granularity; prints the ratios to the talk's
method (stencil_volumes) at each light count.

Usage: /usr/bin/python3 bench/render/plot_light_scaling.py bench/render/results/light_scaling.json docs/images
Writes docs/images/light_scaling.png; with --markdown prints the tables of docs/BENCHMARKS.md
("Light scaling") instead of the ratios."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METHODS = ["stencil_volumes", "full_screen", "tiled", "forward_single_pass", "forward_multi_pass"]
LABELS = {"stencil_volumes": "talk's deferred (stencil volumes)", "full_screen": "deferred, full-screen passes",
          "tiled": "tiled deferred (compute)", "forward_single_pass": "forward single-pass",
          "forward_multi_pass": "forward multi-pass"}


def markdown(rows, panels):
    """Per panel: GPU ms (and x the talk's method) per method and light count; then the FLIP
    of each method against the reference precision's image."""
    for w, h, floor in panels:
        panel = [r for r in rows if (r["width"], r["height"], r["floor"]) == (w, h, floor)]
        counts = sorted({r["lights"] for r in panel})
        by = {(r["method"], r["lights"]): r for r in panel}
        print(f"\n{w}x{h}, {floor} floor ({panel[0]['objects']} objects): GPU ms (x the talk's method)\n")
        print("| method | " + " | ".join(str(c) for c in counts) + " |")
        print("|---|" + "---:|" * len(counts))
        for m in METHODS:
            cells = []
            for c in counts:
                r, t = by.get((m, c)), by.get(("stencil_volumes", c))
                cells.append("" if r is None else f"{r['gpu_ms']:.1f} ({r['gpu_ms'] / t['gpu_ms']:.2f})")
            print(f"| {m} | " + " | ".join(cells) + " |")
        print(f"\nmean FLIP against the reference precision ({w}x{h}, {floor})\n")
        print("| method | " + " | ".join(str(c) for c in counts) + " |")
        print("|---|" + "---:|" * len(counts))
        for m in METHODS:
            print(f"| {m} | " + " | ".join(f"{by[(m, c)]['flip_vs_reference']:.4f}" for c in counts if (m, c) in by) + " |")


def main():
    args = [a for a in sys.argv[1:] if a != "--markdown"]
    rows = json.load(open(args[0]))
    out_dir = args[1] if len(args) > 1 else "."
    panels = sorted({(r["width"], r["height"], r["floor"]) for r in rows}, key=lambda p: (-p[0], p[2] != "fine"))
    if "--markdown" in sys.argv:
        markdown(rows, panels)
        return
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.4), squeeze=False)
    for ax, (w, h, floor) in zip(axes[0], panels):
        panel = [r for r in rows if (r["width"], r["height"], r["floor"]) == (w, h, floor)]
        print(f"{w}x{h} {floor} floor: time / talk's method")
        counts = sorted({r["lights"] for r in panel})
        talk = {r["lights"]: r["gpu_ms"] for r in panel if r["method"] == "stencil_volumes"}
        for m in METHODS:
            pts = sorted((r["lights"], r["gpu_ms"]) for r in panel if r["method"] == m)
            if not pts:
                continue
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=LABELS[m])
            print(f"  {m:20s} " + "  ".join(f"{n}: {t / talk[n]:.2f}" for n, t in pts if n in talk))
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_xticks(counts)
        ax.set_xticklabels([str(c) for c in counts])
        ax.set_xlabel("point lights (fixed radius)")
        ax.set_ylabel("GPU ms per frame (median)")
        objects = panel[0].get("objects", "?")
        ax.set_title(f"{w}x{h}, {floor} floor ({objects} objects)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Light scaling on lavapipe: the five lighting methods (bench/render/light_scaling_bench)")
    fig.tight_layout()
    path = f"{out_dir}/light_scaling.png"
    fig.savefig(path, dpi=90)
    print("wrote", path)


if __name__ == "__main__":
    main()
