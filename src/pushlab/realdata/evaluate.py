"""Replay real pushes (MIT push dataset) through the push models and measure their error.

Each push: the object's measured initial pose, the tip's straight path from
`init_tip_pt` to `final_tip_pt`, tip radius 4.75 mm. Errors are against the measured
final pose: position error (mm) of the object frame's origin and absolute angle error
(deg, every difference wrapped to [-pi, pi)). Means are over pushes.

Physics defaults: pusher friction the files' mu (0.25); centre of friction at the
area centroid of the true outline (uniform steel objects; for tri1-3 the pose frame is
not the centroid); torque from uniform pressure over the true outline, passed to both
models as tau = c / R (see `pushlab.params`; R the largest COF-to-vertex distance).
mu_s and mass are irrelevant quasi-statically (they scale every force alike).

`mujoco` and `pybullet` (predictor names beside the models, the ENGINES): the MuJoCo world
(`pushlab.realdata.mit_replay`) and PyBullet with the same object, support and tip
(`pushlab.realdata.pybullet_replay`) on a seeded sample of `mujoco_sample` pushes per (surface,
shape, speed), any outline (a box or the outline's convex pieces); with either, every predictor is
reported on that same sample. They are not fitted: the files' pusher friction and MU_S_STEEL_ABS,
also under `fit`, unless a calibrated material (`pushlab.realdata.calibrate`) gives mu_p and mu_s.

`limit-surface-exact` (a predictor name beside the models): the exact limit surface of uniform
pressure over the true outline (`pushlab.models.exact_limit_surface`) instead of its ellipsoid; it
takes only mu_p and is slow (about 15 ms a push), so `fit` reports it with the physics defaults,
unfitted.

`limit-surface-pressure` (a predictor name beside the models): the exact limit surface of a fitted
non-negative pressure over the outline, PRESSURE_CELLS x PRESSURE_CELLS cells of PRESSURE_POINTS
support points, with its pusher friction (`pushlab.realdata.pressure_fit`, a sequential second-order
cone programme); under `fit` fitted on PRESSURE_TRAIN pushes of the same training half (the learning
curve's seeded choice; no learning curve: it takes about a minute a group), without `fit` uniform
pressure (the exact surface on the coarser grid).

`fit`: per (surface, shape, speed), a seeded random half of the pushes is the training
split; pusher friction and tau are grid-searched on it (minimising mean mm + mean deg),
then pusher friction, tau and the centre of friction are refined together (Nelder-Mead),
and every predictor, baselines included, is reported on the other half. The learning
curve refits on the first n of a seeded order of the training half (n in CURVE_SIZES)
and reports on the same test half.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, to_object_frames, to_world_frames, wrap_angle
from pushlab.models import MODEL_NAMES
from pushlab.models.contact import nearest_boundary
from pushlab.models.fitted import FIT_NAMES, model_reading_tau
from pushlab.models.limit_surface import torque_ratio
from pushlab.params import PhysicalParams
from pushlab.realdata import PushGroup, load_eval_dir
from pushlab.shapes import read_shapes, shape_polygon

MIT_TIP_RADIUS = 0.00475  # m, the dataset's steel pusher
DEFAULT_MU_S = 0.3  # box-table friction; drops out of quasi-static models
DEFAULT_MASS = 1.0  # kg; drops out of quasi-static models
TRAIN_FRACTION = 0.5
MU_GRID = np.linspace(0.0, 1.0, 11)
TAU_SCALE_GRID = np.geomspace(0.05, 2.0, 11)  # times the uniform-pressure tau
FIT_REFINEMENTS = 3  # coarse grid, then finer 5 x 5 grids around the best point
FIT_MAX_TRAIN = 200  # pushes per group used for the fit (keeps --fit fast)
REFINE_EVALUATIONS = 150  # Nelder-Mead evaluations of the joint refinement
COF_SCALE = 0.002  # m: the refinement's unit step of the centre of friction
CURVE_SIZES = (10, 25, 50, 100, 200)  # training pushes of the learning curve
EXACT_MODEL = "limit-surface-exact"
PRESSURE_MODEL = "limit-surface-pressure"
PRESSURE_CELLS = 5  # cells a side of the fitted pressure's grid
PRESSURE_POINTS = 100  # support points of the fitted pressure
PRESSURE_TRAIN = 100  # training pushes of the pressure fit (each step simulates them once per cell)
EVAL_MODELS = (*MODEL_NAMES, EXACT_MODEL, PRESSURE_MODEL)  # what evaluate and fit take besides mujoco
PHYSICS_ONLY = (EXACT_MODEL,)  # not fitted under --fit: reported with the physics defaults
PARAMETER_MODELS = tuple(m for m in EVAL_MODELS if m not in (EXACT_MODEL, PRESSURE_MODEL))  # `fit` fits their
# four parameters (FIT_NAMES) and draws their learning curve
MUJOCO = "mujoco"
ENGINES = (MUJOCO, "pybullet")
DEFAULT_MUJOCO_SAMPLE = 50  # pushes per (surface, shape, speed) simulated in MuJoCo


@dataclass(frozen=True)
class Replay:
    """One push group made ready for the models (all world frame, m, rad)."""

    group: PushGroup
    shape: Polygon
    cof: np.ndarray  # (2,) object frame
    tau: float  # uniform-pressure tau
    starts: np.ndarray  # (N, 2), moved out of the outline where needed
    directions: np.ndarray  # (N,)
    distances: np.ndarray  # (N,)
    moved_out: np.ndarray  # (N,) bool: the tip started overlapping the outline and was moved out


def prepare(group: PushGroup, outline: np.ndarray) -> Replay:
    """Shape, centre of friction, default tau and the tip paths of one push group."""
    shape = shape_polygon(group.shape, outline)
    cof = shape.centroid
    c = float(torque_ratio(outline, cof[None])[0])
    tau = c / shape.max_radius(about=cof)
    delta = group.final_tip - group.init_tip
    directions = np.arctan2(delta[:, 1], delta[:, 0])
    distances = np.hypot(delta[:, 0], delta[:, 1])
    starts, moved = _move_tips_out(shape, group.init_pose, group.init_tip, MIT_TIP_RADIUS)
    return Replay(group, shape, cof, tau, starts, directions, distances, moved)


def _move_tips_out(shape: Polygon, poses, tips, radius: float):
    """Tip starts the models can take: (starts (N, 2), moved (N,)).

    A disc overlapping the true outline (measurement error, up to ~2 mm) is moved out along
    the boundary normal (`moved`). A disc in a concavity of a non-convex outline stays where it
    is: both models find contact on the true outline.
    """
    local = to_object_frames(poses, tips)
    moved = shape.signed_distance(local) < radius - 1e-9
    for _ in range(3):  # near a corner one move can bring the disc close to the next edge
        closest, sdist, normal, _ = nearest_boundary(shape.vertices, local)
        step_out = moved & (sdist < radius - 1e-9)
        if not np.any(step_out):
            break
        local = np.where(step_out[:, None], closest + (radius + 1e-7) * normal, local)
    return to_world_frames(poses, local), moved


def errors(pred: np.ndarray, truth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-push position error (mm) and absolute wrapped angle error (deg)."""
    pos = 1000.0 * np.hypot(pred[:, 0] - truth[:, 0], pred[:, 1] - truth[:, 1])
    ang = np.degrees(np.abs(wrap_angle(pred[:, 2] - truth[:, 2])))
    return pos, ang


