#!/usr/bin/python3
"""Plots of benchmarks/results/{accuracy,forces}.json as PNG files in benchmarks/results/ (issue 5):

  accuracy_<mesh>.png   error against build time for every method and resolution, with the Pareto front
                        (the runs no other run beats on both time and error), one figure per mesh; the error
                        is the field's at random points read trilinearly, against the exact distance there;
  depth_<mesh>.png      error against depth (binned) for each method at the mesh's finest resolution;
  forces.png            VPS force error against voxel size, per depth mode and shell spacing.

Usage: benchmarks/plot_accuracy.py [RESULTS_DIR]   (Debian: python3-matplotlib; benchmarks/run_accuracy installs it)
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"exact": "black", "edt": "tab:blue", "chamfer": "tab:orange", "chamfer5": "tab:green",
           "openvdb": "tab:red"}
FLOOR = 1e-8  # exact's errors are float rounding: drawn at least here on the log axes


def pareto(points):
    """The points (time, error, ...) that no other point beats on both, sorted by time."""
    front = []
    for p in sorted(points):
        if not front or p[1] < front[-1][1]:
            front.append(p)
    return front


def plot_accuracy(rows, out_dir):
    for mesh in sorted({r["mesh"] for r in rows}):
        mine = [r for r in rows if r["mesh"] == mesh]
        fig, ax = plt.subplots(figsize=(7, 5))
        points = []
        for method in COLOURS:
            rs = sorted((r for r in mine if r["method"] == method), key=lambda r: r["resolution"])
            if not rs:
                continue
            xs = [r["seconds"] for r in rs]
            # What a user feels: the field read at arbitrary points (trilinear), against the exact distance there.
            ys = [r["trilinear"]["rms_error_voxels"] * r["voxel_size"] for r in rs]
            ax.plot(xs, ys, "o-", color=COLOURS[method], label=method)
            for r, x, y in zip(rs, xs, ys):
                ax.annotate(str(r["resolution"]), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
                points.append((x, y, method, r["resolution"]))
        front = pareto(points)
        ax.step([p[0] for p in front], [p[1] for p in front], where="post", color="grey", linestyle=":",
                label="Pareto front")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("build time (s, median)")
        ax.set_ylabel("RMS error at arbitrary points, trilinear (mesh units)")
        ax.set_title(f"{mesh}: error against time (labels: resolution)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, f"accuracy_{os.path.splitext(mesh)[0]}.png"), dpi=110)
        plt.close(fig)

        top = max(r["resolution"] for r in mine)
        fig, ax = plt.subplots(figsize=(7, 5))
        for method in COLOURS:
            rs = [r for r in mine if r["method"] == method and r["resolution"] == top]
            if not rs or not rs[0].get("error_by_depth"):
                continue
            bins = [b for b in rs[0]["error_by_depth"] if b["count"] > 0]
            # The last bin is open-ended (to_voxels null): drawn one voxel past its start.
            xs = [(b["from_voxels"] + (b["to_voxels"] if b["to_voxels"] is not None else b["from_voxels"] + 2)) / 2
                  for b in bins]
            ax.plot(xs, [max(b["max_error_voxels"], FLOOR) for b in bins], "-", color=COLOURS[method],
                    label=f"{method} max")
            ax.plot(xs, [max(b["rms_error_voxels"], FLOOR) for b in bins], "--", color=COLOURS[method],
                    label=f"{method} RMS")
        ax.set_yscale("log")
        ax.set_xlabel("exact depth (voxels; negative: the exterior band)")
        ax.set_ylabel("error (voxels)")
        ax.set_title(f"{mesh} at resolution {top}: error against depth")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, f"depth_{os.path.splitext(mesh)[0]}.png"), dpi=110)
        plt.close(fig)


def plot_forces(rows, out_dir):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    spacings = sorted({r["spacing"] for r in rows})
    styles = ["o-", "s--", "^:"]
    for ax, key, label in ((axes[0], "force_error_median", "median relative force error"),
                           (axes[1], "angle_deg_median", "median force direction error (degrees)")):
        for mode, colour in (("nearest", "tab:orange"), ("trilinear", "tab:blue")):
            for i, s in enumerate(spacings):
                rs = sorted((r for r in rows if r["mode"] == mode and r["spacing"] == s),
                            key=lambda r: r["voxel_size"])
                ax.plot([r["voxel_size"] for r in rs], [r[key] for r in rs], styles[i % len(styles)], color=colour,
                        label=f"{mode}, spacing {s:.3g}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("voxel size (mesh units)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("VPS force against exact depths: error against voxel size")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "forces.png"), dpi=110)
    plt.close(fig)


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "results")
    made = 0
    path = os.path.join(out_dir, "accuracy.json")
    if os.path.exists(path):
        with open(path) as f:
            plot_accuracy(json.load(f)["rows"], out_dir)
        made += 1
    path = os.path.join(out_dir, "forces.json")
    if os.path.exists(path):
        with open(path) as f:
            plot_forces(json.load(f)["rows"], out_dir)
        made += 1
    if not made:
        sys.exit(f"plot_accuracy: neither accuracy.json nor forces.json in {out_dir}: run benchmarks/run_accuracy")


if __name__ == "__main__":
    main()
