"""The experiment log of thesis Figure 4-4: one experiment's boxes, pushes, start and goal.

Drawn in the world frame, axes in m: perceived boxes before and after each push
grey with black centre dots, predicted boxes light blue with blue centre dots,
pushes as red arrows (tip start to tip end), the start a blue circle, the goal a
black cross. Takes the `ExperimentRecord.to_dict()` form, so a stored trial can
be drawn without the objects that made it.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; no display needed

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon as PolygonPatch  # noqa: E402

from pushlab.geometry import Polygon, Pose  # noqa: E402

PERCEIVED_COLOUR = "0.55"
PREDICTED_COLOUR = "#8ec9f0"
PUSH_COLOUR = "red"
SAFE_BAND_COLOUR = "#2a9d3a"


def _outline(shape: Polygon, pose) -> np.ndarray:
    """World-frame vertices (N, 2) of `shape` at `pose` ([x, y, theta_rad] or Pose)."""
    p = pose if isinstance(pose, Pose) else Pose.from_array(pose)
    return p.to_world(shape.vertices)


def _draw_box(ax, shape, pose, face, edge, alpha, dot_colour, dot_size, zorder):
    ax.add_patch(PolygonPatch(_outline(shape, pose), closed=True, facecolor=face, edgecolor=edge,
                              alpha=alpha, linewidth=0.8, zorder=zorder))
    ax.plot(pose[0], pose[1], "o", color=dot_colour, markersize=dot_size, zorder=zorder + 0.5)


def plot_experiment_log(record: dict, shape: Polygon, path_or_ax=None, *, title: str | None = None,
                        safe_band: float | None = None, show_true: bool = False):
    """Draw one experiment as Figure 4-4 does; returns the matplotlib Axes.

    record: an `ExperimentRecord.to_dict()` (poses as [x, y, theta_rad], world frame, m).
    shape: the object's outline (object frame, m).
    path_or_ax: a file path (the figure is saved there and closed), an Axes to draw
        into, or None (a new figure is made and its Axes returned).
    safe_band: half-width (m) of the safety cost's band |y| <= safe_band, drawn as
        dashed lines when given (Figure 4-12).
    show_true: also draw the true poses after each push as thin dotted outlines.
    """
    own_figure = not hasattr(path_or_ax, "add_patch")
    if own_figure:
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
    else:
        ax, fig = path_or_ax, path_or_ax.figure
    pushes = record.get("pushes", [])
    perceived = [p["before"] for p in pushes] + [pushes[-1]["perceived"]] if pushes else []
    if pushes and pushes[-1].get("fault"):
        perceived = perceived[:-1]  # a faulted push is not perceived after (4.1.2)
    for pose in perceived:
        _draw_box(ax, shape, pose, PERCEIVED_COLOUR, "0.3", 0.35, "black", 3, 2)
    for p in pushes:
        _draw_box(ax, shape, p["predicted"], PREDICTED_COLOUR, "#3c8dc4", 0.35, "#1f5fbf", 5, 1)
    if show_true:
        for p in pushes:
            xy = _outline(shape, p["true"])
            ax.plot(*np.vstack([xy, xy[:1]]).T, ":", color="0.2", linewidth=0.8, zorder=3)
    for p in pushes:
        start = np.asarray(p["push"]["start"], float)
        d = float(p["push"]["distance"]) * np.array([np.cos(p["push"]["direction"]), np.sin(p["push"]["direction"])])
        ax.annotate("", xy=start + d, xytext=start, zorder=5,
                    arrowprops={"arrowstyle": "-|>", "color": PUSH_COLOUR, "linewidth": 2.2})
    start_pose = pushes[0]["before"] if pushes else record.get("start_true", [0.0, 0.0, 0.0])
    ax.plot(start_pose[0], start_pose[1], "o", markersize=11, markerfacecolor="none", markeredgecolor="blue",
            markeredgewidth=2, zorder=6, label="start")
    goal = record.get("goal", [0.2, 0.0, 0.0])
    ax.plot(goal[0], goal[1], "x", color="black", markersize=11, markeredgewidth=2.5, zorder=6, label="goal")
    if safe_band is not None:
        for y in (-safe_band, safe_band):
            ax.axhline(y, color=SAFE_BAND_COLOUR, linestyle="--", linewidth=1, zorder=0)
    ax.set_aspect("equal")
    ax.autoscale_view()
    xs = [q[0] for q in perceived] + [goal[0]]
    ys = [q[1] for q in perceived] + [goal[1]]
    reach = shape.max_radius() + 0.03
    ax.set_xlim(min(xs) - reach, max(xs) + reach)
    ax.set_ylim(min(ys) - reach, max(ys) + reach)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, linewidth=0.3)
    if title:
        ax.set_title(title, fontsize=9)
    if own_figure and path_or_ax is not None:
        fig.tight_layout()
        fig.savefig(Path(path_or_ax), dpi=110)
        plt.close(fig)
    return ax
