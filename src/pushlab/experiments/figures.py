"""The figures of thesis Chapter 4 that show data or the cost functions, drawn from stored trials.

Each function writes one PNG and returns its path. Error bars are one sample
standard deviation (errors, lengths) or the binomial standard error
sqrt(p (1 - p) / n) (success rates). Units: cm and degrees for errors, m for
poses.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pushlab.control.stop_and_look import GOAL  # noqa: E402
from pushlab.experiments import stats  # noqa: E402
from pushlab.experiments import thesis_numbers as tn  # noqa: E402
from pushlab.experiments.log_figure import plot_experiment_log  # noqa: E402
from pushlab.experiments.outcomes import observations_outside  # noqa: E402
from pushlab.experiments.tables import MATERIAL_ORDER, baseline, physics  # noqa: E402
from pushlab.geometry import Polygon  # noqa: E402
from pushlab.planning.costs import SAFE_BAND_HALF_WIDTH, distance_cost, safety_cost  # noqa: E402

OURS, BASE = "#1f77b4", "#d62728"


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=100, bbox_inches="tight")  # legends placed outside the axes stay in the file
    plt.close(fig)
    return path


def _shape(trial: dict) -> Polygon:
    return Polygon(np.asarray(trial["shape"], float), name="box")


def _label(trial: dict) -> str:
    c = trial["cell"]
    parts = [c["material"], c["method"]] + ([c["cost"]] if c["cost"] else [])
    return f"{'/'.join(parts)} trial {trial['trial_index']}"


def experiment_logs(trials: list[dict], out: Path, how_many: int = 4) -> list[Path]:
    """Figure 4-4 for a few trials: the first trial of several different cells."""
    picked, seen = [], set()
    for t in sorted(trials, key=lambda t: (t["trial_index"], t["cell_hash"])):
        key = (t["cell"]["method"], t["cell"]["cost"])
        if key not in seen:
            seen.add(key)
            picked.append(t)
        if len(picked) >= how_many:
            break
    paths = []
    for k, t in enumerate(picked):
        r = t["record"]
        title = f"Fig 4-4 style: {_label(t)} ({len(r['pushes'])} pushes{', fault' if r['fault'] else ''})"
        p = out / f"fig4-4_log_{k}.png"
        plot_experiment_log(r, _shape(t), p, title=title, show_true=True)
        paths.append(p)
    return paths


def safety_log(trials: list[dict], out: Path) -> Path | None:
    """Figure 4-12: a safety-cost trial whose box was outside the safe zone (the one outside most often)."""
    safety = [t for t in physics(trials) if t["cell"]["cost"] == "safety"]
    if not safety:
        return None
    best = max(safety, key=lambda t: (observations_outside(t["record"]), abs(t["record"]["start_true"][1]),
                                      -t["trial_index"]))
    p = out / "fig4-12_safety_log.png"
    plot_experiment_log(best["record"], _shape(best), p, safe_band=SAFE_BAND_HALF_WIDTH,
                        title=f"Fig 4-12 style: {_label(best)}, "
                              f"{observations_outside(best['record'])} observations outside |y| <= 0.02 m")
    return p


def cost_surface(which: str, out: Path) -> Path:
    """Figures 4-7 (distance) and 4-8 (safety): the cost over the box position (m) with 0 rotation error."""
    xs, ys = np.linspace(-0.05, 0.30, 71), np.linspace(-0.15, 0.15, 61)
    gx, gy = np.meshgrid(xs, ys)
    poses = np.stack([gx, gy, np.zeros_like(gx)], axis=-1)
    fn = distance_cost if which == "distance" else safety_cost
    cost = fn(poses, GOAL.as_array())
    fig = plt.figure(figsize=(6.4, 4.8))
    ax = fig.add_subplot(projection="3d")
    ax.plot_surface(gx, gy, cost, cmap="viridis", linewidth=0, antialiased=True)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("cost")
    number = "4-7" if which == "distance" else "4-8"
    ax.set_title(f"Fig {number}: the {which} cost with 0 rotation error (goal {GOAL.x:.2f}, {GOAL.y:.0f})")
    return _save(fig, out / f"fig{number}_{which}_cost.png")


def _bars(ax, groups, series, colours, labels, ylabel, legend: bool = True):
    """Grouped bars: series[k][g] = {"mean", "sd"}; a series labelled "thesis ..." is hatched and drawn
    without error bars (its printed +- values are not standard deviations). The legend goes to the
    right of the axes, clear of the bars."""
    width = 0.8 / len(series)
    x = np.arange(len(groups))
    for k, s in enumerate(series):
        means = [v["mean"] if v["mean"] is not None else 0.0 for v in s]
        sds = [v["sd"] if v["sd"] is not None else 0.0 for v in s]
        thesis = labels[k].startswith("thesis")
        ax.bar(x + (k - (len(series) - 1) / 2) * width, means, width, yerr=None if thesis else sds, capsize=3,
               color=colours[k], label=labels[k], alpha=0.5 if thesis else 0.85, hatch="//" if thesis else None,
               edgecolor="0.3" if thesis else None)
    ax.set_xticks(x, groups)
    ax.set_ylabel(ylabel)
    if legend:
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    ax.grid(True, axis="y", linewidth=0.3)


def _thesis_series(table: dict, key: str, groups) -> list[dict]:
    """The thesis's published value of `key` for each group, as bars without spread."""
    return [{"mean": table[g][key][0], "sd": None} for g, _ in groups]


