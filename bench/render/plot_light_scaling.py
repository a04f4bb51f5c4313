#!/usr/bin/env python3
"""Plots light_scaling_bench's rows: GPU frame time against light count, one line per
lighting method, one panel per size and floor granularity; prints the ratios to the talk's
method (stencil_volumes) at each light count.

Usage: /usr/bin/python3 bench/render/plot_light_scaling.py bench/render/results/light_scaling.json docs/images
Writes docs/images/light_scaling.png."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METHODS = ["stencil_volumes", "full_screen", "tiled", "forward_single_pass", "forward_multi_pass"]
LABELS = {"stencil_volumes": "talk's deferred (stencil volumes)", "full_screen": "deferred, full-screen passes",
          "tiled": "tiled deferred (compute)", "forward_single_pass": "forward single-pass",
          "forward_multi_pass": "forward multi-pass"}


def main():
    rows = json.load(open(sys.argv[1]))
    out_dir = sys.argv[2] if len(sys.argv) > 2 else "."
    panels = sorted({(r["width"], r["height"], r["floor"]) for r in rows}, key=lambda p: (-p[0], p[2] != "fine"))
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
