"""Tables 4.3-4.19 of the thesis built from stored trials, each with the published numbers beside ours.

A table is {"title", "columns", "rows", "note"}; each row is [group, source,
values...]. Sources: "ours" (as the thesis measures: predicted vs perceived
pose; length over machine-terminated trials), "ours (true pose)" (the same
against the simulator's true pose), and "thesis" (as printed). Our spreads are
{"mean", "sd"} (sample standard deviation); the thesis's are {"mean",
"pm_as_printed"} (they look like variances). Rates are fractions.
Physics-based tables (4.3-4.17) use the sampling and mean trials only; the
baseline appears in 4.18 and 4.19; the continuous controller's trials ("mpc") only in `continuous_table`.
"""

from __future__ import annotations

import numpy as np

from pushlab.experiments import stats
from pushlab.experiments import thesis_numbers as tn
from pushlab.experiments.config import DEFAULT_SHAPE, Cell
from pushlab.experiments.outcomes import final_poses

METHOD_ORDER = ("sampling", "mean")
COST_ORDER = ("distance", "safety")
MATERIAL_ORDER = ("paper", "acrylic", "cotton", "rubber")

ACC_COLS = ["trials", "pushes", "abs err x (cm)", "abs err y (cm)", "abs err θ (deg)",
            "mean err x (cm)", "mean err y (cm)", "mean err θ (deg)"]
SUCCESS_COLS = ["trials", "≤ 0.03", "rate ≤ 0.03", "≤ 0.05", "rate ≤ 0.05"]
LENGTH_COLS = ["trials", "length"]
COST_COLS = ["trials", "pushes", "cost"]
OUTSIDE_COLS = ["trials", "outside", "length"]
BASE_ACC_COLS = ["trials", "pushes", "abs err x (cm)", "abs err y (cm)"]


def _pm(pair) -> dict | None:
    return None if pair is None else {"mean": pair[0], "pm_as_printed": pair[1]}


def physics(trials):
    """The physics-based stop-and-look trials: neither the baseline nor the continuous controller's."""
    return [t for t in trials if t["cell"]["method"] not in ("baseline", "mpc")]


def baseline(trials):
    return [t for t in trials if t["cell"]["method"] == "baseline"]


def method_order(trials) -> tuple[str, ...]:
    """The thesis's two methods, and the belief method when some trial used it."""
    return METHOD_ORDER + (("belief",) if any(t["cell"]["method"] == "belief" for t in trials) else ())


def by(trials, key: str, order) -> list[tuple[str, list]]:
    """Groups of trials by cell field `key`, in `order` (groups with no trials kept, empty)."""
    return [(g, [t for t in trials if t["cell"][key] == g]) for g in order]


# ---- row builders: ours ------------------------------------------------------------------------------


def _acc_row(group, source, trials, against):
    a = stats.accuracy(trials, against)
    return [group, source, a["trials"], a["pushes"], a["abs_x"], a["abs_y"], a["abs_theta"],
            a["mean_x"], a["mean_y"], a["mean_theta"]]


def _success_row(group, source, trials, against):
    s = stats.success(trials, against)
    return [group, source, s["trials"], s["n_003"], s["rate_003"], s["n_005"], s["rate_005"]]


def _length_row(group, source, trials, against):
    s = stats.length(trials, against)
    return [group, source, s["trials"], s["length"]]


def _cost_row(group, source, trials, against):
    s = stats.push_cost(trials, against)
    return [group, source, s["trials"], s["pushes"], s["cost"]]


def _outside_row(group, source, trials, against):
    s = stats.time_outside(trials, against)
    return [group, source, s["trials"], s["outside"], s["length"]]


def _ours(builder, group, trials):
    return [builder(group, "ours", trials, "perceived"), builder(group, "ours (true pose)", trials, "true")]


# ---- row builders: thesis ----------------------------------------------------------------------------


def _thesis_acc(group, d):
    return [group, "thesis", d["trials"], d["pushes"], _pm(d["abs_x"]), _pm(d["abs_y"]), _pm(d["abs_theta"]),
            _pm(d.get("mean_x")), _pm(d.get("mean_y")), _pm(d.get("mean_theta"))]


