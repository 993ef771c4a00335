"""The figure of one continuous run (`pushlab track`'s track.png): the reference against the true path with the
object's outline every second (and the goal's, where it was shoved, where it left the table); position and
heading error over time; the mode timeline; the solve times."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pushlab.control.continuous import TrackRecord  # noqa: E402
from pushlab.geometry import Polygon, Pose, angle_difference  # noqa: E402

MODE_ROWS = {"stick": 0, "slide_left": 1, "slide_right": 2, "open-loop": 0, None: 3, "transfer": 5}
MODE_COLOURS = {"stick": "tab:green", "slide_left": "tab:blue", "slide_right": "tab:orange", "open-loop": "tab:gray",
                None: "tab:red", "transfer": "tab:purple"}


def plot_track(record: TrackRecord, shape: Polygon, path, title: str, others: dict[str, TrackRecord] | None = None,
               goal: Pose | None = None):
    """Draw the run to `path` (PNG); `others` adds more runs' true paths (label -> record) to the first panel, and
    `goal` (world) the outline at a goal path's goal."""
    a = record.arrays()
    t = a["time"]
    fig = plt.figure(figsize=(12, 7.5))
    grid = fig.add_gridspec(3, 2, width_ratios=(1.15, 1))
    top = fig.add_subplot(grid[:, 0])
    top.plot(a["reference"][:, 0], a["reference"][:, 1], "k--", lw=1, label="reference")
    top.plot(a["true"][:, 0], a["true"][:, 1], color="tab:blue", lw=1.5, label="true (this run)")
    for label, other in (others or {}).items():
        o = other.arrays()
        top.plot(o["true"][:, 0], o["true"][:, 1], lw=1, alpha=0.8, label=f"true ({label})")
    every = max(1, int(round(1.0 / (t[1] - t[0])))) if len(t) > 1 else 1
    for k in sorted({*range(0, len(t), every), len(t) - 1}):  # every second, and where the run ended
        ref = Pose(*a["reference"][k]).to_world(shape.vertices)
        true = Pose(*a["true"][k]).to_world(shape.vertices)
        top.fill(*np.vstack([ref, ref[:1]]).T, fill=False, ec="0.6", lw=0.6, ls=":")
        top.fill(*np.vstack([true, true[:1]]).T, fill=False, ec="tab:blue", lw=0.7)
        top.plot(*a["tip"][k], "r.", ms=4)
    if record.shove_time is not None:
        k = int(np.searchsorted(t, record.shove_time))
        top.plot(*a["true"][min(k, len(t) - 1), :2], "m*", ms=12, label="shove")
    if goal is not None:
        outline = goal.to_world(shape.vertices)
        top.fill(*np.vstack([outline, outline[:1]]).T, fill=False, ec="tab:green", lw=1.5, ls="--", label="goal")
    if record.left_table is not None:
        top.plot(*a["true"][-1, :2], "rX", ms=12, label=f"off the table ({record.left_table:.1f} s)")
    top.set_aspect("equal")
    top.set_xlabel("x (m)"), top.set_ylabel("y (m)")
    top.set_title("path (outline every second and at the end; red dots: tip)")
    top.legend(loc="best", fontsize=8)

    err = fig.add_subplot(grid[0, 1])
    pos = 1000 * np.hypot(*(a["true"][:, :2] - a["reference"][:, :2]).T)
    head = np.degrees(angle_difference(a["true"][:, 2] - a["reference"][:, 2], shape.symmetry_order))
    err.plot(t, pos, color="tab:blue", label="position (mm)")
    err.set_ylabel("position error (mm)")
    twin = err.twinx()
    twin.plot(t, head, color="tab:orange", lw=0.8, label="heading (deg)")
    twin.set_ylabel("heading error (deg)")
    err.set_title("error of the true pose against the reference")
    err.legend(loc="upper left", fontsize=8), twin.legend(loc="upper right", fontsize=8)

    modes = fig.add_subplot(grid[1, 1], sharex=err)
    for mode, row in MODE_ROWS.items():
        sel = np.array([m == mode for m in record.mode])
        if sel.any():
            modes.plot(t[sel], np.full(sel.sum(), row), "|", color=MODE_COLOURS[mode], ms=8)
    lost = ~np.asarray(record.contact, bool)
    if lost.any():
        modes.plot(t[lost], np.full(lost.sum(), 4), "|", color="k", ms=8)
    modes.set_yticks(range(6), ["stick", "slide left", "slide right", "none solved", "no contact", "to another edge"])
    modes.set_ylim(-0.5, 5.5)
    modes.set_title("mode applied")

    solve = fig.add_subplot(grid[2, 1], sharex=err)
    solve.plot(t, 1000 * a["solve_s"], ".", ms=2, color="tab:purple")
    solve.set_xlabel("simulated time (s)"), solve.set_ylabel("ms")
    solve.set_title("controller step (three QPs), wall clock")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
