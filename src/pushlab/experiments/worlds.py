"""Which world a trial runs in: the MuJoCo world (the truth) or, for tests and quick runs, a ModelWorld.

`make_world(cell, start, seed)` returns (world, shape). The ModelWorld's hidden
truth is the thesis model itself with the material's friction and mass
(pushlab.world.materials; the mass by the outline's area), tau 0.54 for a flat bottom and 1.0 for corner feet
(the reading of params.py), the centre of friction at the area centroid plus the cell's offset (m,
box frame), the cell's calibration offset, and Gaussian perception noise of 5 mm and 2 deg ("laser") or none
("perfect").
"""

from __future__ import annotations

import math

import numpy as np

from pushlab.experiments.config import Cell
from pushlab.geometry import Pose

MODEL_WORLD_NOISE = (0.005, math.radians(2.0))  # m, rad: perception noise of the "laser" ModelWorld
# tau of each support as measured in the MuJoCo world (tests/world: grid 0.549, corner feet 1.00 of R).
TAU_BY_SUPPORT = {"grid": 0.549, "feet": 1.0}


def world_truth(cell: Cell) -> dict:
    """The world's true parameters and offsets by the filter's names (pushlab.estimation.STATE_NAMES):
    the material's friction and mass (its areal density times the outline's area), tau of its support as
    measured, the centre of friction (m, object frame: the area centroid plus the cell's offset) and the
    calibration offset (m, world frame)."""
    from pushlab.world.materials import get_material
    from pushlab.world.scene import areal_density

    m = get_material(cell.material)
    shape = cell.polygon()
    cof = shape.centroid + np.asarray(cell.cof_offset, float)  # the offset is from the area centroid
    return {"mu_s": m.mu_s, "mu_p": m.mu_p, "tau": TAU_BY_SUPPORT[m.support], "mass": areal_density(m) * shape.area,
            "cof_x": float(cof[0]), "cof_y": float(cof[1]),
            "offset_x": cell.calibration_offset[0], "offset_y": cell.calibration_offset[1]}


def true_params(cell: Cell):
    """`world_truth`'s six physical parameters as scalar `PhysicalParams` (the model worlds' truth)."""
    from pushlab.params import PhysicalParams

    t = world_truth(cell)
    return PhysicalParams(t["mu_s"], t["mu_p"], t["tau"], t["mass"], t["cof_x"], t["cof_y"])


def check_cells_buildable(cells) -> None:
    """Refuse (PushlabError, naming the value) a MuJoCo cell whose world cannot be built, before any trial
    runs: a centre-of-friction offset beyond a quarter of the object's sides or one that no support
    friction can place (`pushlab.world.scene.SceneConfig`). ModelWorld cells need no check."""
    seen = set()
    for cell in cells:
        key = (cell.material, cell.shape, tuple(cell.outline), tuple(cell.cof_offset))
        if cell.world != "mujoco" or key in seen:
            continue
        seen.add(key)
        from pushlab.world.scene import SceneConfig  # imported late: MuJoCo is only needed here

        SceneConfig.make(cell.material, cof_offset=tuple(cell.cof_offset), shape=cell.polygon()).support_friction()


def make_world(cell: Cell, start: Pose, seed: int):
    """The world of `cell` with the box at `start` (world frame); `seed` an int for its randomness."""
    if cell.world == "model":
        return _model_world(cell, start, seed)
    from pushlab.world import World  # imported late: MuJoCo is only needed here

    world = World(material=cell.material, seed=seed, start_pose=start, perception=cell.perception,
                  actuation_noise=True, pusher=cell.pusher, cof_offset=tuple(cell.cof_offset),
                  calibration_offset=tuple(cell.calibration_offset), shape=cell.polygon(), obstacles=cell.layout())
    return world, world.shape


def _model_world(cell: Cell, start: Pose, seed: int):
    from pushlab.world.model_world import ModelWorld

    shape = cell.polygon()
    truth = true_params(cell)
    sigma_xy, sigma_theta = MODEL_WORLD_NOISE if cell.perception == "laser" else (0.0, 0.0)
    world = ModelWorld(shape, start, truth, np.random.default_rng(seed), sigma_xy=sigma_xy, sigma_theta=sigma_theta,
                       calibration_offset=tuple(cell.calibration_offset))
    return world, shape
