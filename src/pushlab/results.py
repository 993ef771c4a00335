"""Results as tables: `load(PATH)` reads a campaign store (SQLite) or a demo's experiment.json into
two pandas DataFrames, one row per trial and one row per push, with the columns below.

    from pushlab import results
    r = results.load("r.sqlite")
    r.trials.groupby(["material", "method"]).reached.mean()
    r.pushes.query("trial_index == 0")[["push", "true_x", "true_y", "true_theta"]]

Units: SI throughout, angles in radians (the `_theta` columns, `direction`), lengths in metres, time in
seconds; the store and experiment.json hold the same units (their "units" entry says so:
`pushlab.outputs.UNITS`). The schema is
versioned (`SCHEMA_VERSION`); a column's meaning never changes within a version.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from pushlab.errors import PushlabError
from pushlab.experiments.store import ResultStore

SCHEMA_VERSION = 2  # 2: the continuous controller's trials (method mpc) and sim_time_s

# name: (pandas dtype, unit, meaning). The configuration columns come from the trial's cell
# (`pushlab.experiments.config.Cell`) or the demo's configuration.
TRIAL_COLUMNS = {
    "source": ("string", "", "the store's configuration hash of the trial's cell, or 'demo' for an experiment.json"),
    "trial_index": ("int64", "", "the trial's index within its cell (0 for a demo)"),
    "material": ("string", "", "paper, acrylic, cotton or rubber"),
    "method": ("string", "", "sampling, mean, belief, baseline, or mpc (pushed without stopping: no pushes)"),
    "cost": ("string", "", "distance or safety (none for the baseline)"),
    "model": ("string", "", "the planning model: thesis, thesis-literal or limit-surface"),
    "estimator": ("string", "", "none (the thesis's loop) or filter"),
    "shape": ("string", "", "the outline's name (box:WxL, an MIT name, or polygon:...)"),
    "pusher": ("string", "", "tip or panda"),
    "lookahead": ("string", "", "greedy or two"),
    "seed": ("int64", "", "the campaign's (or the demo's) seed"),
    "goal_x": ("float64", "m", "the goal pose, world frame"),
    "goal_y": ("float64", "m", ""),
    "goal_theta": ("float64", "rad", ""),
    "start_x": ("float64", "m", "the true start pose, world frame"),
    "start_y": ("float64", "m", ""),
    "start_theta": ("float64", "rad", ""),
    "reached": ("bool", "", "machine termination: the estimate was within the tolerance"),
    "fault": ("string", "", "the fault that ended the trial (unwanted contact, object lost, ...), else missing"),
    "termination_rule": ("string", "", "when the loop stopped by itself, in words"),
    "pushes": ("int64", "", "pushes made (a faulted one included)"),
    "final_true_distance": ("float64", "m", "distance of 4.3.2 from the true final pose to the goal"),
    "final_perceived_distance": ("float64", "m", "the same from the robot's final estimate"),
    "symmetry_order": ("int64", "", "the outline's n-fold rotational symmetry (headings compare modulo it)"),
    "sim_time_s": ("float64", "s", "simulated time from the start to the end, each laser sweep 1 s; missing where "
                                   "the world keeps no time (the model world)"),
    "wall_s": ("float64", "s", "the trial's wall time (not part of the outcome; missing for a demo)"),
}
PUSH_COLUMNS = {
    "source": ("string", "", "as in trials: the trial's cell hash or 'demo'"),
    "trial_index": ("int64", "", "as in trials"),
    "push": ("int64", "", "the push's number within its trial, from 1"),
    "before_x": ("float64", "m", "the estimated pose the push was planned from, world frame"),
    "before_y": ("float64", "m", ""),
    "before_theta": ("float64", "rad", ""),
    "start_x": ("float64", "m", "where the tip centre started (the command), world frame"),
    "start_y": ("float64", "m", ""),
    "direction": ("float64", "rad", "the push's direction, world frame"),
    "distance": ("float64", "m", "how far the tip centre moved"),
    "predicted_x": ("float64", "m", "the pose the planner predicted (mean over its samples)"),
    "predicted_y": ("float64", "m", ""),
    "predicted_theta": ("float64", "rad", ""),
    "perceived_x": ("float64", "m", "the pose perceived after the push"),
    "perceived_y": ("float64", "m", ""),
    "perceived_theta": ("float64", "rad", ""),
    "true_x": ("float64", "m", "the true pose after the push"),
    "true_y": ("float64", "m", ""),
    "true_theta": ("float64", "rad", ""),
    "expected_cost": ("float64", "", "the planner's expected cost of the push (4.3.2)"),
    "modes": ("string", "", "the predicted contact modes, ' > '-joined (docs: Concepts)"),
    "fault": ("string", "", "the push's fault, else missing"),
}


@dataclass
class Results:
    """What `load` returns: the two tables, the source's metadata, and the records they were built from."""

    trials: pd.DataFrame
    pushes: pd.DataFrame
    meta: dict = field(default_factory=dict)
    records: list[dict] = field(default_factory=list, repr=False)  # the stored trial results, as written


