"""The experiment log of thesis Figure 4-4 (one experiment's boxes, pushes, start and goal) and the demo figure.

Drawn in the world frame, axes in m, outlines only so that overlapping boxes stay readable:
perceived boxes before and after each push in grey (centre dots black), predicted boxes dashed
blue, true poses (optional) dotted green, pushes as numbered red arrows (tip start to tip end),
the start a blue circle, the goal's outline dashed black with a cross; a legend names each.
Takes the `ExperimentRecord.to_dict()` form, so a stored trial can be drawn without the objects
that made it. The demo figure adds top views of the MuJoCo table and one panel per push; with the
belief filter each panel also draws the posterior after the push (mean outline dash-dotted purple,
its 2-sd position ellipse shaded).
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; no display needed

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Ellipse  # noqa: E402
from matplotlib.patches import Polygon as PolygonPatch  # noqa: E402

from pushlab.geometry import Polygon, Pose  # noqa: E402

PERCEIVED_COLOUR = "0.35"
PREDICTED_COLOUR = "#1f6fd1"
TRUE_COLOUR = "#1a9641"
PUSH_COLOUR = "#d7191c"
GOAL_COLOUR = "black"
SAFE_BAND_COLOUR = "#2a9d3a"
BELIEF_COLOUR = "#8e44ad"


def _outline(shape: Polygon, pose) -> np.ndarray:
    """World-frame vertices (N, 2) of `shape` at `pose` ([x, y, theta_rad] or Pose)."""
    p = pose if isinstance(pose, Pose) else Pose.from_array(pose)
    return p.to_world(shape.vertices)


def _draw_outline(ax, shape, pose, colour, style, width, zorder, dot: str | None = None):
    ax.add_patch(PolygonPatch(_outline(shape, pose), closed=True, fill=False, edgecolor=colour, linestyle=style,
                              linewidth=width, zorder=zorder))
    if dot:
        ax.plot(pose[0], pose[1], "o", color=dot, markersize=3, zorder=zorder + 0.5)


def _legend_handles(show_true: bool, safe_band: bool, show_predicted: bool = True) -> list:
    handles = [
        Line2D([], [], color=PERCEIVED_COLOUR, linewidth=1.2, marker="o", markersize=3, markerfacecolor="black",
               markeredgecolor="black", label="perceived (before/after each push)")]
    if show_predicted:
        handles.append(Line2D([], [], color=PREDICTED_COLOUR, linestyle="--", linewidth=1.2, label="predicted"))
    if show_true:
        handles.append(Line2D([], [], color=TRUE_COLOUR, linestyle=":", linewidth=1.6, label="true (simulator)"))
    handles += [
        Line2D([], [], color=GOAL_COLOUR, linestyle="--", linewidth=1.0, marker="x", markersize=8,
               markeredgewidth=2, label="goal"),
        Line2D([], [], color="blue", linestyle="none", marker="o", markersize=9, markerfacecolor="none",
               markeredgewidth=2, label="start"),
        Line2D([], [], color=PUSH_COLOUR, linewidth=2, marker=">", markersize=6, label="push n (tip path)"),
    ]
    if safe_band:
        handles.append(Line2D([], [], color=SAFE_BAND_COLOUR, linestyle="--", linewidth=1, label="safety band"))
    return handles


def _draw_push(ax, push: dict, number: int) -> None:
    start = np.asarray(push["start"], float)
    unit = np.array([np.cos(push["direction"]), np.sin(push["direction"])])
    ax.annotate("", xy=start + float(push["distance"]) * unit, xytext=start, zorder=5,
                arrowprops={"arrowstyle": "-|>", "color": PUSH_COLOUR, "linewidth": 2.0})
    ax.annotate(str(number), start - 0.007 * unit, ha="center", va="center", fontsize=7, color=PUSH_COLOUR,
                fontweight="bold", zorder=6)


def _plot_push_panel(ax, shape: Polygon, push: dict, number: int) -> None:
    """One push: the perceived pose before (grey), predicted (dashed blue), perceived after (black) and
    true after (dotted green), and the tip's path."""
    poses = [push["before"], push["predicted"], push["true"]]
    _draw_outline(ax, shape, push["before"], "0.6", "-", 1.0, 2)
    _draw_outline(ax, shape, push["predicted"], PREDICTED_COLOUR, "--", 1.1, 3)
    if not push.get("fault"):
        _draw_outline(ax, shape, push["perceived"], "black", "-", 1.1, 3)
        poses.append(push["perceived"])
    _draw_outline(ax, shape, push["true"], TRUE_COLOUR, ":", 1.5, 4)
    belief = push.get("belief")
    if belief:
        _draw_outline(ax, shape, belief["pose"], BELIEF_COLOUR, "-.", 1.2, 4)
        sx, sy, _ = belief["pose_sd"]
        ax.add_patch(Ellipse(belief["pose"][:2], 4.0 * sx, 4.0 * sy, facecolor=BELIEF_COLOUR, alpha=0.25,
                             edgecolor=BELIEF_COLOUR, zorder=4))
        poses.append(belief["pose"])
    _draw_push(ax, push["push"], number)
    xy = np.vstack([_outline(shape, q) for q in poses] + [np.asarray(push["push"]["start"], float)[None]])
    pad = 0.01
    ax.set_xlim(xy[:, 0].min() - pad, xy[:, 0].max() + pad)
    ax.set_ylim(xy[:, 1].min() - pad, xy[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=6)
    states = " > ".join(s.replace("TRANSLATION", "T").replace("ROTATION", "R").replace("_AND_", "+")
                        for s in push.get("states", []) if s != "NO_CONTACT")
    fault = f", {push['fault']}" if push.get("fault") else ""
    spread = ""
    if belief:
        sx, sy, st = belief["pose_sd"]
        spread = f"\nbelief sd {1000 * sx:.0f}, {1000 * sy:.0f} mm, {np.degrees(st):.1f} deg"
    ax.set_title(f"push {number}: {states or 'no contact'}{fault}{spread}", fontsize=7)


def plot_experiment_log(record: dict, shape: Polygon, path_or_ax=None, *, title: str | None = None,
                        safe_band: float | None = None, show_true: bool = False, legend: bool = True,
                        show_predicted: bool = True):
    """Draw one experiment as Figure 4-4 does; returns the matplotlib Axes.

    record: an `ExperimentRecord.to_dict()` (poses as [x, y, theta_rad], world frame, m).
    shape: the object's outline (object frame, m).
    path_or_ax: a file path (the figure is saved there and closed), an Axes to draw
        into, or None (a new figure is made and its Axes returned).
    safe_band: half-width (m) of the safety cost's band |y| <= safe_band, drawn as
        dashed lines when given (Figure 4-12).
    show_true: also draw the true poses after each push as dotted outlines.
    legend: a legend under the plot naming every mark.
    show_predicted: draw the predicted poses (the demo leaves them to its per-push panels).
    """
    own_figure = not hasattr(path_or_ax, "add_patch")
    if own_figure:
        fig, ax = plt.subplots(figsize=(6.4, 5.4))
    else:
        ax, fig = path_or_ax, path_or_ax.figure
    pushes = record.get("pushes", [])
    perceived = [p["before"] for p in pushes] + [pushes[-1]["perceived"]] if pushes else []
    if pushes and pushes[-1].get("fault"):
        perceived = perceived[:-1]  # a faulted push is not perceived after (4.1.2)
    for pose in perceived:
        _draw_outline(ax, shape, pose, PERCEIVED_COLOUR, "-", 1.0, 2, dot="black")
    for p in pushes if show_predicted else ():
        _draw_outline(ax, shape, p["predicted"], PREDICTED_COLOUR, "--", 1.0, 3)
    if show_true:
        for p in pushes:
            _draw_outline(ax, shape, p["true"], TRUE_COLOUR, ":", 1.4, 4)
    goal = record.get("goal", [0.2, 0.0, 0.0])
    _draw_outline(ax, shape, goal, GOAL_COLOUR, "--", 0.9, 1)
    for i, p in enumerate(pushes, start=1):
        _draw_push(ax, p["push"], i)
    start_pose = pushes[0]["before"] if pushes else record.get("start_true", [0.0, 0.0, 0.0])
    ax.plot(start_pose[0], start_pose[1], "o", markersize=11, markerfacecolor="none", markeredgecolor="blue",
            markeredgewidth=2, zorder=6)
    ax.plot(goal[0], goal[1], "x", color=GOAL_COLOUR, markersize=11, markeredgewidth=2.5, zorder=6)
    if safe_band is not None:
        for y in (-safe_band, safe_band):
            ax.axhline(y, color=SAFE_BAND_COLOUR, linestyle="--", linewidth=1, zorder=0)
    ax.set_aspect("equal")
    xs = [q[0] for q in perceived] + [goal[0]] + [float(p["push"]["start"][0]) for p in pushes]
    ys = [q[1] for q in perceived] + [goal[1]] + [float(p["push"]["start"][1]) for p in pushes]
    reach = shape.max_radius() + 0.02
    ax.set_xlim(min(xs) - reach, max(xs) + reach)
    ax.set_ylim(min(ys) - reach, max(ys) + reach)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, linewidth=0.3)
    if title:
        ax.set_title(title, fontsize=9)
    if legend:
        ax.legend(handles=_legend_handles(show_true, safe_band is not None, show_predicted), loc="upper center",
                  bbox_to_anchor=(0.5, -0.13), ncol=3, fontsize=7, frameon=False)
    if own_figure and path_or_ax is not None:
        fig.tight_layout()
        fig.savefig(Path(path_or_ax), dpi=110, bbox_inches="tight")
        plt.close(fig)
    return ax


