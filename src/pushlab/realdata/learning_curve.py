"""The learning-curve figure of `pushlab evaluate --fit`: test-half error against training pushes."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; no display needed

import matplotlib.pyplot as plt  # noqa: E402

LINESTYLES = ("-", "--", ":", "-.")  # one per (surface, speed)
FIELDS = (("pos_mm", "mean position error (mm)"), ("angle_deg", "mean angle error (deg)"))


def plot_learning_curve(result: dict, path) -> Path:
    """Draw `result["learning_curve"]` (from `pushlab.realdata.evaluate.evaluate` with do_fit): one panel each for
    position (mm) and angle (deg) error against training pushes per group; a colour per model, a line
    style per (surface, speed), and the file poly4 baseline of the same test half in thin black in the
    same style. Writes a PNG; returns its path."""
    curve = result["learning_curve"]["rows"]
    models = list(dict.fromkeys(r["model"] for r in curve))
    cases = list(dict.fromkeys((r["surface"], r["vel"]) for r in curve))
    poly4 = {(r["surface"], r["vel"]): r for r in result["rows"]
             if r["model"] == "file-baseline-poly4" and r["shape"] == "all"}
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for i, case in enumerate(cases):
        style = LINESTYLES[i % len(LINESTYLES)]
        for j, model in enumerate(models):
            cells = sorted((r for r in curve if (r["model"], r["surface"], r["vel"]) == (model, *case)),
                           key=lambda r: r["train_pushes"])
            for ax, (field, _) in zip(axes, FIELDS, strict=True):
                ax.plot([r["train_pushes"] for r in cells], [r[field] for r in cells], style, marker="o",
                        markersize=4, color=f"C{j}", label=f"{model} ({case[0]}, {case[1]} mm/s)")
        if case in poly4:
            for ax, (field, _) in zip(axes, FIELDS, strict=True):
                ax.axhline(poly4[case][field], linestyle=style, color="black", linewidth=0.8,
                           label=f"file poly4 ({case[0]}, {case[1]} mm/s)")
    sizes = result["learning_curve"]["sizes"]
    for ax, (_, label) in zip(axes, FIELDS, strict=True):
        ax.set_xscale("log")
        ax.set_xticks(sizes, [str(n) for n in sizes])
        ax.minorticks_off()
        ax.set_xlabel("training pushes per shape and speed (capped at the training half)")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(models) + 1, fontsize=7, frameon=False)
    fig.suptitle(f"Fitted models on the held-out half ({result['split']}), MIT push data")
    fig.tight_layout(rect=(0.0, 0.06 * len(cases), 1.0, 1.0))
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