def _thesis_success(group, d):
    n, a, pa, b, pb = d
    return [group, "thesis", n, a, round(pa / 100.0, 6), b, round(pb / 100.0, 6)]


def _thesis_length(group, d):
    return [group, "thesis", d[0], _pm(d[1])]


def _table(number, columns, rows, note=""):
    return {"title": tn.TITLES[number], "columns": ["group", "source", *columns], "rows": rows, "note": note}


def _grouped(number, columns, groups, builder, thesis_table, thesis_row, note=""):
    rows = []
    for name, ts in groups:
        rows += _ours(builder, name, ts)
        if thesis_table is not None and name in thesis_table:
            rows.append(thesis_row(name, thesis_table[name]))
    return _table(number, columns, rows, note)


def build_tables(trials: list[dict]) -> dict[str, dict]:
    """Every table of thesis 4.4 ("4.3" ... "4.19") from the stored trials."""
    phys = physics(trials)
    base = baseline(trials)
    safety = [t for t in phys if t["cell"]["cost"] == "safety"]
    overall = [("overall", phys)]
    t = {}
    acc_note = "Error = observed - predicted pose after each push; a faulted push is left out (4.1.2)."
    t["4.3"] = _grouped("4.3", ACC_COLS, overall, _acc_row, tn.TABLE_4_3, _thesis_acc, acc_note)
    t["4.4"] = _grouped("4.4", ACC_COLS, by(phys, "method", method_order(phys)), _acc_row, tn.TABLE_4_4, _thesis_acc,
                        "sampling = the 'bad scenario' (every parameter sampled), mean = the 'good scenario'.")
    t["4.5"] = _grouped("4.5", ACC_COLS, by(phys, "cost", COST_ORDER), _acc_row, tn.TABLE_4_5, _thesis_acc)
    t["4.6"] = _grouped("4.6", ACC_COLS, by(phys, "material", MATERIAL_ORDER), _acc_row, tn.TABLE_4_6,
                        _thesis_acc)
    succ_note = ("Final pose: after the last push, or before the faulted push of a manually terminated trial "
                 "(4.1.2).")
    t["4.7"] = _grouped("4.7", SUCCESS_COLS, overall, _success_row, tn.TABLE_4_7, _thesis_success, succ_note)
    t["4.8"] = _grouped("4.8", SUCCESS_COLS, by(phys, "method", method_order(phys)), _success_row, tn.TABLE_4_8,
                        _thesis_success)
    t["4.9"] = _grouped("4.9", SUCCESS_COLS, by(phys, "cost", COST_ORDER), _success_row, tn.TABLE_4_9,
                        _thesis_success)
    t["4.10"] = _grouped("4.10", SUCCESS_COLS, by(phys, "material", MATERIAL_ORDER), _success_row, tn.TABLE_4_10,
                         _thesis_success)
    len_note = ("ours: machine-terminated trials only (as the thesis); ours (true pose): pushes until the true "
                "pose first came within 0.03, over the trials where it did.")
    t["4.11"] = _grouped("4.11", LENGTH_COLS, overall, _length_row, tn.TABLE_4_11, _thesis_length, len_note)
    t["4.12"] = _grouped("4.12", LENGTH_COLS, by(phys, "method", method_order(phys)), _length_row, tn.TABLE_4_12,
                         _thesis_length)
    t["4.13"] = _grouped("4.13", LENGTH_COLS, by(phys, "cost", COST_ORDER), _length_row, tn.TABLE_4_13,
                         _thesis_length)
    t["4.14"] = _grouped("4.14", LENGTH_COLS, by(phys, "material", MATERIAL_ORDER), _length_row, tn.TABLE_4_14,
                         _thesis_length)
    cost_note = "Safety-cost trials only; cost = the safety cost (4.3.2) of the pose after each counted push."
    t["4.15"] = _grouped("4.15", COST_COLS, [("overall", safety)], _cost_row, tn.TABLE_4_15,
                         lambda g, d: [g, "thesis", d[0], d[1], d[2]], cost_note)
    t["4.16"] = _grouped("4.16", COST_COLS, by(safety, "method", method_order(safety)), _cost_row, tn.TABLE_4_16,
                         lambda g, d: [g, "thesis", d[0], d[1], d[2]], cost_note)
    t["4.17"] = _grouped("4.17", OUTSIDE_COLS, by(safety, "method", method_order(safety)), _outside_row, tn.TABLE_4_17,
                         lambda g, d: [g, "thesis", d[0], d[1], d[2]],
                         "outside: trials with at least one observation (start or after a push) outside "
                         "|y| <= 0.02 m; length: their mean number of such observations.")
    t["4.18"] = _baseline_accuracy(base)
    t["4.19"] = _baseline_success(phys, base)
    return t