def replay_model(name: str):
    """The model `name` (one of EVAL_MODELS) as evaluate and fit run it: the limit-surface models read
    their torque ratio from tau (c = tau R), so every model shares the same torque parameter."""
    if name == EXACT_MODEL:
        from pushlab.models.exact_limit_surface import ExactLimitSurfaceModel

        return ExactLimitSurfaceModel()
    return model_reading_tau(name)


def pressure_predictor(replay: Replay, train=None):
    """The `limit-surface-pressure` predictor of one group: (model, values for `predict`, fit record or None).

    With training pushes `train` the pressure and pusher friction are fitted on them
    (`pushlab.realdata.pressure_fit.fit_pressure`); without, uniform pressure and the files' mu.
    """
    from pushlab.models.exact_limit_surface import ExactLimitSurfaceModel, pressure_cells

    pts, basis = pressure_cells(replay.shape, PRESSURE_CELLS, PRESSURE_POINTS)
    if train is None:
        return ExactLimitSurfaceModel(pressure=(pts, basis.sum(axis=1))), {"mu_p": float(replay.group.mu)}, None
    from pushlab.realdata.pressure_fit import fit_pressure

    def simulate(weights, mu):
        return predict(ExactLimitSurfaceModel(pressure=(pts, weights)), replay, {"mu_p": mu}, train)

    fitted = fit_pressure(simulate, replay.group.final_pose[train], basis)
    g = replay.group
    record = {"model": PRESSURE_MODEL, "surface": g.surface, "shape": g.shape, "vel": int(g.vel),
              "mu_p": fitted.mu_p, "cells": PRESSURE_CELLS, "q": [float(v) for v in fitted.q],
              "train_objective": list(fitted.objective), "train": int(len(train))}
    return ExactLimitSurfaceModel(pressure=(pts, basis @ fitted.q)), {"mu_p": fitted.mu_p}, record