def _by_material(trials):
    return [(m, [t for t in trials if t["cell"]["material"] == m]) for m in MATERIAL_ORDER]


def position_error_by_material(trials: list[dict], out: Path) -> Path:
    """Figure 4-9: absolute x and y push error (cm) per material, mean +- sd, physics-based trials."""
    groups = _by_material(physics(trials))
    acc = [stats.accuracy(ts) for _, ts in groups]
    fig, ax = plt.subplots(figsize=(6.4, 4))
    _bars(ax, [g for g, _ in groups], [[a["abs_x"] for a in acc], _thesis_series(tn.TABLE_4_6, "abs_x", groups),
                                       [a["abs_y"] for a in acc], _thesis_series(tn.TABLE_4_6, "abs_y", groups)],
          ["#4c72b0", "#4c72b0", "#8fb0d8", "#8fb0d8"], ["abs err x", "thesis abs err x", "abs err y",
                                                         "thesis abs err y"], "absolute error (cm)")
    ax.set_title("Fig 4-9: position error of different materials (mean ± sd)")
    return _save(fig, out / "fig4-9_position_error.png")


def rotation_error_by_material(trials: list[dict], out: Path) -> Path:
    """Figure 4-10: absolute rotation push error (deg) per material, mean +- sd."""
    groups = _by_material(physics(trials))
    acc = [stats.accuracy(ts) for _, ts in groups]
    fig, ax = plt.subplots(figsize=(6.4, 4))
    _bars(ax, [g for g, _ in groups], [[a["abs_theta"] for a in acc],
                                       _thesis_series(tn.TABLE_4_6, "abs_theta", groups)],
          ["#55a868", "#55a868"], ["abs err θ", "thesis abs err θ"], "absolute error (deg)")
    ax.set_title("Fig 4-10: rotation error of different materials (mean ± sd)")
    return _save(fig, out / "fig4-10_rotation_error.png")


def _rate(s, key):
    p, n = s[f"rate_{key}"], s["trials"]
    if p is None:
        return {"mean": None, "sd": None}
    return {"mean": p, "sd": float(np.sqrt(p * (1 - p) / n))}


def success_by_material(trials: list[dict], out: Path) -> Path:
    """Figure 4-11: success rate per material at 0.03 and 0.05, perceived and true pose, +- binomial SE."""
    groups = _by_material(physics(trials))
    sp = [stats.success(ts, "perceived") for _, ts in groups]
    st = [stats.success(ts, "true") for _, ts in groups]
    fig, ax = plt.subplots(figsize=(7, 4))
    _bars(ax, [g for g, _ in groups],
          [[_rate(s, "003") for s in sp], [_rate(s, "005") for s in sp], [_rate(s, "003") for s in st],
           [_rate(s, "005") for s in st],
           [{"mean": tn.TABLE_4_10[g][2] / 100, "sd": None} for g, _ in groups],
           [{"mean": tn.TABLE_4_10[g][4] / 100, "sd": None} for g, _ in groups]],
          ["#4c72b0", "#8fb0d8", "#c44e52", "#e8a0a2", "0.45", "0.75"],
          ["≤ 0.03 perceived", "≤ 0.05 perceived", "≤ 0.03 true", "≤ 0.05 true", "thesis ≤ 0.03",
           "thesis ≤ 0.05"], "success rate")
    ax.set_ylim(0, 1.05)
    ax.set_title("Fig 4-11: success rate of different materials (± binomial standard error)")
    return _save(fig, out / "fig4-11_success.png")