def load(path) -> Results:
    """Read a campaign store (`.sqlite`), a demo's `experiment.json`, or a folder holding one.

    A store is read without write access; a missing, foreign or damaged file raises PushlabError
    naming it (as `pushlab report` does)."""
    path = Path(path)
    if path.is_dir():
        path = path / "experiment.json"
    if path.suffix == ".json":
        return _from_experiment(path)
    store = ResultStore.open(path)
    try:
        records, meta = store.trials(), store.meta()
    finally:
        store.close()
    return from_records(records, meta)


def from_records(records: list[dict], meta: dict | None = None) -> Results:
    """The tables of stored trial results (each with its cell's configuration under "cell")."""
    trials = [_trial_row(r["cell_hash"], r["trial_index"], r["cell"], r["record"], r.get("wall_s")) for r in records]
    pushes = [row for r in records for row in _push_rows(r["cell_hash"], r["trial_index"], r["record"])]
    return Results(_frame(trials, TRIAL_COLUMNS), _frame(pushes, PUSH_COLUMNS), dict(meta or {}), list(records))


def _from_experiment(path: Path) -> Results:
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise PushlabError(f"no experiment.json at {str(path)!r}") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise PushlabError(f"{str(path)!r} is not a readable experiment.json: {exc}") from None
    if not isinstance(data, dict) or not {"config", "pushes", "goal", "start_true"} <= set(data):
        raise PushlabError(f"{str(path)!r} is not a pushlab experiment.json (it lacks config, pushes, goal or "
                           "start_true; files written before the results schema carry no config)")
    record = {k: v for k, v in data.items() if k not in ("config", "pushlab", "units")}
    result = {"cell_hash": "demo", "trial_index": 0, "cell": data["config"], "record": record}
    meta = {"pushlab": data.get("pushlab"), "units": data.get("units")}
    return Results(_frame([_trial_row("demo", 0, data["config"], record, None)], TRIAL_COLUMNS),
                   _frame(_push_rows("demo", 0, record), PUSH_COLUMNS), meta, [result])


def _trial_row(source: str, index: int, config: dict, record: dict, wall_s) -> dict:
    goal, start = record["goal"], record["start_true"]
    return {"source": source, "trial_index": int(index), "material": config.get("material"),
            "method": config.get("method"), "cost": config.get("cost"), "model": config.get("model", "thesis"),
            "estimator": config.get("estimator", "none"), "shape": config.get("shape", "box:0.10x0.15"),
            "pusher": config.get("pusher", "tip"), "lookahead": config.get("lookahead", "greedy"),
            "seed": config.get("seed", 0), "goal_x": goal[0], "goal_y": goal[1], "goal_theta": goal[2],
            "start_x": start[0], "start_y": start[1], "start_theta": start[2], "reached": bool(record["reached"]),
            "fault": record["fault"], "termination_rule": record.get("termination_rule"),
            "pushes": len(record["pushes"]), "final_true_distance": record["final_true_distance"],
            "final_perceived_distance": record["final_perceived_distance"],
            "symmetry_order": record.get("symmetry_order", 1), "sim_time_s": record.get("sim_time_s"),
            "wall_s": wall_s}


def _push_rows(source: str, index: int, record: dict) -> list[dict]:
    rows = []
    for n, p in enumerate(record["pushes"], 1):
        row = {"source": source, "trial_index": int(index), "push": n, "start_x": p["push"]["start"][0],
               "start_y": p["push"]["start"][1], "direction": p["push"]["direction"],
               "distance": p["push"]["distance"], "expected_cost": p["expected_cost"],
               "modes": " > ".join(p["states"]), "fault": p.get("fault")}
        for name in ("before", "predicted", "perceived", "true"):
            row[f"{name}_x"], row[f"{name}_y"], row[f"{name}_theta"] = p[name]
        rows.append(row)
    return rows


def _frame(rows: list[dict], columns: dict) -> pd.DataFrame:
    frame = pd.DataFrame(rows, columns=list(columns))
    return frame.astype({name: dtype for name, (dtype, _, _) in columns.items()})


def schema_table(columns: dict) -> str:
    """A schema as a Markdown table (column, type, unit, meaning), for the documentation."""
    lines = ["| column | type | unit | meaning |", "|---|---|---|---|"]
    lines += [f"| `{name}` | {dtype} | {unit or '-'} | {meaning} |" for name, (dtype, unit, meaning) in columns.items()]
    return "\n".join(lines)