def _base_acc_row(group, source, trials, against):
    a = stats.accuracy(trials, against)
    return [group, source, a["trials"], a["pushes"], a["abs_x"], a["abs_y"]]


def _baseline_accuracy(base):
    groups = [("overall", base)] + by(base, "material", MATERIAL_ORDER)
    return _grouped("4.18", BASE_ACC_COLS, groups, _base_acc_row, tn.TABLE_4_18,
                    lambda g, d: [g, "thesis", d[0], None, _pm(d[1]), _pm(d[2])],
                    "Baseline prediction: the box translated by the push (4.1.4); translation error only.")


def _baseline_success(phys, base):
    groups = [("overall (with physics)", phys), ("overall (baseline)", base)] + by(base, "material", MATERIAL_ORDER)
    return _grouped("4.19", SUCCESS_COLS, groups, _success_row, tn.TABLE_4_19, _thesis_success,
                    "Material rows are the baseline's.")


def effect_tables(trials: list[dict]) -> dict[str, dict]:
    """The effect of the centre-of-friction offset (5.2.1), the push distances (5.2.2) and the shape, when varied.

    Only present when the campaign had a non-zero offset, more than one push-distance set, or a shape
    other than the thesis's box.
    """
    out = {}
    phys = physics(trials)
    offsets = sorted({tuple(t["cell"]["cof_offset"]) for t in trials})
    if offsets != [(0.0, 0.0)] and offsets:
        groups = [(f"({o[0]:+.3f}, {o[1]:+.3f}) m", [t for t in phys if tuple(t["cell"]["cof_offset"]) == o])
                  for o in offsets]
        out["cof_offset"] = _effect("Effect of the true centre-of-friction offset (5.2.1)", groups)
    dsets = sorted({tuple(t["cell"]["push_distances"]) for t in phys})
    if len(dsets) > 1:
        groups = [("+".join(f"{d:g}" for d in ds) + " m",
                   [t for t in phys if tuple(t["cell"]["push_distances"]) == ds]) for ds in dsets]
        out["push_distances"] = _effect("Effect of the push distances (5.2.2)", groups)
    shapes = list(dict.fromkeys(t["cell"].get("shape", DEFAULT_SHAPE) for t in phys))
    if len(shapes) > 1 or shapes not in ([], [DEFAULT_SHAPE]):
        groups = [(name, [t for t in phys if t["cell"].get("shape", DEFAULT_SHAPE) == name]) for name in shapes]
        out["shape"] = _effect("By shape (distances compare headings modulo each shape's symmetry)", groups)
    return out


def _effect(title, groups):
    cols = ["trials", "rate ≤ 0.03 (perceived)", "rate ≤ 0.05 (perceived)", "rate ≤ 0.03 (true)",
            "rate ≤ 0.05 (true)", "length", "abs err x (cm)", "abs err y (cm)", "abs err θ (deg)"]
    rows = []
    for name, ts in groups:
        sp, st = stats.success(ts, "perceived"), stats.success(ts, "true")
        a = stats.accuracy(ts)
        rows.append([name, "ours", len(ts), sp["rate_003"], sp["rate_005"], st["rate_003"], st["rate_005"],
                     stats.length(ts)["length"], a["abs_x"], a["abs_y"], a["abs_theta"]])
    return {"title": title, "columns": ["group", "source", *cols], "rows": rows,
            "note": "Physics-based trials; length over machine-terminated trials."}


