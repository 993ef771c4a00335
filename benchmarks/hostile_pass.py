"""A hostile pass over the command line and the Python API: several hundred bad inputs, each classified.

Command-line cases run `pushlab.cli.main` in this process, each in an empty folder of its own, and count
as "clean" only with exit code 2, exactly one line on stderr, nothing on stdout and nothing written.
API cases count as "clean" when they raise PushlabError, ValueError or TypeError (or gymnasium's error)
with a message naming the argument. Every other outcome is named: "accepted" (exit 0 / no error),
"traceback" (an exception escaped the command), "wrong-error" (an API call raised another type, or a
message without the argument's name), "multi-line", "wrote" (files left), "exit N", "hang" (past --limit s).

    nice -n 10 python benchmarks/hostile_pass.py --data ../shared/data/mit-push [--json out.json]

Prints the totals by outcome, then every case that is not clean (and each case's outcome on stderr as it goes).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import os
import shutil
import signal
import sqlite3
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

import numpy as np

BOX = "box:0.10x0.15"
NUMBER_BAD = ["-1", "nan", "inf", "-inf", "1e309", "abc", "0x10", "1,2", " 3"]
COUNT_BAD = ["0", "-1", "1.5", "nan", "abc", "1e3", "1000000000", "10000000000000000000000"]
PAIR_BAD = ["1", "1,2,3", "nan,0", "0,inf", "a,b", "1e9,0", ",", "0;0"]
GOAL_BAD = ["1,2", "nan,0,0", "0.2,0,inf", "50,0,0", "0.2,5,0", "a,b,c", "0.2,0,0,0", "-3,0,0", "0.2,0,1e400"]
SHAPE_BAD = ["box:0x0.1", "box:-0.1x0.1", "box:0.001x0.001", "box:nanx0.1", "box:1e9x0.1", "box:0.1", "box:0.1x0.1x0.1",
             "box:", "polygon:0,0,0.1,0", "polygon:0,0,0.1,0.1,0.1,0,0,0.1", "polygon:", "polygon:a,b,c,d,e,f",
             "polygon:0,0,0.1,0,0,0.1,0.05", "polygon:0,0,0,0,0,0", "nosuchshape", "circle:0.1",
             "polygon:" + ",".join(f"{0.1 * math.cos(t):.5f},{0.1 * math.sin(t):.5f}"
                                   for t in np.linspace(0, 2 * math.pi, 5000, endpoint=False))]
OUT_FILE_BAD = ["/", "/dev/full", "/proc/pushlab.json", "nodir/f.json", "x" * 300 + ".json", ".", "/sys/x.json"]


def cli_cases(data: Path, store: Path, damaged: dict[str, Path]) -> list[tuple[str, list[str]]]:
    """(label, argv) of every command-line case: one bad value at a time in an otherwise valid command."""
    cases: list[tuple[str, list[str]]] = []

    def vary(label, base, option, values):
        for v in values:
            argv = list(base)
            if option in argv:
                argv[argv.index(option) + 1] = v
            else:
                argv += [option, v]
            cases.append((f"{label} {option} {v[:40]!r}", argv))

    predict = ["predict", "--model", "thesis", "--shape", BOX, "--pose", "0,0,0", "--from", "-0.10,0", "--to",
               "-0.01,0"]
    vary("predict", predict, "--model", ["", "nosuch", "mujoco", "THESIS"])
    vary("predict", predict, "--shape", SHAPE_BAD)
    vary("predict", predict, "--pose", ["0,0", "nan,0,0", "0,0,inf", "1e9,0,0", "a,b,c", "0,0,0,0"])
    vary("predict", predict, "--from", PAIR_BAD)
    vary("predict", predict, "--to", PAIR_BAD + ["10,0"])
    vary("predict", predict, "--params", ["tau=2", "mass=0", "mu_s=-1", "mu_p=nan", "cof_x=1", "nosuch=1", "tau",
                                         "tau=1,tau=0", "mu_s=1e400", "mass=1j", "missing.json"])
    vary("predict", predict, "--tip-radius", ["-0.001", "nan", "inf", "abc", "10"])
    vary("predict", predict, "--shapes-file", ["/nonexistent.json", "/", "/dev/null"])

    campaign = ["campaign", "--out", "c.sqlite", "--trials", "1", "--materials", "paper", "--methods", "baseline",
                "--world", "model", "--samples", "5", "--max-pushes", "6", "--no-progress"]
    vary("campaign", campaign, "--out", ["", "/", "/dev/full", "nodir/c.sqlite", "x" * 300, "/proc/c.sqlite",
                                         str(store)])
    vary("campaign", campaign, "--trials", COUNT_BAD)
    vary("campaign", campaign, "--workers", COUNT_BAD)
    vary("campaign", campaign, "--threads", COUNT_BAD)
    vary("campaign", campaign, "--seed", ["-1", "nan", "abc", "1.5", "1e400"])
    vary("campaign", campaign, "--samples", COUNT_BAD)
    vary("campaign", campaign, "--max-pushes", COUNT_BAD)
    vary("campaign", campaign, "--materials", ["wood", "paper,,rubber", ",", "paper,paper2"])
    vary("campaign", campaign, "--methods", ["nosuch", "baseline,", "sampling,nosuch"])
    vary("campaign", campaign, "--costs", ["nosuch", "distance,,safety"])
    vary("campaign", campaign, "--pusher", ["nosuch", "TIP"])
    vary("campaign", campaign, "--cof-offset", PAIR_BAD)
    vary("campaign", campaign, "--calibration-offset", PAIR_BAD)
    vary("campaign", campaign, "--goal", GOAL_BAD)
    vary("campaign", campaign, "--shape", SHAPE_BAD)
    vary("campaign", campaign, "--push-distances", ["0", "-0.04", "nan", "2", "0.04,,0.02", "abc", ""])
    vary("campaign", campaign, "--params", ["/nonexistent.json", "/", str(store)])
    vary("campaign", campaign, "--dask", ["tcp://127.0.0.1:1", "nosuch://x", "tcp://", "tcp://256.1.1.1:8786"])
    vary("campaign", campaign, "--estimator", ["nosuch"])
    vary("campaign", campaign, "--model", ["nosuch"])
    vary("campaign", campaign, "--lookahead", ["three"])
    vary("campaign", campaign, "--task", ["nosuch"])
    cases.append(("campaign --task and --goal", [*campaign, "--task", "turn", "--goal", "0.2,0,0"]))

    demo = ["demo", "--out", "d"]
    vary("demo", demo, "--out", ["", "/dev/full", "x" * 300, "/proc/d", "/sys/d", "/dev/null/d"])
    vary("demo", demo, "--seed", ["-1", "abc", "1.5", "nan"])
    vary("demo", demo, "--threads", ["0", "-1", "abc", "1000000"])
    vary("demo", demo, "--material", ["wood", "", "paper,rubber"])
    vary("demo", demo, "--shape", SHAPE_BAD[:8])
    vary("demo", demo, "--goal", GOAL_BAD)
    vary("demo", demo, "--calibration-offset", PAIR_BAD[:5])
    vary("demo", demo, "--params", ["/nonexistent.json", str(store)])
    vary("demo", demo, "--pusher", ["nosuch"])
    cases.append(("demo --arm-safe without panda", [*demo, "--arm-safe"]))

    report = ["report", "--out", "rep", str(store)]
    for name, path in damaged.items():
        cases.append((f"report of {name}", ["report", "--out", "rep", str(path)]))
    vary("report", report, "--out", ["", "/dev/full", "x" * 300, "/proc/rep", "/sys/rep", str(store)])

    fit = ["fit", "--data", str(data), "--shape", "rect1", "--out", "f.json"]
    vary("fit", fit, "--data", ["/nonexistent", "/", "/dev/null"])
    vary("fit", fit, "--shape", ["nosuch", "", BOX])
    vary("fit", fit, "--model", ["nosuch", "mujoco"])
    vary("fit", fit, "--pushes", COUNT_BAD)
    vary("fit", fit, "--vel", ["-10", "0", "abc", "7", "1e400"])
    vary("fit", fit, "--seed", ["-1", "abc"])
    vary("fit", fit, "--surface", ["nosuch", ""])
    vary("fit", fit, "--out", OUT_FILE_BAD + ["f.txt"])

    evaluate = ["evaluate", "--data", str(data), "--model", "thesis"]
    vary("evaluate", evaluate, "--data", ["/nonexistent", "/", "/dev/null"])
    vary("evaluate", evaluate, "--model", ["nosuch", "thesis,,limit-surface", ""])
    vary("evaluate", [*evaluate[:-1], "mujoco"], "--mujoco-sample", COUNT_BAD)
    vary("evaluate", evaluate, "--seed", ["-1", "abc"])
    vary("evaluate", [*evaluate, "--fit"], "--figure", ["/dev/full", "nodir/f.png", "x" * 300 + ".png", "/", "f.txt"])
    cases.append(("evaluate --figure without --fit", [*evaluate, "--figure", "f.png"]))

    bench = ["bench", "--repeats", "1", "--mujoco-pushes", "1"]
    vary("bench", bench, "--repeats", COUNT_BAD)
    vary("bench", bench, "--mujoco-pushes", COUNT_BAD)
    vary("bench", bench, "--threads", ["0", "-1", "abc", "1000000"])
    cases.append(("no command", []))
    cases.append(("unknown command", ["nosuch"]))
    cases.append(("unknown option", ["predict", "--nosuch"]))
    return cases


def api_cases() -> list[tuple[str, str, object]]:
    """(label, the name the message must say, a call) of every Python API case."""
    import gymnasium

    import pushlab.gym  # noqa: F401 - registers the environments
    from pushlab.control.stop_and_look import GOAL, run_experiment
    from pushlab.estimation import FilterConfig, ParticleFilter
    from pushlab.geometry import Polygon, Pose
    from pushlab.models import get_model, predict
    from pushlab.params import ParamPrior, PhysicalParams
    from pushlab.planning.planner import Planner, PlannerConfig
    from pushlab.push import Push
    from pushlab.world import ModelWorld

    box = Polygon.box(0.10, 0.15)
    prior = ParamPrior.table_4_2(0.10)
    mean = prior.mean()
    rng = np.random.default_rng
    model = get_model("thesis")
    cases: list[tuple[str, str, object]] = []

    def add(label, needle, call):
        cases.append((label, needle, call))

    for v in ([], np.zeros((0, 2)), np.zeros((2, 2)), np.zeros((3, 3)), [[0, 0], [1, 1], [2, 2]], [[0, 0], [0.1, 0],
              [math.nan, 0.1]], np.array([[0, 0], [0.1, 0], [0, 0.1]], complex), "abc", [["a", "b"]] * 3,
              rng(0).normal(size=(10**6, 2)), [[0, 0], [0.001, 0], [0, 0.001]],
              [[0, 0], [0.1, 0.1], [0.1, 0], [0, 0.1]], None):
        add(f"Polygon({str(v)[:30]!r})", "polygon", lambda v=v: Polygon(v))
    for args in ((0, 0.1), (-0.1, 0.1), (math.nan, 0.1), (math.inf, 0.1), (0.001, 0.001), ("a", 0.1)):
        add(f"Polygon.box{args}", "", lambda a=args: Polygon.box(*a))
    for args in ((math.nan, 0, 0), (0, math.inf, 0), (0, 0, math.nan), ("a", 0, 0), (1j, 0, 0)):
        add(f"Pose{args}", "", lambda a=args: Pose(*a))
    add("predict from a pose 1e9 m away", "", lambda: predict(model, box, Pose(1e9, 0, 0), Push((-0.1, 0), 0.0, 0.05),
                                                              mean, 0.005))
    for i, name in enumerate(("mu_s", "mu_p", "tau", "mass", "cof_x", "cof_y")):
        for bad in (math.nan, -1.0, math.inf, 1j, "a"):
            if name in ("cof_x", "cof_y") and bad == -1.0:
                continue
            values = [0.5, 0.5, 0.5, 0.2, 0.0, 0.0]
            values[i] = bad
            add(f"PhysicalParams({name}={bad!r})", name, lambda v=tuple(values): PhysicalParams(*v))
    for n in (0, -1, 10**12, 2.5, "3", None, True):
        add(f"prior.sample(rng, {n!r})", "n", lambda n=n: prior.sample(rng(0), n))
    for r in (5, None, "seed", np.random.RandomState(0)):
        add(f"prior.sample({type(r).__name__}, 3)", "rng", lambda r=r: prior.sample(r, 3))
    for key, val in (("samples", 0), ("samples", 10**9), ("num_locations", 0), ("num_locations", 10**6),
                     ("num_angles", -1), ("samples", 2.5), ("lookahead", "three"), ("cost", "nosuch"),
                     ("push_distances", ()), ("push_distances", (-0.04,)), ("model", "nosuch"),
                     ("num_lookahead", 10**7)):
        add(f"PlannerConfig({key}={val!r})", {"lookahead": "look-ahead", "push_distances": "push distances"}.get(
            key, key.split("_")[0]), lambda k=key, v=val: PlannerConfig(**{k: v}))
    for key, val in (("particles", 5), ("particles", 10**10), ("particles", 2.5), ("stop_probability", 1.5),
                     ("stop_probability", math.nan), ("resample_ess", 0), ("jitter", 1.0)):
        add(f"FilterConfig({key}={val!r})", key.split("_")[0], lambda k=key, v=val: FilterConfig(**{k: v}))
    add("Planner(rng=7)", "rng", lambda: Planner(box, prior, PlannerConfig(), rng=7))
    add("ParticleFilter(rng='x')", "rng", lambda: ParticleFilter(box, prior, model, FilterConfig(), rng="x"))
    for key, val in (("sigma_xy", -0.01), ("sigma_xy", math.nan), ("sigma_theta", -1.0), ("rng", 3)):
        kwargs = {key: val} if key != "rng" else {}
        add(f"ModelWorld({key}={val!r})", key,
            lambda kw=kwargs, k=key, v=val: ModelWorld(box, Pose(0, 0, 0), mean, v if k == "rng" else rng(0), **kw))
    add("ModelWorld(true_params=dict)", "true_params", lambda: ModelWorld(box, Pose(0, 0, 0), {"mu_s": 1}, rng(0)))
    for key, val in (("max_pushes", -1), ("max_pushes", 0), ("max_pushes", 10**9), ("tolerance", math.nan),
                     ("tolerance", -0.01), ("tolerance", 0), ("mean_params", {"mu_s": 0.5}), ("goal", Pose(50, 0, 0)),
                     ("goal", (0.2, 0, 0))):
        def call(k=key, v=val):
            world = ModelWorld.sample(box, prior, rng(0))
            planner = Planner(box, prior, PlannerConfig(samples=5), rng=rng(1))
            kw = {"mean_params": mean, k: v} if k != "goal" else {"mean_params": mean}
            return run_experiment(world, planner, v if k == "goal" else GOAL, **kw)
        add(f"run_experiment({key}={val!r})", key.split("_")[0], call)
    for label, call in (
            ("rollout complex poses", lambda: model.rollout(box, np.zeros((1, 3), complex), [[-0.1, 0]], 0.0, 0.05,
                                                            mean)),
            ("rollout nan start", lambda: model.rollout(box, np.zeros((1, 3)), [[math.nan, 0]], 0.0, 0.05, mean)),
            ("rollout negative distance", lambda: model.rollout(box, np.zeros((1, 3)), [[-0.1, 0]], 0.0, -0.05, mean)),
            ("rollout 2 km push", lambda: model.rollout(box, np.zeros((1, 3)), [[-0.1, 0]], 0.0, 2000.0, mean)),
            ("rollout mismatched poses", lambda: model.rollout(box, np.zeros((2, 3)), np.zeros((3, 2)) - 0.1, 0.0,
                                                               0.05, mean)),
            ("rollout 2e9 pushes", lambda: model.rollout(box, np.zeros((1, 3)),
                                                         np.broadcast_to([-0.1, 0.0], (2 * 10**9, 2)), 0.0, 0.05,
                                                         mean)),
            ("rollout string directions", lambda: model.rollout(box, np.zeros((1, 3)), [[-0.1, 0]], "a", 0.05, mean)),
            ("rollout params dict", lambda: model.rollout(box, np.zeros((1, 3)), [[-0.1, 0]], 0.0, 0.05, {"mu_s": 1})),
            ("Push nan distance", lambda: Push((-0.1, 0), 0.0, math.nan)),
            ("Push -1 distance", lambda: Push((-0.1, 0), 0.0, -1.0)),
            ("Push inf start", lambda: Push((math.inf, 0), 0.0, 0.05)),
            ("predict tip radius -1", lambda: predict(model, box, Pose(0, 0, 0), Push((-0.1, 0), 0.0, 0.05), mean,
                                                      -1.0)),
            ("get_model nosuch", lambda: get_model("nosuch")),
            ("ParamPrior.table_4_2(-0.1)", lambda: ParamPrior.table_4_2(-0.1)),
            ("ParamPrior.table_4_2(kind=x)", lambda: ParamPrior.table_4_2(0.1, kind="x")),
            ("with_values(tau=5)", lambda: mean.with_values(tau=5.0)),
            ("with_values(nosuch=1)", lambda: mean.with_values(nosuch=1.0))):
        needle = {"rollout complex poses": "poses", "rollout nan start": "start",
                  "rollout negative distance": "distance", "rollout 2 km push": "distance",
                  "rollout mismatched poses": "poses", "rollout 2e9 pushes": "limit",
                  "rollout string directions": "direction", "rollout params dict": "params"}.get(label, "")
        add(label, needle, call)

    env_id = "pushlab/PushModel-v0"
    for kwargs in ({"max_pushes": -1}, {"max_pushes": 0}, {"max_pushes": 2.5}, {"max_pushes": 10**9},
                   {"tolerance": math.nan}, {"tolerance": -1.0}, {"tolerance": "a"}, {"material": "wood"},
                   {"world": "nosuch"}):
        add(f"gym.make({kwargs})", next(iter(kwargs)), lambda kw=kwargs: gymnasium.make(env_id, **kw))
    for action in ([math.nan, 0, 0], [0, math.inf, 0], [0, 0], [0, 0, 0, 0], np.array([1j, 0, 0]), "abc", None,
                   [[0, 0, 0]] * 2):
        def step(a=action):
            env = gymnasium.make(env_id).unwrapped
            env.reset(seed=0)
            return env.step(a)
        add(f"env.step({str(action)[:30]})", "action", step)

    def step_after_end():
        env = gymnasium.make(env_id, max_pushes=1, tolerance=1e-9).unwrapped
        env.reset(seed=0)
        env.step(np.zeros(3))
        return env.step(np.zeros(3))

    def step_after_close():
        env = gymnasium.make(env_id).unwrapped
        env.reset(seed=0)
        env.close()
        return env.step(np.zeros(3))

    def step_before_reset():
        return gymnasium.make(env_id).unwrapped.step(np.zeros(3))

    # render() without a render_mode returns None, gymnasium's convention ("no render is computed"); a mode the
    # environment does not offer is the bad input
    add("gym.make(render_mode='depth')", "render_mode", lambda: gymnasium.make(env_id, render_mode="depth"))
    add("env.step after the episode's end", "reset", step_after_end)
    add("env.step after close()", "close", step_after_close)
    add("env.step before reset()", "reset", step_before_reset)
    return cases


class Hang(Exception):
    pass


def _alarm(_signum, _frame):
    raise Hang()


def run_cli_case(argv: list[str], limit: float) -> tuple[str, str]:
    from pushlab.cli import main

    work = Path(tempfile.mkdtemp(prefix="hostile-"))
    here = os.getcwd()
    out, err = io.StringIO(), io.StringIO()
    os.chdir(work)
    signal.setitimer(signal.ITIMER_REAL, limit)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                rc = main(argv)
            except SystemExit as exc:
                rc = exc.code if isinstance(exc.code, int) else 2
    except Hang:
        return "hang", f"past {limit:g} s"
    except BaseException as exc:  # noqa: BLE001 - the point is to see what escapes
        return "traceback", f"{type(exc).__name__}: {str(exc)[:150]}"
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        os.chdir(here)
        left = sorted(p.name for p in work.iterdir())
        shutil.rmtree(work, ignore_errors=True)
    lines = err.getvalue().strip().splitlines()
    shown = (lines[0] if lines else "")[:160]
    if rc == 0:
        return "accepted", f"exit 0 {shown}"
    if rc != 2:
        return f"exit {rc}", shown
    if left:
        return "wrote", f"left {left[:3]}: {shown}"
    if len(lines) != 1 or out.getvalue():
        return "multi-line", " | ".join(lines[:3])[:200]
    return "clean", shown


def run_api_case(needle: str, call, limit: float) -> tuple[str, str]:
    import gymnasium

    from pushlab.errors import PushlabError

    signal.setitimer(signal.ITIMER_REAL, limit)
    try:
        call()
    except Hang:
        return "hang", f"past {limit:g} s"
    except (PushlabError, ValueError, TypeError, gymnasium.error.Error, gymnasium.error.ClosedEnvironmentError,
            NotImplementedError) as exc:
        msg = str(exc)
        if msg and needle.lower() in msg.lower():
            return "clean", f"{type(exc).__name__}: {msg[:150]}"
        return "wrong-error", f"{type(exc).__name__} without {needle!r}: {msg[:150]}"
    except BaseException as exc:  # noqa: BLE001
        return "wrong-error", f"{type(exc).__name__}: {str(exc)[:150]}"
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    return "accepted", "no error"


def make_stores(folder: Path) -> tuple[Path, dict[str, Path]]:
    """A tiny valid campaign store, and damaged copies of it (by name)."""
    from pushlab.cli import main

    store = folder / "good.sqlite"
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        assert main(["campaign", "--out", str(store), "--trials", "1", "--materials", "paper", "--methods",
                     "baseline", "--world", "model", "--samples", "5", "--max-pushes", "4", "--no-progress"]) == 0
    damaged: dict[str, Path] = {}

    def copy(name, sql=None, raw=None):
        path = folder / f"{name}.sqlite"
        if raw is not None:
            path.write_bytes(raw)
        else:
            shutil.copy(store, path)
            with sqlite3.connect(path) as conn:
                for statement in sql:
                    conn.execute(statement)
        damaged[name] = path

    data = store.read_bytes()
    copy("an empty file", raw=b"")
    copy("a text file", raw=b"hello\n" * 100)
    copy("a truncated store", raw=data[: len(data) // 3])
    copy("a store without trials", ["DELETE FROM trials"])
    copy("a row of bad JSON", ["UPDATE trials SET result = '{bad'"])
    copy("a row with NaN", ["""UPDATE trials SET result = replace(result, '"record": {', '"record": {"x": NaN, ')"""])
    copy("a push list that is a string", ["UPDATE trials SET result = json_set(result, '$.record.pushes', 'x')"])
    copy("a record that is a list", ["UPDATE trials SET result = json_set(result, '$.record', json('[1]'))"])
    copy("a row without record", ["UPDATE trials SET result = json_remove(result, '$.record')"])
    copy("a cell without method", ["UPDATE cells SET config = json_remove(config, '$.method')"])
    copy("no cells table", ["DROP TABLE cells"])
    damaged["a folder"] = folder
    damaged["a missing store"] = folder / "missing.sqlite"
    return store, damaged


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, required=True, help="the MIT push data folder")
    ap.add_argument("--limit", type=float, default=60.0, help="seconds before a case counts as a hang (default 60)")
    ap.add_argument("--json", type=Path, help="also write every case's outcome here")
    args = ap.parse_args()
    signal.signal(signal.SIGALRM, _alarm)
    t0 = time.perf_counter()
    results = []
    with tempfile.TemporaryDirectory(prefix="hostile-stores-") as tmp:
        store, damaged = make_stores(Path(tmp))
        for label, argv in cli_cases(args.data.resolve(), store, damaged):
            outcome, detail = run_cli_case(argv, args.limit)
            results.append({"kind": "cli", "case": label, "outcome": outcome, "detail": detail})
            print(f"{len(results)} cli {outcome}: {label}", file=sys.stderr, flush=True)
    for label, needle, call in api_cases():
        outcome, detail = run_api_case(needle, call, args.limit)
        results.append({"kind": "api", "case": label, "outcome": outcome, "detail": detail})
        print(f"{len(results)} api {outcome}: {label}", file=sys.stderr, flush=True)
    totals = {kind: dict(Counter(r["outcome"] for r in results if r["kind"] == kind)) for kind in ("cli", "api")}
    summary = {"cases": len(results), "totals": totals, "wall_s": round(time.perf_counter() - t0, 1)}
    print(json.dumps(summary))
    for r in results:
        if r["outcome"] != "clean":
            print(f"{r['kind']} {r['outcome']}: {r['case']}: {r['detail']}")
    if args.json:
        args.json.write_text(json.dumps({**summary, "results": results}, indent=1) + "\n")


if __name__ == "__main__":
    main()
