#!/usr/bin/env python3
"""Plots the far-from-origin curve of tests/stability/far_from_origin_test.cpp: image error
(mean FLIP) and rebuilt view-space position error (median) against the distance of the level
from the world's origin, camera-relative frames against frames in the world's own origin.

Usage: HALOGEN_STABILITY_JSON=tests/stability/results/far_from_origin.json \
         build/tests/stability/stability_tests --gtest_filter='*FarFromTheOriginCameraRelative*'
       /usr/bin/python3 tests/stability/plot_far_from_origin.py tests/stability/results/far_from_origin.json docs/images
Writes docs/images/far_from_origin.png."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {"world_origin": "world origin (before)", "camera_relative": "camera-relative (after)"}
FLOOR = 1e-7  # log axes: exact zeros are drawn here


def main(path, out_dir):
    with open(path) as f:
        data = json.load(f)
    rows = [r for r in data["rows"] if r["distance"] > 0]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for mode in ("world_origin", "camera_relative"):
        series = sorted((r for r in rows if r["mode"] == mode), key=lambda r: r["distance"])
        x = [r["distance"] for r in series]
        axes[0].plot(x, [max(r["flip_mean"], FLOOR) for r in series], marker="o", label=LABELS[mode])
        axes[1].plot(x, [max(r["position_median"], FLOOR) for r in series], marker="o", label=LABELS[mode])
    axes[0].set_ylabel("mean FLIP against the level at the origin")
    axes[1].set_ylabel("median rebuilt view-space position error (m)")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("distance of the level and camera from the world origin (m)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    axes[1].annotate(f"camera-relative: exactly 0 (drawn at {FLOOR:g})", (1e2, FLOOR * 1.5), fontsize=8)
    fig.suptitle(f"Far from the origin, {data['width']}x{data['height']}, lavapipe")
    fig.tight_layout()
    fig.savefig(f"{out_dir}/far_from_origin.png", dpi=90)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