def default_params(replay: Replay) -> dict[str, float]:
    """The physics defaults of the fitted parameters: the files' mu, uniform-pressure tau, the centroid."""
    return {"mu_p": float(replay.group.mu), "tau": float(replay.tau), "cof_x": float(replay.cof[0]),
            "cof_y": float(replay.cof[1])}


def predict(model, replay: Replay, values: dict, index=None) -> np.ndarray:
    """Final poses (len(index) * K, 3) for K parameter sets: `values` maps FIT_NAMES to arrays (K,) or
    floats (a missing name takes its physics default), parameter-major: row k * len(index) + j is push
    index[j] under set k."""
    g = replay.group
    idx = np.arange(len(g)) if index is None else np.asarray(index)
    full = {**default_params(replay), **values}
    k = max(np.size(full[name]) for name in FIT_NAMES)
    cols = {name: np.broadcast_to(np.asarray(full[name], float).reshape(-1), (k,)) for name in FIT_NAMES}
    n = len(idx)
    params = PhysicalParams(mu_s=DEFAULT_MU_S, mass=DEFAULT_MASS,
                            **{name: np.repeat(col, n) for name, col in cols.items()}).as_arrays(k * n)
    out = model.rollout(replay.shape, np.tile(g.init_pose[idx], (k, 1)), np.tile(replay.starts[idx], (k, 1)),
                        np.tile(replay.directions[idx], k), np.tile(replay.distances[idx], k), params,
                        MIT_TIP_RADIUS)
    return out.poses


def score(model, replay: Replay, values: dict, index) -> tuple[float, float]:
    """Mean position (mm) and angle (deg) error over pushes `index` under one parameter set."""
    pos, ang = errors(predict(model, replay, values, index), replay.group.final_pose[index])
    return float(pos.mean()), float(ang.mean())


def _tau_in_range(grid: np.ndarray) -> np.ndarray:
    """A tau grid clipped to tau's range [0, 1] (a fraction, see `pushlab.params`), repeats dropped."""
    return np.unique(np.clip(grid, 0.0, 1.0))


