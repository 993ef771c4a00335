"""The learning-curve figure of `pushlab evaluate --fit`: test-half error against training pushes."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; no display needed

import matplotlib.pyplot as plt  # noqa: E402


def plot_learning_curve(result: dict, path) -> Path:
    """Draw `result["learning_curve"]` (from `pushlab.evaluate.evaluate` with do_fit): one panel each for
    position (mm) and angle (deg) error, a line per (model, surface, speed), and the file poly4
    baseline of the same test half as a dashed line per (surface, speed). Writes a PNG; returns its path."""
    curve = result["learning_curve"]["rows"]
    poly4 = {(r["surface"], r["vel"]): r for r in result["rows"]
             if r["model"] == "file-baseline-poly4" and r["shape"] == "all"}
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for key in dict.fromkeys((r["model"], r["surface"], r["vel"]) for r in curve):
        cells = sorted((r for r in curve if (r["model"], r["surface"], r["vel"]) == key),
                       key=lambda r: r["train_pushes"])
        label = f"{key[0]} ({key[1]}, {key[2]} mm/s)"
        for ax, field in zip(axes, ("pos_mm", "angle_deg"), strict=True):
            ax.plot([r["train_pushes"] for r in cells], [r[field] for r in cells], "o-", label=label)
    for (surface, vel), r in poly4.items():
        for ax, field in zip(axes, ("pos_mm", "angle_deg"), strict=True):
            ax.axhline(r[field], linestyle="--", color="0.4", linewidth=1)
            ax.annotate(f"file poly4 ({surface}, {vel} mm/s)", (1, r[field]), xycoords=("axes fraction", "data"),
                        ha="right", va="bottom", fontsize=7, color="0.3")
    for ax, label in zip(axes, ("mean position error (mm)", "mean angle error (deg)"), strict=True):
        ax.set_xscale("log")
        ax.set_xlabel("training pushes per shape and speed (capped at the training half)")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Fitted models on the held-out half ({result['split']})")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
