"""Which simulator pushes like the real world: the page docs/simulators.md and its summary tables.

Reads the JSON that these commands print or write (run them first; the engines take a seeded sample of each
shape's test half, the models the whole test half; calibrate measures before/after on the same sample):

    pushlab evaluate --data DATA --fit --model limit-surface-pressure,limit-surface-exact --json > models.json
    pushlab evaluate --data DATA --fit --model limit-surface-exact,mujoco,pybullet --speed 10 \
        --mujoco-sample 10 --json > engines-v10.json                   # and --speed 20 > engines-v20.json
    pushlab calibrate --data DATA --engine mujoco --out mujoco.json      # and --engine pybullet --out pybullet.json
    pushlab evaluate --data DATA --fit --model mujoco,pybullet --speed 10 --mujoco-sample 10 \
        --material mujoco.json --material pybullet.json --json > calibrated.json

and prints (1) the fitted pressure against the files' poly4 on the test half, per speed, all shapes, with
the gain in per cent, (2) the engines against the real pushes on their sample, (3) the calibrations, (4)
which engine is closer, and writes the page with one table per shape (`--out`):

    python benchmarks/simulators.py --models models.json --engines engines-v10.json [engines-v20.json ...]
        [--calibration mujoco.json pybullet.json] [--calibrated calibrated.json] [--out PAGE.md]

The runs behind docs/simulators.md are kept in benchmarks/simulators-runs/ (models.json, engines-v10.json,
engines-v20.json, the material files mujoco.json and pybullet.json, calibrated.json):

    python benchmarks/simulators.py --models benchmarks/simulators-runs/models.json \
        --engines benchmarks/simulators-runs/engines-v10.json benchmarks/simulators-runs/engines-v20.json \
        --calibration benchmarks/simulators-runs/mujoco.json benchmarks/simulators-runs/pybullet.json \
        --calibrated benchmarks/simulators-runs/calibrated.json --out docs/simulators.md
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from pushlab.realdata.calibrate import SIGNIFICANCE

POLY4, PRESSURE, EXACT = "file-baseline-poly4", "limit-surface-pressure", "limit-surface-exact"
NAMES = {"file-baseline-quadratic": "dataset's quadratic fit", POLY4: "dataset's poly4 fit",
         EXACT: "exact limit surface, uniform pressure (unfitted)", PRESSURE: "fitted pressure grid (ours)",
         "mujoco": "MuJoCo world", "pybullet": "PyBullet", "no-motion": "no motion"}
ENGINES = ("mujoco", "pybullet")


def _rows(paths):
    """The rows of every `evaluate --json` file in `paths`, in order."""
    return [r for path in paths for r in json.loads(Path(path).read_text())["rows"]]


def _cell(r):
    return f"{r['pos_mm']:.2f} / {r['angle_deg']:.2f}"


def gain(new: float, old: float) -> float:
    """Per cent by which `new` is below `old` (positive: better)."""
    return 100.0 * (old - new) / old


def pressure_summary(models) -> list[str]:
    """Markdown lines: the fitted pressure against poly4 on the test half, all shapes, per (surface, speed)."""
    out = ["| surface, speed | pushes | dataset's poly4 mm / deg | fitted pressure mm / deg | gain position | "
           "gain angle |", "| --- | --- | --- | --- | --- | --- |"]
    for r in models:
        if r["model"] != PRESSURE or r["shape"] != "all":
            continue
        p = next(q for q in models if (q["model"], q["shape"], q["surface"], q["vel"]) == (POLY4, "all", r["surface"],
                                                                                          r["vel"]))
        out.append(f"| {r['surface']}, {r['vel']} mm/s | {r['pushes']} | {_cell(p)} | {_cell(r)} | "
                   f"{gain(r['pos_mm'], p['pos_mm']):+.1f} % | {gain(r['angle_deg'], p['angle_deg']):+.1f} % |")
    return out


def engine_summary(engines, calibrated) -> list[str]:
    """Markdown lines: every predictor on the engines' sample, all shapes, per (surface, speed)."""
    out = ["| predictor | surface, speed | pushes | mm / deg | vs the exact limit surface (mm, deg) |",
           "| --- | --- | --- | --- | --- |"]
    exact = {(r["surface"], r["vel"]): r for r in engines if r["model"] == EXACT and r["shape"] == "all"}
    for label, rows in (("", engines), (" calibrated", calibrated)):
        for r in rows:
            if r["shape"] != "all" or (label and r["model"] not in ENGINES) or r["model"] == "no-motion":
                continue
            e = exact[(r["surface"], r["vel"])]
            out.append(f"| {NAMES.get(r['model'], r['model'])}{label} | {r['surface']}, {r['vel']} mm/s | "
                       f"{r['pushes']} | {_cell(r)} | {r['pos_mm'] / e['pos_mm']:.2f} x, "
                       f"{r['angle_deg'] / e['angle_deg']:.2f} x |")
    return out