def fit(model, replay: Replay, train: np.ndarray) -> dict[str, float]:
    """Fitted FIT_NAMES minimising mean mm + mean deg on the training pushes.

    First (mu_p, tau) by a coarse-to-fine grid: the MU_GRID x TAU_SCALE_GRID grid, then
    FIT_REFINEMENTS - 1 grids of 5 x 5 spanning one coarse cell each side of the best point so far
    (halved each time); then mu_p, tau and the centre of friction together by Nelder-Mead
    (REFINE_EVALUATIONS evaluations, from the grid's best point, the centroid).
    """
    from scipy.optimize import minimize

    truth = replay.group.final_pose[train]
    best = (np.inf, float(replay.group.mu), replay.tau)
    mu_grid, tau_grid = MU_GRID, _tau_in_range(TAU_SCALE_GRID * replay.tau)
    dmu = np.diff(mu_grid[:2])[0]
    for level in range(FIT_REFINEMENTS):
        mus, taus = (a.ravel() for a in np.meshgrid(mu_grid, tau_grid, indexing="ij"))
        poses = predict(model, replay, {"mu_p": mus, "tau": taus}, train).reshape(len(mus), len(train), 3)
        for k in range(len(mus)):
            pos, ang = errors(poses[k], truth)
            value = float(pos.mean() + ang.mean())
            if value < best[0]:
                best = (value, float(mus[k]), float(taus[k]))
        mu_grid = np.unique(np.clip(np.linspace(best[1] - dmu, best[1] + dmu, 5), 0.0, None))
        # tau around its best point, in ratio: the coarse grid is geometric.
        ratio = (TAU_SCALE_GRID[1] / TAU_SCALE_GRID[0]) ** (0.5 ** level)
        tau_grid = _tau_in_range(best[2] * ratio ** np.linspace(-1.0, 1.0, 5))
        dmu /= 2.0
    _, mu0, tau0 = best

    def values(x):  # x: mu_p, log(tau / tau0), centre-of-friction offset in COF_SCALE units
        return {"mu_p": float(x[0]), "tau": float(min(tau0 * np.exp(x[1]), 1.0)),  # tau is a fraction <= 1
                "cof_x": float(replay.cof[0] + COF_SCALE * x[2]), "cof_y": float(replay.cof[1] + COF_SCALE * x[3])}

    def objective(x):
        if x[0] < 0.0:
            return np.inf
        return sum(score(model, replay, values(x), train))

    simplex = np.array([[mu0, 0, 0, 0], [mu0 + 0.05, 0, 0, 0], [mu0, 0.2, 0, 0], [mu0, 0, 1, 0], [mu0, 0, 0, 1]])
    res = minimize(objective, simplex[0], method="Nelder-Mead",
                   options={"initial_simplex": simplex, "maxfev": REFINE_EVALUATIONS, "xatol": 1e-3, "fatol": 1e-3})
    x = res.x if res.fun <= best[0] else simplex[0]
    return values(x)


def curve_subsets(train: np.ndarray, seed: int, key: str, sizes=CURVE_SIZES) -> dict[int, np.ndarray]:
    """The learning curve's training sets: the first min(n, len(train)) of a seeded order of `train`, for
    each n in `sizes` (nested: a larger set holds every smaller one)."""
    rng = np.random.default_rng([seed, 2, *key.encode()])
    order = rng.permutation(train)
    return {int(n): np.sort(order[:n]) for n in sizes}


def split(n: int, seed: int, key: str) -> tuple[np.ndarray, np.ndarray]:
    """Seeded train/test split of n pushes; `key` names the group so each group has its own stream."""
    rng = np.random.default_rng([seed, *key.encode()])
    perm = rng.permutation(n)
    cut = int(round(TRAIN_FRACTION * n))
    return np.sort(perm[:cut]), np.sort(perm[cut:])


def _row(model, group: PushGroup, shape: str, pos, ang) -> dict:
    return {"model": model, "surface": group.surface, "shape": shape, "vel": int(group.vel),
            "pushes": int(len(pos)), "pos_mm": float(np.mean(pos)), "angle_deg": float(np.mean(ang))}


def mujoco_sample(n: int, size: int, seed: int, key: str) -> np.ndarray:
    """Seeded sorted sample of min(size, n) of n push indices; `key` names the group."""
    rng = np.random.default_rng([seed, 1, *key.encode()])
    return np.sort(rng.permutation(n)[:min(size, n)])


def engine_replay(name: str):
    """The replay function of engine `name` (one of ENGINES): (outline, poses, starts, directions, distances,
    speed m/s, mu_p, tip_radius, mu_s=..., progress=...) -> final poses (N, 3)."""
    if name == MUJOCO:
        from pushlab.realdata.mit_replay import replay
    else:
        from pushlab.realdata.pybullet_replay import replay
    return replay


