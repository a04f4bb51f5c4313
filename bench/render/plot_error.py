#!/usr/bin/env python3
"""Plots error_bench's rows: GPU frame time against mean FLIP (vs the reference mode), one
panel per scene and size, with the Pareto front (no other setting both faster and closer to
the reference) and the default settings marked; and the same against the ray-traced ground
truth (the rows' gt_flip_mean) when the run has it.

Usage: /usr/bin/python3 bench/render/plot_error.py bench/render/results/error_bench.json docs/images
Writes docs/images/error_vs_time.png (and error_vs_time_ground_truth.png) and prints, per scene
and size, which settings lie on the front and how far the default lies from it."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def pareto(points, key):
    """The settings no other setting beats on both time and error."""
    front = []
    for p in points:
        dominated = any(q["gpu_ms"] <= p["gpu_ms"] and q[key] <= p[key] and
                        (q["gpu_ms"] < p["gpu_ms"] or q[key] < p[key]) for q in points)
        if not dominated:
            front.append(p)
    return sorted(front, key=lambda p: p["gpu_ms"])


def main():
    rows = [r for r in json.load(open(sys.argv[1]))
            if not r.get("floor") and not r.get("empty_frame") and not r.get("ground_truth")
            and r.get("gpu_ms", 0) > 0]  # the post rows' reference-convergence row has no time
    out = sys.argv[2] if len(sys.argv) > 2 else "docs/images"
    plot(rows, "flip_mean", "reference", f"{out}/error_vs_time.png")
    if any("gt_flip_mean" in r for r in rows):
        plot([r for r in rows if "gt_flip_mean" in r], "gt_flip_mean", "ground truth", f"{out}/error_vs_time_ground_truth.png")


def plot(rows, key, against, path):
    panels = sorted({(r["scene"], r["width"], r["height"]) for r in rows}, key=lambda k: (k[0], -k[1]))
    cols = 2
    fig, axes = plt.subplots((len(panels) + cols - 1) // cols, cols, figsize=(12, 4.2 * ((len(panels) + cols - 1) // cols)),
                             squeeze=False)
    for ax, (scene, w, h) in zip(axes.flat, panels):
        pts = [r for r in rows if (r["scene"], r["width"], r["height"]) == (scene, w, h)]
        front = pareto(pts, key)
        for p in pts:
            label = p["knob"] if p["knob"] in ("default", "reference") else f'{p["knob"]}={p["value"].rstrip("0").rstrip(".")}'
            colour = "red" if p["knob"] == "default" else "black" if p["knob"] == "reference" else "tab:blue"
            ax.scatter(p["gpu_ms"], p[key], color=colour, s=22, zorder=3)
            ax.annotate(label, (p["gpu_ms"], p[key]), fontsize=6, xytext=(3, 2), textcoords="offset points")
        ax.plot([p["gpu_ms"] for p in front], [p[key] for p in front], color="tab:green", lw=1, zorder=2)
        ax.set_title(f"{scene} {w}x{h}", fontsize=9)
        ax.set_xlabel("GPU frame time, ms (median)", fontsize=8)
        ax.set_ylabel(f"mean FLIP vs {against}", fontsize=8)
        ax.set_xscale("log")
        ax.grid(alpha=0.3)
        default = next(p for p in pts if p["knob"] == "default")
        on_front = any(p is default for p in front)
        better = [p for p in pts if p is not default and p["gpu_ms"] <= default["gpu_ms"] and p[key] <= default[key]]
        verdict = "on the front" if on_front else "dominated by " + ", ".join(
            f'{p["knob"]}={p["value"]} ({p["gpu_ms"]:.1f} ms, {p[key]:.4f})' for p in better)
        print(f"{against}: {scene} {w}x{h}: default {default['gpu_ms']:.1f} ms, FLIP {default[key]:.4f}: {verdict}")
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