PANEL_COLUMNS = 5


def plot_demo(record: dict, shape: Polygon, path, *, title: str, views: tuple | None = None,
              note: str | None = None) -> None:
    """The demo's figure: the experiment log (perceived poses and pushes only) beside top views of the MuJoCo
    table at the start and the end (`views`: two H x W x 3 images; without them `note` says why), and
    below, one panel per push with its perceived, predicted and true poses."""
    pushes = record.get("pushes", [])
    rows = -(-len(pushes) // PANEL_COLUMNS)
    height = 6.4 + 2.3 * rows  # inches; the top 1.1 hold the title and the legend
    fig = plt.figure(figsize=(12.0, height))
    grid = fig.add_gridspec(2 + rows, PANEL_COLUMNS, height_ratios=(1.3, 1.3) + (1.0,) * rows, hspace=0.45,
                            top=1.0 - 1.1 / height)
    plot_experiment_log(record, shape, fig.add_subplot(grid[:2, :3]), show_predicted=False, legend=False)
    for row, label in enumerate(("MuJoCo top view: start", "MuJoCo top view: end")):
        ax = fig.add_subplot(grid[row, 3:])
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(label, fontsize=9)
        if views is not None:
            ax.imshow(views[row])
        else:
            ax.text(0.5, 0.5, textwrap.fill(note or "no rendered view", 48), ha="center", va="center", fontsize=8,
                    transform=ax.transAxes)
    for i, push in enumerate(pushes):
        _plot_push_panel(fig.add_subplot(grid[2 + i // PANEL_COLUMNS, i % PANEL_COLUMNS]), shape, push, i + 1)
    handles = _legend_handles(show_true=False, safe_band=False, show_predicted=False)
    if pushes:
        handles += [Line2D([], [], color="0.6", linewidth=1.0, label="panels: perceived before"),
                    Line2D([], [], color=PREDICTED_COLOUR, linestyle="--", linewidth=1.1, label="predicted"),
                    Line2D([], [], color="black", linewidth=1.1, label="perceived after"),
                    Line2D([], [], color=TRUE_COLOUR, linestyle=":", linewidth=1.5, label="true after")]
        if any(p.get("belief") for p in pushes):
            handles.append(Line2D([], [], color=BELIEF_COLOUR, linestyle="-.", linewidth=1.2,
                                  label="belief after (mean; shaded: 2 sd of x, y)"))
    fig.legend(handles=handles, loc="upper center", ncol=4, fontsize=8, frameon=False,
               bbox_to_anchor=(0.5, 1.0 - 0.35 / height))
    fig.suptitle(title, fontsize=11, y=1.0 - 0.1 / height)
    fig.savefig(Path(path), dpi=110, bbox_inches="tight")
    plt.close(fig)


def draw_model_world(shape: Polygon, true: Pose, perceived: Pose, goal: Pose, push,
                     size: tuple[int, int]) -> np.ndarray:
    """A top view of a ModelWorld as an (H, W, 3) uint8 image of `size` (H, W pixels): the true pose
    (filled), the perceived one, the goal and the last push (a `Push`, or None), in the log's colours."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    dpi = 80
    fig = Figure(figsize=(size[1] / dpi, size[0] / dpi), dpi=dpi)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.add_patch(PolygonPatch(_outline(shape, true), closed=True, facecolor="#cfe3f7", edgecolor=TRUE_COLOUR))
    _draw_outline(ax, shape, perceived.as_array(), PERCEIVED_COLOUR, "-", 1.2, 3, dot="black")
    _draw_outline(ax, shape, goal.as_array(), GOAL_COLOUR, "--", 1.0, 2)
    if push is not None:
        _draw_push(ax, push.to_dict(), 1)
    ax.set_xlim(-0.25, 0.45)
    ax.set_ylim(-0.2625, 0.2625)
    ax.set_aspect("equal")
    ax.set_axis_off()
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()