def evaluate(data_dir, models: list[str], do_fit: bool = False, seed: int = 0, progress: bool | None = None,
             mujoco_pushes: int = DEFAULT_MUJOCO_SAMPLE, curve_sizes=CURVE_SIZES, speeds=None,
             materials: dict | None = None) -> dict:
    """Replay every push in `data_dir` (the dataset root or its eval folder).

    models: names from EVAL_MODELS and/or ENGINES (see the module docstring; mujoco_pushes per group).
    speeds: optional pusher speeds (mm/s) to keep, default all. materials: optional {engine: Material} whose
    mu_p and mu_s the engine uses instead of the files' mu and MU_S_STEEL_ABS (a calibrated material).
    Returns {"rows": [...], "moved_out": n, "fits": [...], "split": str} (rows as the
    CLI prints them) and, with do_fit, "learning_curve": {"sizes": [...], "rows": [...]}, one row per
    (model, surface, speed, training pushes) over all shapes (each group trains on min(n, its training half)).
    """
    for name in models:
        if name not in EVAL_MODELS and name not in ENGINES:
            raise PushlabError(f"unknown model {name!r}: allowed {', '.join((*EVAL_MODELS, *ENGINES))} or all")
    engines = [m for m in models if m in ENGINES]
    use_mujoco = bool(engines)
    models = [m for m in models if m not in ENGINES]
    materials = materials or {}
    if use_mujoco and (int(mujoco_pushes) != mujoco_pushes or mujoco_pushes < 1):
        raise PushlabError(f"the MuJoCo sample must be a whole number of pushes >= 1, got {mujoco_pushes}")
    from pathlib import Path

    root = Path(data_dir)
    groups = load_eval_dir(root)
    if speeds is not None:
        groups = [g for g in groups if int(g.vel) in {int(v) for v in speeds}]
        if not groups:
            raise PushlabError(f"no push group at speed {', '.join(str(v) for v in speeds)} mm/s in {root}")
    shapes_path = root / "shapes.json" if (root / "shapes.json").is_file() else root.parent / "shapes.json"
    outlines = read_shapes(shapes_path)
    built = {name: replay_model(name) for name in models if name != PRESSURE_MODEL}
    per_push: dict[tuple, tuple] = {}  # (predictor, surface, vel) -> list of (shape, pos, ang)
    curve: dict[tuple, list] = {}  # (model, surface, vel, n) -> [pos arrays, ang arrays]
    rows, fits, moved = [], [], 0
    per_group = len(models) + (len(curve_sizes) * len([m for m in models if m in PARAMETER_MODELS]) if do_fit else 0)
    bar = tqdm(total=len(groups) * (per_group + 1 + mujoco_pushes * len(engines)), desc="evaluate",
               unit="step", disable=progress is False if progress is not None else None, leave=False)
    for group in groups:
        if group.shape not in outlines:
            raise PushlabError(f"shape {group.shape!r} of the eval files is not in {shapes_path}")
        replay = prepare(group, outlines[group.shape])
        moved += int(np.sum(replay.moved_out))
        key = f"{group.surface}/{group.shape}/{group.vel}"
        train, test = split(len(group), seed, key) if do_fit else (np.array([], int), np.arange(len(group)))
        if use_mujoco:
            test = test[mujoco_sample(len(test), int(mujoco_pushes), seed, key)]
        truth = group.final_pose[test]
        predictions = {f"file-baseline-{ls}": group.baselines[ls][test] for ls in ("quadratic", "poly4")
                       if ls in group.baselines}
        predictions["no-motion"] = group.init_pose[test]
        bar.update(1)
        for name, model in built.items():
            values = default_params(replay)
            if do_fit and name not in PHYSICS_ONLY:
                used = train[:FIT_MAX_TRAIN]
                values = fit(model, replay, used)
                fits.append({"model": name, "surface": group.surface, "shape": group.shape, "vel": int(group.vel),
                             **values, "tau_uniform": replay.tau, "train": int(len(used))})
                for n, subset in curve_subsets(train, seed, key, curve_sizes).items():
                    fitted = values if np.array_equal(subset, np.sort(used)) else fit(model, replay, subset)
                    pos, ang = errors(predict(model, replay, fitted, test), truth)
                    cell = curve.setdefault((name, group.surface, int(group.vel), n), [[], []])
                    cell[0].append(pos)
                    cell[1].append(ang)
                    bar.update(1)
            predictions[name] = predict(model, replay, values, test)
            bar.update(1)
        if PRESSURE_MODEL in models:
            chosen = curve_subsets(train, seed, key, (PRESSURE_TRAIN,))[PRESSURE_TRAIN] if do_fit else None
            model, values, record = pressure_predictor(replay, chosen)
            if record is not None:
                fits.append(record)
            predictions[PRESSURE_MODEL] = predict(model, replay, values, test)
            bar.update(1)
        for engine in engines:
            material = materials.get(engine)
            friction = ({} if material is None else {"mu_s": float(material.mu_s)})
            predictions[engine] = engine_replay(engine)(
                outlines[group.shape], group.init_pose[test], replay.starts[test], replay.directions[test],
                replay.distances[test], group.vel / 1000.0, float(group.mu if material is None else material.mu_p),
                MIT_TIP_RADIUS, progress=lambda: bar.update(1), **friction)
        for name, pred in predictions.items():
            pos, ang = errors(pred, truth)
            rows.append(_row(name, group, group.shape, pos, ang))
            per_push.setdefault((name, group.surface, group.vel), [group, [], []])
            per_push[(name, group.surface, group.vel)][1].append(pos)
            per_push[(name, group.surface, group.vel)][2].append(ang)
    bar.close()
    for (name, _, _), (group, pos, ang) in per_push.items():
        rows.append(_row(name, group, "all", np.concatenate(pos), np.concatenate(ang)))
    result = {"rows": rows, "moved_out": moved, "fits": fits,
              "split": ("test half" if do_fit else "all pushes") + (
                  f", engine sample of {mujoco_pushes} per group" if use_mujoco else "")}
    if do_fit:
        result["learning_curve"] = {
            "sizes": [int(n) for n in curve_sizes],
            "rows": [{"model": name, "surface": surface, "vel": vel, "train_pushes": n,
                      "pushes": int(sum(len(p) for p in pos)), "pos_mm": float(np.mean(np.concatenate(pos))),
                      "angle_deg": float(np.mean(np.concatenate(ang)))}
                     for (name, surface, vel, n), (pos, ang) in curve.items()]}
    return result