def ours_vs_baseline(trials: list[dict], out: Path) -> Path:
    """Figure 4-13: absolute x and y push error (cm) per material, ours (blue) and the baseline (red)."""
    ours = [stats.accuracy(ts) for _, ts in _by_material(physics(trials))]
    base = [stats.accuracy(ts) for _, ts in _by_material(baseline(trials))]
    fig, axes = plt.subplots(1, 2, figsize=(9, 4))
    for ax, axis in zip(axes, ("x", "y"), strict=True):
        thesis_ours = [{"mean": tn.TABLE_4_6[m][f"abs_{axis}"][0], "sd": None} for m in MATERIAL_ORDER]
        thesis_base = [{"mean": tn.TABLE_4_18[m][1 if axis == "x" else 2][0], "sd": None} for m in MATERIAL_ORDER]
        _bars(ax, list(MATERIAL_ORDER), [[a[f"abs_{axis}"] for a in ours], thesis_ours,
                                         [a[f"abs_{axis}"] for a in base], thesis_base],
              [OURS, OURS, BASE, BASE], ["our method", "thesis, method", "baseline", "thesis, baseline"],
              f"abs err {axis} (cm)", legend=False)
    fig.legend(*axes[0].get_legend_handles_labels(), loc="lower center", ncol=4, fontsize=8, frameon=False,
               bbox_to_anchor=(0.5, -0.06))
    fig.suptitle("Fig 4-13: push position error of different materials, ours (blue) and baseline (red), ± sd")
    return _save(fig, out / "fig4-13_vs_baseline.png")


def error_histograms(trials: list[dict], out: Path) -> Path:
    """Histograms of the push error (observed - predicted) against the perceived and the true pose."""
    ph = physics(trials)
    ep, et = stats.errors(ph, "perceived"), stats.errors(ph, "true")
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.6))
    for i, (ax, name) in enumerate(zip(axes, ("x (cm)", "y (cm)", "θ (deg)"), strict=True)):
        both = np.concatenate([ep[:, i], et[:, i]])
        bins = np.linspace(both.min(), both.max(), 31) if both.size and np.ptp(both) > 0 else 10
        ax.hist(ep[:, i], bins=bins, alpha=0.6, color=OURS, label="vs perceived")
        ax.hist(et[:, i], bins=bins, alpha=0.6, color="0.3", label="vs true")
        ax.set_xlabel(f"error {name}")
        ax.set_ylabel("pushes")
        ax.legend(fontsize=8)
    fig.suptitle("Push error (observed - predicted), physics-based trials")
    return _save(fig, out / "hist_errors.png")


def all_figures(trials: list[dict], out: Path) -> list[tuple[str, Path]]:
    """Every figure, as (caption, path), in the order of the chapter."""
    out.mkdir(parents=True, exist_ok=True)
    figs = [(f"Experiment log {k + 1} (Fig 4-4 style)", p) for k, p in enumerate(experiment_logs(trials, out))]
    figs += [("Fig 4-7: distance cost", cost_surface("distance", out)),
             ("Fig 4-8: safety cost", cost_surface("safety", out)),
             ("Fig 4-9: position error of different materials", position_error_by_material(trials, out)),
             ("Fig 4-10: rotation error of different materials", rotation_error_by_material(trials, out)),
             ("Fig 4-11: success rate of different materials", success_by_material(trials, out))]
    p = safety_log(trials, out)
    if p is not None:
        figs.append(("Fig 4-12: experiment log of a safety-cost trial outside the safe zone", p))
    figs.append(("Fig 4-13: our method and the baseline", ours_vs_baseline(trials, out)))
    figs.append(("Histograms of the push error against the perceived and the true pose", error_histograms(trials, out)))
    return figs
