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

`mujoco` (a predictor name beside the models): the MuJoCo world (`pushlab.world.mit_replay`)
on a seeded sample of `mujoco_sample` pushes per (surface, shape, speed), boxes (rect1-3) only;
with it every predictor is reported on that same sample (other shapes are skipped). It is not
fitted: physics defaults (pusher friction the files' mu) also under `fit`.

`fit`: per (surface, shape, speed), a seeded random half of the pushes is the training
split; pusher friction and tau are grid-searched on it (minimising mean mm + mean deg)
and every predictor, baselines included, is reported on the other half.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from pushlab.data import PushGroup, load_eval_dir, read_shapes
from pushlab.data.shapes import shape_polygon
from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, wrap_angle
from pushlab.models import MODEL_NAMES, get_model
from pushlab.models.contact import nearest_boundary
from pushlab.models.limit_surface import LimitSurfaceModel, torque_ratio
from pushlab.params import PhysicalParams

MIT_TIP_RADIUS = 0.00475  # m, the dataset's steel pusher
DEFAULT_MU_S = 0.3  # box-table friction; drops out of quasi-static models
DEFAULT_MASS = 1.0  # kg; drops out of quasi-static models
TRAIN_FRACTION = 0.5
MU_GRID = np.linspace(0.0, 1.0, 11)
TAU_SCALE_GRID = np.geomspace(0.05, 2.0, 11)  # times the uniform-pressure tau
FIT_REFINEMENTS = 3  # coarse grid, then finer 5 x 5 grids around the best point
FIT_MAX_TRAIN = 200  # pushes per group used for the grid search (keeps --fit fast)
MUJOCO = "mujoco"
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
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    rel = tips - poses[:, :2]
    local = np.stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]], axis=1)
    moved = shape.signed_distance(local) < radius - 1e-9
    for _ in range(3):  # near a corner one move can bring the disc close to the next edge
        closest, sdist, normal, _ = nearest_boundary(shape.vertices, local)
        step_out = moved & (sdist < radius - 1e-9)
        if not np.any(step_out):
            break
        local = np.where(step_out[:, None], closest + (radius + 1e-7) * normal, local)
    world = poses[:, :2] + np.stack([c * local[:, 0] - s * local[:, 1], s * local[:, 0] + c * local[:, 1]], 1)
    return world, moved


