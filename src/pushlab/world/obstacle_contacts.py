"""Every contact of the object or a pusher (the tip, any Panda link) with an obstacle, as events.

An event is one pair (obstacle geom, other body) in contact over physics steps with no gap longer than
REJOIN (s) between them (a corner sliding along a wall chatters, touching and leaving every few steps:
one event, not dozens): its start and end time (s, simulated), the bodies' names, where it began (world
x, y in m, the first contact point) and the peak normal force (N, summed over the pair's contact points
in a step). The monitor runs after every step (`Sim.after_step`) and looks only at the active contacts
that involve an obstacle geom, so it costs little when nothing touches.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import mujoco
import numpy as np

REJOIN = 0.05  # s: a pair touching again within this is the same contact event


@dataclass
class ObstacleContact:
    """One contact event: times in s (simulated), force in N."""

    obstacle: str
    body: str
    start_time: float
    end_time: float
    peak_force: float
    position: tuple[float, float] = (0.0, 0.0)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["position"] = list(self.position)
        return d


class ObstacleContactMonitor:
    """Records contact events between the geoms named `obstacle_names` and anything else."""

    def __init__(self, model: mujoco.MjModel, obstacle_names):
        self.model = model
        self.obstacle_geoms = np.array([model.geom(n).id for n in obstacle_names], int)
        self._is_obstacle = np.zeros(model.ngeom, bool)
        self._is_obstacle[self.obstacle_geoms] = True
        self.events: list[ObstacleContact] = []
        self._open: dict[tuple[int, int], ObstacleContact] = {}
        self._force = np.zeros(6)

    def __call__(self, sim) -> None:
        d = sim.data
        now: dict[tuple[int, int], float] = {}
        where: dict[tuple[int, int], tuple[float, float]] = {}
        if d.ncon and len(self.obstacle_geoms):
            geoms = d.contact.geom[:d.ncon]
            hit = self._is_obstacle[geoms]
            for i in np.flatnonzero(hit[:, 0] ^ hit[:, 1]):
                if d.contact.dist[i] > 0.0:  # within the margin only, not touching
                    continue
                ob, other = (geoms[i, 0], geoms[i, 1]) if hit[i, 0] else (geoms[i, 1], geoms[i, 0])
                mujoco.mj_contactForce(self.model, d, int(i), self._force)
                key = (int(ob), int(self.model.geom_bodyid[other]))
                now[key] = now.get(key, 0.0) + abs(float(self._force[0]))
                where.setdefault(key, (float(d.contact.pos[i, 0]), float(d.contact.pos[i, 1])))
        t = float(d.time)
        for key, force in now.items():
            event = self._open.get(key)
            if event is None:
                event = ObstacleContact(self.model.geom(key[0]).name, self.model.body(key[1]).name, t, t, force,
                                        where[key])
                self._open[key] = event
                self.events.append(event)
            event.end_time, event.peak_force = t, max(event.peak_force, force)
        for key in [k for k in self._open if k not in now and t - self._open[k].end_time > REJOIN]:
            del self._open[key]

    def summary(self) -> list[dict]:
        """The events so far as dicts, in the order they began."""
        return [e.to_dict() for e in self.events]
