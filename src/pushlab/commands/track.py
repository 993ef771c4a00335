"""`pushlab track`: push without stopping along a path, or to a pose, with the MPC (or open loop), and write
DIR/track.json (the time series and the summary) and DIR/track.png."""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict
from pathlib import Path

from pushlab.errors import PushlabError

HELP = ("Push continuously along line:L, circle:R, eight:R or to goal:X,Y,DEG with the MPC (or open loop) in the "
        "MuJoCo world; writes track.json and track.png.")


def add_arguments(p) -> None:
    from pushlab.commands.shape_args import add_shape_arguments
    from pushlab.experiments.tracking import CONTROLLERS, PERCEPTIONS, PUSHERS
    from pushlab.world.materials import MATERIALS

    p.add_argument("--path", required=True, help="line:L, circle:R, eight:R (m) or goal:X,Y,DEG (m, m, degrees)")
    p.add_argument("--speed", type=float, default=0.05, help="m/s along the path")
    add_shape_arguments(p, default="box:0.10x0.15")
    p.add_argument("--material", default="paper", choices=tuple(MATERIALS), help="the box's bottom")
    p.add_argument("--perception", default="mocap", choices=PERCEPTIONS,
                   help="camera: rendered overhead camera and tag; mocap: its measured noise without rendering")
    p.add_argument("--controller", default="mpc", choices=CONTROLLERS)
    p.add_argument("--pusher", default="tip", choices=PUSHERS,
                   help="tip: the kinematic tip; panda: the Franka Panda following the same stream (mink IK)")
    p.add_argument("--no-estimate", action="store_true", help="keep the prior's torque ratio (no online estimate)")
    p.add_argument("--no-switch", action="store_true",
                   help="a goal path keeps its first edge (no switch to another edge when that is much quicker)")
    p.add_argument("--shove", default=None, metavar="T,DX,DY,DEG",
                   help="the world shoves the object at T s by DX, DY m and DEG degrees")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", required=True, help="output folder for track.json and track.png")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")


def _shove(text: str | None):
    if text is None:
        return None
    try:
        t, dx, dy, deg = (float(v) for v in text.split(","))
    except ValueError:
        raise PushlabError(f"--shove {text!r}: expected T,DX,DY,DEG (s, m, m, degrees)") from None
    if not (all(math.isfinite(v) for v in (t, dx, dy, deg)) and t >= 0 and abs(dx) <= 0.1 and abs(dy) <= 0.1
            and abs(deg) <= 90):
        raise PushlabError(f"--shove {text!r}: T >= 0 s, |DX|, |DY| <= 0.1 m, |DEG| <= 90")
    return (t, dx, dy, math.radians(deg))


def run(args) -> int:
    from pushlab.experiments.tracking import TrackConfig
    from pushlab.outputs import check_output_folder
    from pushlab.shapes import parse_shape

    if args.shapes_file:
        os.environ["PUSHLAB_SHAPES"] = args.shapes_file
    config = TrackConfig(path=args.path, speed=args.speed, shape=args.shape, material=args.material,
                         perception=args.perception, controller=args.controller, seed=args.seed,
                         estimate=not args.no_estimate, shove=_shove(args.shove), switch=not args.no_switch,
                         pusher=args.pusher)
    config.check()
    shape = parse_shape(config.shape)
    if config.perception == "camera":
        from pushlab.world.world import video_available

        ok, reason = video_available()
        if not ok:
            raise PushlabError(f"--perception camera renders frames: {reason}")
    out = check_output_folder(args.out)

    from pushlab.experiments.track_figure import plot_track
    from pushlab.experiments.tracking import run as run_track

    record, summary, reference = run_track(config)
    data = {"summary": summary, "units": "SI: m, rad, s; poses [x, y, theta_rad] in the world frame",
            "series": asdict(record), "version": _version()}
    out.mkdir(parents=True, exist_ok=True)
    tmp = out / "track.json.tmp"
    tmp.write_text(json.dumps(data))
    tmp.replace(out / "track.json")
    title = f"{config.path} at {config.speed} m/s, {config.shape}, {config.material}, {config.perception}, " \
        f"{config.controller}" + (", panda" if config.pusher == "panda" else "")
    if summary["pos_err_mean_mm"] is not None:  # None: a run shorter than the first second errors skip
        title += f": mean {summary['pos_err_mean_mm']:.1f} mm, max {summary['pos_err_max_mm']:.1f} mm"
    plot_track(record, shape, out / "track.png.tmp.png", title, goal=reference.goal)
    Path(out / "track.png.tmp.png").replace(out / "track.png")
    if args.json:
        print(json.dumps(summary))
    else:
        for key in ("pos_err_mean_mm", "pos_err_max_mm", "heading_err_mean_deg", "contact_lost_max_s",
                    "solve_ms_median", "reached", "final_true_distance", "time_to_goal_s", "shove_recovery_s",
                    "arm_lag_median_mm", "arm_lag_max_mm", "arm_faults"):
            if key in summary:
                print(f"{key:22} {summary[key]}")
        if summary["left_table_s"] is not None:
            print(f"the object left the table at {summary['left_table_s']:.2f} s: the run stopped there")
        print(f"wrote {out / 'track.json'} and {out / 'track.png'}")
    return 0


def _version() -> str:
    from importlib.metadata import version

    return version("pushlab")