def errors(pred: np.ndarray, truth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-push position error (mm) and absolute wrapped angle error (deg)."""
    pos = 1000.0 * np.hypot(pred[:, 0] - truth[:, 0], pred[:, 1] - truth[:, 1])
    ang = np.degrees(np.abs(wrap_angle(pred[:, 2] - truth[:, 2])))
    return pos, ang


def _model(name: str):
    model = get_model(name)
    if isinstance(model, LimitSurfaceModel):
        # Read the torque ratio from tau so both models share the same torque parameter.
        model = dataclasses.replace(model, torque_from="tau")
    return model


def predict(model, replay: Replay, mu_p, tau, index=None) -> np.ndarray:
    """Final poses (len(index) * K, 3) for K parameter pairs mu_p, tau (arrays (K,) or floats),
    parameter-major: row k * len(index) + j is push index[j] under parameters k."""
    g = replay.group
    idx = np.arange(len(g)) if index is None else np.asarray(index)
    mu_p, tau = np.atleast_1d(mu_p).astype(float), np.atleast_1d(tau).astype(float)
    k, n = len(mu_p), len(idx)
    params = PhysicalParams(mu_s=DEFAULT_MU_S, mu_p=np.repeat(mu_p, n), tau=np.repeat(tau, n),
                            mass=DEFAULT_MASS, cof_x=replay.cof[0], cof_y=replay.cof[1]).as_arrays(k * n)
    out = model.rollout(replay.shape, np.tile(g.init_pose[idx], (k, 1)), np.tile(replay.starts[idx], (k, 1)),
                        np.tile(replay.directions[idx], k), np.tile(replay.distances[idx], k), params,
                        MIT_TIP_RADIUS)
    return out.poses


def fit(model, replay: Replay, train: np.ndarray) -> tuple[float, float]:
    """Coarse-to-fine grid search of (mu_p, tau) minimising mean mm + mean deg on the training pushes:
    the MU_GRID x TAU_SCALE_GRID grid, then FIT_REFINEMENTS - 1 grids of 5 x 5 spanning one coarse cell
    each side of the best point so far (halved each time)."""
    truth = replay.group.final_pose[train]
    best = (np.inf, float(replay.group.mu), replay.tau)
    mu_grid, tau_grid = MU_GRID, TAU_SCALE_GRID * replay.tau
    dmu = np.diff(mu_grid[:2])[0]
    for level in range(FIT_REFINEMENTS):
        mus, taus = (a.ravel() for a in np.meshgrid(mu_grid, tau_grid, indexing="ij"))
        poses = predict(model, replay, mus, taus, train).reshape(len(mus), len(train), 3)
        for k in range(len(mus)):
            pos, ang = errors(poses[k], truth)
            score = float(pos.mean() + ang.mean())
            if score < best[0]:
                best = (score, float(mus[k]), float(taus[k]))
        mu_grid = np.unique(np.clip(np.linspace(best[1] - dmu, best[1] + dmu, 5), 0.0, None))
        # tau around its best point, in ratio: the coarse grid is geometric.
        ratio = (TAU_SCALE_GRID[1] / TAU_SCALE_GRID[0]) ** (0.5 ** level)
        tau_grid = best[2] * ratio ** np.linspace(-1.0, 1.0, 5)
        dmu /= 2.0
    return best[1], best[2]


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


def evaluate(data_dir, models: list[str], do_fit: bool = False, seed: int = 0, progress: bool | None = None,
             mujoco_pushes: int = DEFAULT_MUJOCO_SAMPLE) -> dict:
    """Replay every push in `data_dir` (the dataset root or its eval folder).

    models: names from MODEL_NAMES and/or "mujoco" (see the module docstring; mujoco_pushes per group).
    Returns {"rows": [...], "moved_out": n, "fits": [...]} (rows as the CLI prints them).
    """
    for name in models:
        if name not in MODEL_NAMES and name != MUJOCO:
            raise PushlabError(f"unknown model {name!r}: allowed {', '.join(MODEL_NAMES)}, {MUJOCO} or all")
    use_mujoco = MUJOCO in models
    models = [m for m in models if m != MUJOCO]
    if use_mujoco and (int(mujoco_pushes) != mujoco_pushes or mujoco_pushes < 1):
        raise PushlabError(f"the MuJoCo sample must be a whole number of pushes >= 1, got {mujoco_pushes}")
    from pathlib import Path

    root = Path(data_dir)
    groups = load_eval_dir(root)
    shapes_path = root / "shapes.json" if (root / "shapes.json").is_file() else root.parent / "shapes.json"
    outlines = read_shapes(shapes_path)
    built = {name: _model(name) for name in models}
    per_push: dict[tuple, tuple] = {}  # (predictor, surface, vel) -> list of (shape, pos, ang)
    rows, fits, moved = [], [], 0
    if use_mujoco:
        from pushlab.world.mit_replay import box_size_of

        def _is_box(outline):
            try:
                box_size_of(outline)
            except PushlabError:
                return False
            return True

        groups = [g for g in groups if g.shape in outlines and _is_box(outlines[g.shape])]
        if not groups:
            raise PushlabError("the MuJoCo predictor replays boxes only (rect1-3): none in the data")
    bar = tqdm(total=len(groups) * (len(models) + 1 + (mujoco_pushes if use_mujoco else 0)), desc="evaluate",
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
            mu_p, tau = float(group.mu), replay.tau
            if do_fit:
                mu_p, tau = fit(model, replay, train[:FIT_MAX_TRAIN])
                fits.append({"model": name, "surface": group.surface, "shape": group.shape, "vel": int(group.vel),
                             "mu_p": mu_p, "tau": tau, "tau_uniform": replay.tau, "train": int(len(train))})
            predictions[name] = predict(model, replay, mu_p, tau, test)
            bar.update(1)
        if use_mujoco:
            from pushlab.world.mit_replay import replay as mujoco_replay

            predictions[MUJOCO] = mujoco_replay(outlines[group.shape], group.init_pose[test], replay.starts[test],
                                                replay.directions[test], replay.distances[test],
                                                group.vel / 1000.0, float(group.mu), MIT_TIP_RADIUS,
                                                progress=lambda: bar.update(1))
        for name, pred in predictions.items():
            pos, ang = errors(pred, truth)
            rows.append(_row(name, group, group.shape, pos, ang))
            per_push.setdefault((name, group.surface, group.vel), [group, [], []])
            per_push[(name, group.surface, group.vel)][1].append(pos)
            per_push[(name, group.surface, group.vel)][2].append(ang)
    bar.close()
    for (name, _, _), (group, pos, ang) in per_push.items():
        rows.append(_row(name, group, "all", np.concatenate(pos), np.concatenate(ang)))
    return {"rows": rows, "moved_out": moved, "fits": fits,
            "split": ("test half" if do_fit else "all pushes") + (
                f", MuJoCo sample of {mujoco_pushes} per group" if use_mujoco else "")}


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
        lines.append(f"fit {f['model']} {f['surface']} {f['shape']} v{f['vel']}: mu_p {f['mu_p']:.3f}, "
                     f"tau {f['tau']:.3f} (uniform {f['tau_uniform']:.3f}), on {f['train']} training pushes")
    return "\n".join(lines)
