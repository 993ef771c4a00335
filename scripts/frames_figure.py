"""Draw docs/images/frames.png: the world frame, the scanner, the workspace and goals; an object's frame and one push.

    python scripts/frames_figure.py

Every position drawn comes from the library's constants (the scanner, the workspace, the goals, the
default box and tip), so the drawing follows the code.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Arc, Circle, FancyArrowPatch, Rectangle  # noqa: E402
from matplotlib.patches import Polygon as PolygonPatch  # noqa: E402

from pushlab.control.stop_and_look import GOAL  # noqa: E402
from pushlab.experiments.config import TASKS, WORKSPACE  # noqa: E402
from pushlab.geometry import Polygon, Pose  # noqa: E402
from pushlab.perception.scanner import FAN, SCANNER_POS  # noqa: E402
from pushlab.push import DEFAULT_TIP_RADIUS  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "docs" / "images" / "frames.png"
BOX = Polygon.box(0.10, 0.15)


def outline(ax, pose: Pose, **kw) -> None:
    ax.add_patch(PolygonPatch(pose.to_world(BOX.vertices), closed=True, **kw))


def axes_at(ax, pose: Pose, length: float, label: str, color: str) -> None:
    for angle, name in ((pose.theta, "x"), (pose.theta + math.pi / 2, "y")):
        end = (pose.x + length * math.cos(angle), pose.y + length * math.sin(angle))
        ax.add_patch(FancyArrowPatch((pose.x, pose.y), end, arrowstyle="-|>", mutation_scale=12, color=color, lw=1.6))
        ax.annotate(f"{name}{label}", end, xytext=(3, 3), textcoords="offset points", color=color, fontsize=10)


def world_panel(ax) -> None:
    (x_lo, x_hi), y_max = WORKSPACE
    ax.add_patch(Rectangle((x_lo, -y_max), x_hi - x_lo, 2 * y_max, fill=False, ls="--", color="0.5"))
    ax.annotate("workspace: goals allowed here", (x_lo, y_max), xytext=(0, 4), textcoords="offset points",
                color="0.4", fontsize=9)
    sx, _, sz = SCANNER_POS
    ax.plot([sx], [0.0], marker="s", color="tab:purple", ms=9)
    for side in (-1, 1):
        ax.plot([sx, 0.35], [0.0, side * (0.35 - sx) * math.tan(FAN / 2)], color="tab:purple", lw=0.8, alpha=0.6)
    ax.annotate(f"laser scanner\n({sx}, 0) m, {sz} m up,\nlooking along +x", (sx, 0.0), xytext=(4, -40),
                textcoords="offset points", color="tab:purple", fontsize=9)
    outline(ax, Pose(0.0, 0.0, 0.0), fill=False, color="tab:blue", lw=1.5)
    ax.annotate("start (4.1.1):\nx ±1 cm, y ±2 cm", (0.0, -0.075), xytext=(-30, -28), textcoords="offset points",
                color="tab:blue", fontsize=9)
    outline(ax, GOAL, fill=False, color="tab:green", lw=1.5, ls="--")
    ax.annotate(f"goal ({GOAL.x:.2f}, {GOAL.y:.0f}, {GOAL.theta:.0f})", (GOAL.x - 0.05, -0.075), xytext=(0, -14),
                textcoords="offset points", color="tab:green", fontsize=9)
    turn = Pose(*TASKS["turn"])
    outline(ax, turn, fill=False, color="tab:olive", lw=1.2, ls=":")
    ax.annotate(f"--task turn goal\n({turn.x:.2f}, {turn.y:.2f}, {math.degrees(turn.theta):.0f} deg)",
                (turn.x - 0.17, turn.y + 0.06), color="tab:olive",
                fontsize=9)
    axes_at(ax, Pose(0.0, 0.0, 0.0), 0.08, " world", "k")
    ax.set(xlim=(-0.55, 0.4), ylim=(-0.26, 0.26), aspect="equal", xlabel="x (m)", ylabel="y (m)",
           title="World frame (table top, z = 0; m, rad)")
    ax.grid(alpha=0.3)


def object_panel(ax) -> None:
    pose = Pose(0.02, 0.01, math.radians(25))
    outline(ax, pose, fill=True, facecolor="#dde8f7", edgecolor="tab:blue", lw=1.5)
    axes_at(ax, pose, 0.06, " object", "tab:blue")
    ax.add_patch(FancyArrowPatch((pose.x, pose.y), (pose.x + 0.1, pose.y), arrowstyle="-", color="0.5", ls=":"))
    ax.add_patch(Arc((pose.x, pose.y), 0.07, 0.07, theta2=math.degrees(pose.theta), color="k"))
    ax.annotate("theta", (pose.x + 0.037, pose.y + 0.006), fontsize=10)
    cof = pose.to_world(np.array([[0.004, -0.006]]))[0]
    ax.plot(*cof, marker="x", color="tab:red", ms=8)
    ax.annotate("centre of friction\n(cof_x, cof_y), object frame", cof, xytext=(8, -26), textcoords="offset points",
                color="tab:red", fontsize=9)
    # One push on the object's -x edge, centred, straight in: the tip's surface starts 1 cm clear.
    contact = pose.to_world(np.array([[-0.05, 0.0]]))[0]
    direction = pose.theta
    unit = np.array([math.cos(direction), math.sin(direction)])
    start = contact - (DEFAULT_TIP_RADIUS + 0.01) * unit
    end = start + 0.05 * unit
    ax.add_patch(Circle(start, DEFAULT_TIP_RADIUS, color="tab:orange"))
    ax.add_patch(FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=12, color="tab:orange", lw=1.6))
    ax.annotate("Push(start, direction, distance):\nthe tip centre's line, world frame", start, xytext=(-60, -70),
                textcoords="offset points", color="tab:orange", fontsize=9)
    ax.plot(*contact, marker="o", color="k", ms=3)
    ax.set(xlim=(-0.12, 0.12), ylim=(-0.1, 0.12), aspect="equal", xlabel="x (m, world)", ylabel="y (m, world)",
           title="Object frame: pose (x, y, theta) in the world")
    ax.grid(alpha=0.3)


def main() -> None:
    fig, (a, b) = plt.subplots(1, 2, figsize=(13, 4.6), gridspec_kw={"width_ratios": [1.6, 1]})
    world_panel(a)
    object_panel(b)
    fig.tight_layout()
    OUT.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(OUT, dpi=110)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
