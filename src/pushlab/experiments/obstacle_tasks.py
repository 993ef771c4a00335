"""The obstacle task presets (`--task around|gap|wall|corner`) for the thesis's box (0.10 x 0.15 m).

Each is a layout of obstacles (`pushlab.obstacles.Layout`), a goal (m, m, rad; world frame) and the half
ranges of the start's uniform draw around the origin (m; 4.1.1's +-1 cm, +-2 cm unless said):

- around: a cylinder of radius 2.5 cm at (0.125, 0) on the straight way to the goal (0.25, 0, 0).
- gap: a wall across the way at x = 0.14 m with a gap of 0.14 m at y = 0 (4 cm wider than the box's
  0.10 m, narrower than its 0.15 m), the goal (0.25, 0, 90 deg) beyond it: the box turns to pass.
- wall: a wall along the box's side, 1.5 cm from it (its face at y = -0.09 m); the start's y is not
  drawn (x +-1 cm), the goal (0.20, 0, 0) along the wall.
- corner: two walls meeting at a corner, the goal (0.20, 0.05, 0) 3 cm from both (faces at x = 0.28 m
  and y = 0.155 m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pushlab.obstacles import Layout, Obstacle, wall


@dataclass(frozen=True)
class ObstacleTask:
    """A preset: the obstacles, the goal (x, y m, theta rad) and the start's half ranges (m)."""

    layout: Layout
    goal: tuple[float, float, float]
    start_half_range: tuple[float, float] = (0.01, 0.02)


OBSTACLE_TASKS = {
    "around": ObstacleTask(Layout([Obstacle("cylinder", (0.125, 0.0), (0.025,))]), (0.25, 0.0, 0.0)),
    "gap": ObstacleTask(Layout([wall((0.14, -0.30), (0.14, -0.07)), wall((0.14, 0.07), (0.14, 0.30))]),
                        (0.25, 0.0, math.radians(90.0))),
    "wall": ObstacleTask(Layout([wall((-0.20, -0.10), (0.45, -0.10))]), (0.20, 0.0, 0.0), (0.01, 0.0)),
    "corner": ObstacleTask(Layout([wall((0.29, -0.20), (0.29, 0.175)), wall((-0.10, 0.165), (0.30, 0.165))]),
                           (0.20, 0.05, 0.0)),
}
