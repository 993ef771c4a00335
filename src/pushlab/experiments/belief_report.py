"""What the belief learned (thesis 5.1.1, 5.1.2): final parameter errors and posteriors over the pushes.

Built from trials run with the particle filter (`estimator` "filter"), whose push records carry
`belief` and whose results carry `truth` (the world's true parameters and offsets, by the filter's
names). Errors are final posterior mean minus truth; units: mu_s, mu_p, tau without a unit, mass kg,
cof_x, cof_y m (box frame), offset_x, offset_y m (world frame).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pushlab.estimation import STATE_NAMES
from pushlab.experiments.tables import MATERIAL_ORDER

# How each state is shown: (label, scale to display units, unit).
DISPLAY = {"mu_s": ("μ_s", 1.0, ""), "mu_p": ("μ_p", 1.0, ""), "tau": ("τ", 1.0, ""), "mass": ("mass", 1.0, "kg"),
           "cof_x": ("COF x", 100.0, "cm"), "cof_y": ("COF y", 100.0, "cm"),
           "offset_x": ("offset x", 100.0, "cm"), "offset_y": ("offset y", 100.0, "cm")}


def filtered(trials: list[dict]) -> list[dict]:
    """The trials whose pushes carry a belief and whose result names the truth."""
    return [t for t in trials if t.get("truth") and any(p.get("belief") for p in t["record"]["pushes"])]


def _final_belief(trial: dict) -> dict:
    return [p["belief"] for p in trial["record"]["pushes"] if p.get("belief")][-1]


def parameter_errors(trials: list[dict]) -> dict:
    """Per state: mean absolute error of the final posterior mean, its mean signed error, the mean final
    posterior sd, and the share of trials with the truth within 2 posterior sds; None without trials."""
    ts = filtered(trials)
    if not ts:
        return {}
    out = {}
    for name in STATE_NAMES:
        err = np.array([_final_belief(t)["params"][name] - t["truth"][name] for t in ts])
        sd = np.array([_final_belief(t)["params_sd"][name] for t in ts])
        out[name] = {"abs": float(np.mean(np.abs(err))), "mean": float(np.mean(err)), "sd": float(np.mean(sd)),
                     "within_2sd": float(np.mean(np.abs(err) <= 2.0 * sd))}
    return out


def parameter_table(trials: list[dict]) -> dict | None:
    """The table of final parameter errors, overall and per material; None without filtered trials."""
    ts = filtered(trials)
    if not ts:
        return None
    groups = [("overall", ts)] + [(m, [t for t in ts if t["cell"]["material"] == m]) for m in MATERIAL_ORDER]
    cols = ["trials"] + [f"{DISPLAY[n][0]} |err| ({DISPLAY[n][2] or '-'})" for n in STATE_NAMES]
    rows = []
    for group, members in groups:
        if not members:
            continue
        errs = parameter_errors(members)
        rows.append([group, "ours", len(members)]
                    + [{"mean": errs[n]["abs"] * DISPLAY[n][1], "sd": errs[n]["sd"] * DISPLAY[n][1]}
                       for n in STATE_NAMES])
    return {"title": "What the belief learned: final parameter error (posterior mean - truth)",
            "columns": ["group", "source", *cols], "rows": rows,
            "note": "Each cell: mean |error| ± the mean final posterior sd. Truth: the material's friction "
                    "and mass, tau of its support as measured in the MuJoCo world (grid 0.549, feet 1.0), "
                    "the true centre-of-friction and calibration offsets."}


def posterior_figure(trials: list[dict], out: Path) -> Path | None:
    """Each state's posterior mean (median over trials, band: the median posterior sd) after each push,
    per material, beside the world's true value (dashed); None without filtered trials."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ts = filtered(trials)
    if not ts:
        return None
    colours = dict(zip(MATERIAL_ORDER, ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"), strict=True))
    fig, axes = plt.subplots(2, 4, figsize=(13, 5.6), sharex=True)
    for ax, name in zip(axes.flat, STATE_NAMES, strict=True):
        label, scale, unit = DISPLAY[name]
        for material in MATERIAL_ORDER:
            members = [t for t in ts if t["cell"]["material"] == material]
            if not members:
                continue
            n = max(len(t["record"]["pushes"]) for t in members)
            means, sds = np.full((len(members), n), np.nan), np.full((len(members), n), np.nan)
            for i, t in enumerate(members):
                for k, p in enumerate(t["record"]["pushes"]):
                    if p.get("belief"):
                        means[i, k] = p["belief"]["params"][name] * scale
                        sds[i, k] = p["belief"]["params_sd"][name] * scale
            pushes = np.arange(1, n + 1)
            counted = np.sum(np.isfinite(means), axis=0) >= max(2, len(members) // 3)  # enough trials left
            med, sd = np.nanmedian(means, axis=0), np.nanmedian(sds, axis=0)
            c = colours[material]
            ax.plot(pushes[counted], med[counted], color=c, label=material)
            ax.fill_between(pushes[counted], (med - sd)[counted], (med + sd)[counted], color=c, alpha=0.15)
            truths = {t["truth"][name] for t in members}
            for truth in truths:
                ax.axhline(truth * scale, color=c, ls="--", lw=1)
        ax.set_title(f"{label}" + (f" ({unit})" if unit else ""), fontsize=10)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("push")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, [f"{m} (solid: posterior, dashed: truth)" for m in labels], loc="lower center",
               ncol=len(labels), fontsize=9, frameon=False)
    fig.suptitle("The belief over the pushes: posterior mean (median over trials) ± posterior sd, and the truth")
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    path = out / "belief_parameters.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