def shape_tables(models, engines, calibrated) -> list[str]:
    """Markdown lines: one table per shape, a row per predictor, a column per speed."""
    out = []
    shapes = list(dict.fromkeys(r["shape"] for r in models + engines if r["shape"] != "all"))
    vels = sorted({r["vel"] for r in models + engines})
    for shape in shapes:
        out += [f"### {shape}", "", "| predictor | split | " + " | ".join(f"{v} mm/s mm / deg (pushes)" for v in vels)
                + " |", "| --- | --- | " + " | ".join("---" for _ in vels) + " |"]
        for split, label, rows in (("test half", "", models), ("engine sample", "", engines),
                                   ("engine sample", " calibrated", calibrated)):
            names = list(dict.fromkeys(r["model"] for r in rows if r["shape"] == shape))
            for name in names:
                if name == "no-motion" or (label and name not in ENGINES):
                    continue
                cells = []
                for v in vels:
                    r = next((q for q in rows if (q["model"], q["shape"], q["vel"]) == (name, shape, v)), None)
                    cells.append(f"{_cell(r)} ({r['pushes']})" if r else "")
                out.append(f"| {NAMES.get(name, name)}{label} | {split} | " + " | ".join(cells) + " |")
        out.append("")
    return out


def closer_engine(engines, calibrated) -> list[str]:
    """Markdown lines: which engine is closer to the real pushes per (surface, speed) on the engine sample,
    by how much (the other's error over its error), and on how many shapes it has both errors lower."""
    out = []
    for label, rows in (("default settings", engines), ("calibrated materials", calibrated)):
        alls = {(r["model"], r["surface"], r["vel"]): r for r in rows if r["shape"] == "all"}
        for surface, vel in dict.fromkeys((s, v) for m, s, v in alls if m in ENGINES):
            pair = [alls.get((m, surface, vel)) for m in ENGINES]
            if None in pair:
                continue
            best, other = sorted(pair, key=lambda r: r["pos_mm"] + r["angle_deg"])
            by_shape = {(r["model"], r["shape"]): r for r in rows if (r["surface"], r["vel"]) == (surface, vel)}
            shapes = [s for m, s in by_shape if m == best["model"] and s != "all" and (other["model"], s) in by_shape]
            wins = sum(by_shape[(best["model"], s)]["pos_mm"] < by_shape[(other["model"], s)]["pos_mm"]
                       and by_shape[(best["model"], s)]["angle_deg"] < by_shape[(other["model"], s)]["angle_deg"]
                       for s in shapes)
            out.append(f"- {surface}, {vel} mm/s, {label}: {NAMES[best['model']]} is closer to the real pushes, "
                       f"{_cell(best)} against {NAMES[other['model']]}'s {_cell(other)} mm / deg "
                       f"({other['pos_mm'] / best['pos_mm']:.2f} x its position error, "
                       f"{other['angle_deg'] / best['angle_deg']:.2f} x its angle error); lower in both on "
                       f"{wins} of {len(shapes)} shapes")
    return out