def termination_table(trials: list[dict]) -> dict:
    """How each method's trials ended: machine termination, manual termination (fault), push limit."""
    rows = []
    for method in (*method_order(trials), "baseline", "mpc"):
        ts = [t for t in trials if t["cell"]["method"] == method]
        if ts:
            k = stats.terminations(ts)
            rows.append([method, "ours", len(ts), k["machine"], k["manual"], k["limit"]])
    return {"title": "How the trials ended", "columns": ["group", "source", "trials", "machine", "manual", "limit"],
            "rows": rows, "note": "machine: perceived distance < 0.03 (with the belief filter: posterior "
                                  "P(distance < 0.03) >= 0.85; mpc: the loop stopped at the goal); manual: a fault "
                                  "(4.1.2); limit: the push limit (mpc: the run's time)."}


def overall(trials: list[dict]) -> dict:
    """The headline numbers of the physics-based trials (all trials if there are none); rates as fractions."""
    ts = physics(trials) or trials
    a = stats.accuracy(ts)
    sp, st = stats.success(ts, "perceived"), stats.success(ts, "true")
    return {
        "trials": len(ts),
        "success_003_true": st["rate_003"], "success_005_true": st["rate_005"],
        "success_003_perceived": sp["rate_003"], "success_005_perceived": sp["rate_005"],
        "mean_length": stats.length(ts)["length"]["mean"],
        "abs_err_x_cm": a["abs_x"]["mean"], "abs_err_y_cm": a["abs_y"]["mean"],
        "abs_err_theta_deg": a["abs_theta"]["mean"],
        "mean_err_x_cm": a["mean_x"]["mean"], "mean_err_y_cm": a["mean_y"]["mean"],
        "mean_err_theta_deg": a["mean_theta"]["mean"],
    }


CONTINUOUS_COLS = ["trials", "rate ≤ 0.03 (true)", "rate ≤ 0.01 m (true)", "sim time (s)", "time / stop-and-look"]


def continuous_table(trials: list[dict]) -> dict | None:
    """Stop-and-look against continuous on the same starts: for each stop-and-look method beside the continuous
    controller's trials ("mpc"), over the starts both ran (the same cell world and trial index), per material
    and overall: the share truly within 0.03 (pose distance) and within 0.01 m (position) of the goal, the
    mean simulated time (s) and the continuous loop's mean time over the method's. None without mpc trials."""
    def start_of(t):
        return Cell.from_dict(t["cell"]).world_code, t["trial_index"]

    mpc = {start_of(t): t for t in trials if t["cell"]["method"] == "mpc"}
    if not mpc:
        return None
    rows = []
    phys = [(start_of(t), t) for t in physics(trials)]
    for method in method_order([t for _, t in phys]):
        mine = {k: t for k, t in phys if t["cell"]["method"] == method and k in mpc}
        if not mine:
            continue
        for group in ("overall", *MATERIAL_ORDER):
            starts = [k for k, t in mine.items() if group in ("overall", t["cell"]["material"])]
            if not starts:
                continue
            looks, cont = [mine[k] for k in starts], [mpc[k] for k in starts]
            t_look, t_cont = _mean_time(looks), _mean_time(cont)
            rows.append([group, method, *_reach_row(looks), t_look, None])
            rows.append([group, "mpc", *_reach_row(cont), t_cont,
                         None if t_look in (None, 0.0) or t_cont is None else t_cont / t_look])
    return {"title": "Stop-and-look against continuous pushing, on the same starts", "columns":
            ["group", "source", *CONTINUOUS_COLS], "rows": rows,
            "note": "Final true pose; simulated time from the start to the end (the stop-and-look loop's laser "
                    "sweeps included, 1 s each); – where the world keeps no time (the model world)."}


def _reach_row(trials: list[dict]) -> list:
    """trials, the share truly within 0.03 of the goal (pose distance) and within 0.01 m (position)."""
    close = sum(float(np.hypot(*(np.asarray(final_poses(t["record"])[1][:2]) - t["record"]["goal"][:2]))) <= 0.01
                for t in trials)
    return [len(trials), stats.success(trials, "true")["rate_003"], close / len(trials)]


def _mean_time(trials: list[dict]) -> float | None:
    times = [t["record"].get("sim_time_s") for t in trials]
    return None if any(v is None for v in times) else float(np.mean(times))
