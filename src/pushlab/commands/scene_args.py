"""The options `demo` and `campaign` share for obstacles: `--obstacle` (repeatable), `--scene FILE.json`,
and the obstacle task presets of `--task` (pushlab.experiments.obstacle_tasks)."""

from __future__ import annotations

from pushlab.experiments.config import START_HALF_RANGE
from pushlab.experiments.obstacle_tasks import OBSTACLE_TASKS
from pushlab.obstacles import Layout, parse_obstacle


def add_scene_arguments(p) -> None:
    p.add_argument("--obstacle", action="append", default=None, metavar="box:CX,CY,W,L[,DEG]|cylinder:CX,CY,R",
                   help="a fixed obstacle on the table (m, degrees); repeatable")
    p.add_argument("--scene", default=None, metavar="FILE.json",
                   help="obstacles from a scene file (schema: docs/obstacles.md, pushlab.obstacles)")


def resolve_scene(args) -> tuple[Layout, tuple | None, tuple[float, float]]:
    """The layout (the --task preset's, the --scene file's and every --obstacle), the preset's goal (None
    without an obstacle preset) and the start's half ranges (m)."""
    obstacles, goal, start_range = [], None, START_HALF_RANGE
    task = OBSTACLE_TASKS.get(getattr(args, "task", None) or "")
    if task is not None:
        obstacles += task.layout.obstacles
        goal, start_range = task.goal, task.start_half_range
    if args.scene:
        obstacles += Layout.read(args.scene).obstacles
    obstacles += [parse_obstacle(t) for t in args.obstacle or []]
    return Layout(obstacles), goal, start_range