def format_table(result: dict) -> str:
    """A readable text table: one line per (surface, speed, shape), pos mm / angle deg per predictor."""
    rows = result["rows"]
    names = list(dict.fromkeys(r["model"] for r in rows))
    short = {"file-baseline-quadratic": "file quadratic", "file-baseline-poly4": "file poly4"}
    width = 16
    lines = []
    for surface, vel in dict.fromkeys((r["surface"], r["vel"]) for r in rows):
        lines.append(f"surface {surface}, {vel} mm/s ({result['split']}): mean position error mm / angle error deg")
        lines.append(f"{'shape':8} {'pushes':>6}  " + " ".join(f"{short.get(n, n)[:width]:>{width}}" for n in names))
        shapes = list(dict.fromkeys(r["shape"] for r in rows if (r["surface"], r["vel"]) == (surface, vel)))
        for shape in shapes:
            cells = {r["model"]: r for r in rows if (r["surface"], r["vel"], r["shape"]) == (surface, vel, shape)}
            n = next(iter(cells.values()))["pushes"]
            lines.append(f"{shape:8} {n:>6}  " + " ".join(
                f"{cells[m]['pos_mm']:>7.2f} /{cells[m]['angle_deg']:>6.2f}" if m in cells else " " * width
                for m in names))
        lines.append("")
    lines.append(f"pushes whose tip started overlapping the outline, moved out along the normal first: "
                 f"{result['moved_out']}")
    for f in result["fits"]:
        if f["model"] == PRESSURE_MODEL:
            lines.append(f"fit {f['model']} {f['surface']} {f['shape']} v{f['vel']}: mu_p {f['mu_p']:.3f}, "
                         f"{len(f['q'])} cells, training objective {f['train_objective'][0]:.2f} -> "
                         f"{f['train_objective'][-1]:.2f} on {f['train']} pushes")
            continue
        lines.append(f"fit {f['model']} {f['surface']} {f['shape']} v{f['vel']}: mu_p {f['mu_p']:.3f}, "
                     f"tau {f['tau']:.3f} (uniform {f['tau_uniform']:.3f}), cof ({1000 * f['cof_x']:.1f}, "
                     f"{1000 * f['cof_y']:.1f}) mm, on {f['train']} training pushes")
    curve = result.get("learning_curve")
    if curve:
        lines.append("learning curve (test half, all shapes): training pushes per group -> pos mm / angle deg")
        for (name, surface, vel) in dict.fromkeys((r["model"], r["surface"], r["vel"]) for r in curve["rows"]):
            cells = [r for r in curve["rows"] if (r["model"], r["surface"], r["vel"]) == (name, surface, vel)]
            lines.append(f"  {name} {surface} {vel} mm/s: " + ", ".join(
                f"{r['train_pushes']}: {r['pos_mm']:.2f} / {r['angle_deg']:.2f}" for r in cells))
    return "\n".join(lines)
