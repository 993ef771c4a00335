"""Collision checks of arm configurations in MuJoCo, against the table, the box and itself.

A check poses the arm (joint1..7, rad) and the rest of the world (the box, as copied
from a simulation with `set_world`) in a
private copy of the model whose arm geoms carry a safety margin (m), runs MuJoCo's
collision detection and looks at the contacts closer than that margin. The base link
always touches the table it stands on, and pairs of the arm's own links that are in
contact in its folded reference poses are ignored.
"""

from __future__ import annotations

import copy

import mujoco
import numpy as np

from pushlab.errors import PushlabError
from pushlab.world.arm.model import PREFIX, RETRACT_Q, ArmIndex


class ArmCollision:
    """Is the arm at joint angles q clear of everything, with or without the box?

    model: the compiled world (not changed; a copy is kept). box_geoms: geom ids of the
    box. clearance: the distance (m) below which two geoms count as touching.
    """

    def __init__(self, model: mujoco.MjModel, box_geoms, clearance: float = 0.005):
        if not 0.0 <= clearance <= 0.05:
            raise PushlabError(f"collision clearance must be in [0, 0.05] m, got {clearance}")
        self.index = ArmIndex.of(model)
        self.model = copy.deepcopy(model)
        self.data = mujoco.MjData(self.model)
        self.clearance = clearance
        self.box_geoms = {int(g) for g in box_geoms}
        self.arm_geoms = {int(g) for g in self.index.geoms}
        self.model.geom_margin[self.index.geoms] = clearance
        self.model.geom_gap[self.index.geoms] = 0.0
        base = self.model.body(f"{PREFIX}link0").id
        self.base_geoms = {int(g) for g in self.index.geoms if self.model.geom_bodyid[g] == base}
        self.stylus = int(self.index.stylus)
        self.checks = 0
        self.ignored_self: set[tuple[int, int]] = set()
        # The hand, its closed fingers and the stylus are one rigid piece: no contacts within it.
        rigid = {self.model.body(f"{PREFIX}{n}").id for n in ("hand", "left_finger", "right_finger")}
        piece = [int(g) for g in self.index.geoms if self.model.geom_bodyid[g] in rigid]
        self.ignored_self |= {(min(a, b), max(a, b)) for a in piece for b in piece if a != b}
        for q in (RETRACT_Q, np.array([0.0, 0.0, 0.0, -1.57079, 0.0, 1.57079, -0.7853])):
            self.ignored_self |= {p for p in self._pairs(q) if p[0] in self.arm_geoms and p[1] in self.arm_geoms}

    def set_world(self, qpos) -> None:
        """Take the whole world's state (qpos of the model, e.g. the box's pose) from a simulation."""
        qpos = np.asarray(qpos, float)
        if qpos.shape != (self.model.nq,):
            raise PushlabError(f"world qpos must have {self.model.nq} entries, got shape {qpos.shape}")
        self.data.qpos[:] = qpos

    def _pairs(self, q) -> set[tuple[int, int]]:
        d = self.data
        d.qpos[self.index.qpos] = q
        d.qpos[self.index.finger_qpos] = 0.0
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_collision(self.model, d)
        self.checks += 1
        out = set()
        for i in range(d.ncon):
            c = d.contact[i]
            if c.dist < self.clearance:
                a, b = int(c.geom1), int(c.geom2)
                out.add((min(a, b), max(a, b)))
        return out

    def contacts(self, q, with_box: bool = True, stylus_box_ok: bool = False) -> list[tuple[int, int]]:
        """Geom pairs (a, b) closer than the clearance that count as a collision at q."""
        bad = []
        for a, b in self._pairs(q):
            arm_a, arm_b = a in self.arm_geoms, b in self.arm_geoms
            if not (arm_a or arm_b):
                continue
            if arm_a and arm_b:
                if (a, b) not in self.ignored_self:
                    bad.append((a, b))
                continue
            other = b if arm_a else a
            mine = a if arm_a else b
            if other in self.box_geoms:
                if not with_box or (stylus_box_ok and mine == self.stylus):
                    continue
            elif mine in self.base_geoms:
                continue
            bad.append((a, b))
        return bad

    def is_free(self, q, with_box: bool = True, stylus_box_ok: bool = False) -> bool:
        """True when the arm at q (rad) is within its joint limits and touches nothing it must not."""
        q = np.asarray(q, float)
        if np.any(q < self.index.lower) or np.any(q > self.index.upper):
            return False
        return not self.contacts(q, with_box, stylus_box_ok)

    def path_is_free(self, path, step: float = 0.01, with_box: bool = True, stylus_box_ok: bool = False) -> bool:
        """Check a joint path (N, 7) densely: every `step` rad (max norm) along each segment."""
        path = np.asarray(path, float)
        for q0, q1 in zip(path[:-1], path[1:], strict=True):
            n = max(1, int(np.ceil(np.max(np.abs(q1 - q0)) / step)))
            for s in np.linspace(0.0, 1.0, n + 1)[1:]:
                if not self.is_free(q0 + s * (q1 - q0), with_box, stylus_box_ok):
                    return False
        return self.is_free(path[0], with_box, stylus_box_ok)

    def name(self, geom: int) -> str:
        g = self.model.geom(geom)
        return g.name or f"{self.model.body(self.model.geom_bodyid[geom]).name}#{geom}"