def calibration_lines(paths) -> list[str]:
    out = []
    for path in paths:
        c = json.loads(Path(path).read_text())["calibration"]
        low = min(c["search"], key=lambda s: s["pos_mm"] + s["angle_deg"])
        out.append(f"- {c['engine']} on {c['surface']} at {c['speed']} mm/s: mu_p {c['mu_p']:.2f}, "
                   f"mu_s {c['mu_s']:.2f} "
                   f"(defaults {c['default_mu_p']:.2f}, {c['default_mu_s']:.2f}), searched on {c['train_pushes']} "
                   f"training pushes over {len(c['search'])} settings (lowest training error: mu_p "
                   f"{low['mu_p']:.2f}, mu_s {low['mu_s']:.2f} at {_cell(low)} mm / deg; a setting replaces the "
                   f"best so far only if it gains {SIGNIFICANCE:g} paired standard errors); held-out "
                   f"{c['test_pushes']} pushes: before {_cell(c['before'])}, after {_cell(c['after'])}, "
                   f"exact limit surface {_cell(c['exact'])} mm / deg (after / exact: "
                   f"{c['after']['pos_mm'] / c['exact']['pos_mm']:.2f} x, "
                   f"{c['after']['angle_deg'] / c['exact']['angle_deg']:.2f} x)")
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", required=True, help="evaluate --fit --json with limit-surface-pressure")
    ap.add_argument("--engines", required=True, nargs="+", help="evaluate --fit --json with mujoco,pybullet (a file "
                    "per speed)")
    ap.add_argument("--calibrated", nargs="*", default=[],
                    help="evaluate --fit --json of the engines with their calibrated materials")
    ap.add_argument("--calibration", nargs="*", default=[], help="material files pushlab calibrate wrote")
    ap.add_argument("--out", help="write the page here (Markdown)")
    args = ap.parse_args()
    models, engines, calibrated = _rows([args.models]), _rows(args.engines), _rows(args.calibrated)
    summary, engine_lines, cal = pressure_summary(models), engine_summary(engines, calibrated), \
        calibration_lines(args.calibration)
    closer = closer_engine(engines, calibrated)
    print("\n".join(summary + [""] + engine_lines + [""] + cal + [""] + closer))
    if args.out:
        page = ["# Which simulator pushes like the real world", "",
                "Real pushes: the MIT push dataset's held-out files (abs surface, 11 steel shapes, a 4.75 mm steel "
                "tip). Errors are the mean final position error (mm) and absolute angle error (deg) against the "
                "measured final pose. `--fit` splits each (shape, speed) in seeded halves; everything fitted sees "
                "only the training half and is measured on the test half. The engines are slow (a few seconds a "
                "push on a busy 2-core machine), so they replay a seeded sample of 10 test-half pushes per shape "
                "(`evaluate --mujoco-sample 10`), and every other predictor is also reported on that sample.",
                "", "Written by `benchmarks/simulators.py` from the JSON of the commands in its docstring (kept in "
                "`benchmarks/simulators-runs/`); run with the other sessions' work on the same 2 cores.", "",
                "## The fitted pressure grid against the dataset's poly4 (test half, all shapes)", "",
                "One procedure for every shape and speed (`pushlab.realdata.pressure_fit`): the exact limit surface "
                "of a non-negative 5 x 5 grid of pressure over the outline and the pusher friction, fitted on 100 "
                "training pushes by a sequential second-order cone programme (cvxpy, Clarabel).", "", *summary, "",
                "## The engines against real pushes (engine sample, all shapes)", "",
                "Settings: `pushlab.realdata.mit_replay` (the MuJoCo world: elliptic cones, soft support spheres, "
                "2 ms step) and `pushlab.realdata.pybullet_replay` (its docstring lists Bullet's contact settings: "
                "1/240 s step, implicit cone friction, soft floor contacts).", "", *engine_lines, ""]
        if cal:
            page += ["## Calibrated worlds (`pushlab calibrate`)", "", *cal, ""]
        page += ["## Which engine is closer", "", "Mean position plus angle error on the engine sample (the "
                 "settings: the engines' defaults above, the calibrated materials listed above).", "", *closer, "",
                 "## Per shape", "", *shape_tables(models, engines, calibrated)]
        Path(args.out).write_text("\n".join(page))


if __name__ == "__main__":
    main()
