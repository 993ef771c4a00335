"""Speed measurements: planning step per model, rollouts/s of the models, the scalar reference and
the MuJoCo world, how planning time grows with samples and candidates, and a planning step of
1000 samples on several threads.

All times are wall-clock medians of repeats after a warm-up; measurements, never asserted in tests.
Every figure but `plan_ms_1000` is taken on one thread with this process pinned to one core
(os.sched_setaffinity); `plan_ms_1000` on `threads` threads with the process free to use every
core it was given.
"""

from __future__ import annotations

import os
import platform
import sys
import time

import numpy as np

from pushlab.geometry import Polygon, Pose
from pushlab.params import ParamPrior, PhysicalParams
from pushlab.planning.planner import Planner, PlannerConfig

BOX = (0.10, 0.15)
POSE = Pose(0.0, 0.0, 0.0)
GOAL = Pose(0.30, 0.05, 0.2)  # 4.1.3's kind of goal: well beyond one push
WARM_UP_PLANS = 3  # plans before a planning step is timed


def machine() -> dict:
    """CPU model (from /proc/cpuinfo), logical cores, cores this process may use, Python, numpy."""
    cpu = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "pinned_to_core": _pinned, "python": platform.python_version(),
            "numpy": np.__version__}


_pinned: int | None = None
_allowed: set[int] | None = None  # the cores this process was given, before pinning


def pin_one_core() -> int | None:
    """Pin this process to one core, the highest it may use (core 0 takes the devices' interrupts and most
    timer ticks, /proc/interrupts: on this 2-core machine a planning step there varies by 25 % from run to
    run, on core 1 by 3 %); returns the core, or None if not possible."""
    global _pinned, _allowed
    try:
        _allowed = set(os.sched_getaffinity(0))
        core = max(_allowed)
        os.sched_setaffinity(0, {core})
        _pinned = core
    except (AttributeError, OSError):
        _pinned = None
    return _pinned


def unpin() -> None:
    """Give this process back every core it had before `pin_one_core`."""
    if _allowed is not None:
        os.sched_setaffinity(0, _allowed)


def _median_ms(fn, repeats: int, clock=time.perf_counter) -> float:
    times = []
    for _ in range(repeats):
        t = clock()
        fn()
        times.append(clock() - t)
    return 1e3 * float(np.median(times))


def planner_for(model_name: str, samples: int = 100, num_locations: int = 10, num_angles: int = 10,
                seed: int = 0) -> Planner:
    from pushlab.models import get_model

    shape = Polygon.box(*BOX)
    # The far edge only (thesis 4.1.4): GOAL turns the box, for which the planner's "auto" rule would lay
    # candidates on every edge (4 x as many); the planning step measured is the thesis's 101 x samples.
    config = PlannerConfig(samples=samples, num_locations=num_locations, num_angles=num_angles, model=model_name,
                           edges="far")
    return Planner(shape, ParamPrior.table_4_2(BOX[0]), config, np.random.default_rng(seed),
                   model=get_model(model_name))


def plan_ms(model_name: str, repeats: int = 15, clock=time.perf_counter, **kw) -> float:
    """Median time (ms; wall clock, or `clock`) of one Planner.plan (PlannerConfig defaults unless kw), after
    WARM_UP_PLANS plans; the first sets the last best push, so the step has 10 x 10 + 1 = 101 candidates, and
    the rest bring the caches and the allocator to the steady state of a loop that plans push after push."""
    planner = planner_for(model_name, **kw)
    for _ in range(WARM_UP_PLANS):
        planner.plan(POSE, GOAL)
    return _median_ms(lambda: planner.plan(POSE, GOAL), repeats, clock)


def planning_pushes(n_samples: int = 100, seed: int = 0):
    """The batch of one planning step (101 candidates x n_samples), as arrays for Model.rollout, one entry per
    push (the planner passes the samples' poses and parameters as one block)."""
    from pushlab.models.base import expand

    planner = planner_for("thesis", samples=n_samples, seed=seed)
    planner.plan(POSE, GOAL)
    cands = planner.candidates(POSE, GOAL)
    pushes = [c.to_world(planner.shape, POSE, planner.config.tip_radius) for c in cands]
    samples = planner.samples_for(POSE, None)
    shape, poses, starts, dirs, dists, params, tip = planner.rollout_batch(POSE, cands, samples)
    n = len(starts)
    return (shape, expand(poses, n), starts, dirs, dists, PhysicalParams.tile(params, n // len(params)), tip,
            pushes, samples.params)


def filter_ms(model_name: str, particles: int = 1000, repeats: int = 15) -> float:
    """Median time (ms) of one belief-filter update (motion update of every particle through the model,
    then the measurement update) with `particles` particles from the same first-scan belief, after one
    warm-up; the model as the loop's filter runs it (`planning_prior_and_model(learning=True)`)."""
    from pushlab.estimation import FilterConfig, ParticleFilter
    from pushlab.planning.prior import planning_prior_and_model
    from pushlab.push import Push

    prior, model = planning_prior_and_model(ParamPrior.table_4_2(BOX[0]), model_name, learning=True)
    est = ParticleFilter(Polygon.box(*BOX), prior, model, FilterConfig(particles=particles), np.random.default_rng(0))
    push = Push((POSE.x - BOX[0] / 2 - 0.015, POSE.y), 0.0, 0.05)

    est.initialize(POSE)
    start = (est.poses.copy(), est.states.copy(), est.weights.copy())

    def step():
        est.poses, est.states, est.weights = (a.copy() for a in start)  # every update from the same belief
        est.predict(push)
        est.update(Pose(POSE.x + 0.04, POSE.y, POSE.theta))

    step()
    return _median_ms(step, repeats)


def model_rollouts_per_s(model_name: str, batch, repeats: int = 7) -> float:
    from pushlab.models import get_model

    shape, poses, starts, dirs, dists, params, tip = batch[:7]
    model = get_model(model_name)
    model.rollout(shape, poses, starts, dirs, dists, params, tip)
    ms = _median_ms(lambda: model.rollout(shape, poses, starts, dirs, dists, params, tip), repeats)
    return len(poses) / (ms / 1e3)


def reference_rollouts_per_s(batch, n: int = 300) -> float:
    """The scalar reference on the first n pushes of the batch (spread over candidates)."""
    from pushlab.models.reference import rollout_one

    shape, poses, starts, dirs, dists, params, tip = batch[:7]
    idx = np.linspace(0, len(poses) - 1, n).astype(int)
    sub = params.take(idx)
    verts = shape.vertices
    t = time.perf_counter()
    for j, i in enumerate(idx):
        rollout_one(verts, poses[i], starts[i], float(dirs[i]), float(dists[i]), float(sub.mu_s[j]),
                    float(sub.mu_p[j]), float(sub.tau[j]), float(sub.mass[j]), float(sub.cof_x[j]),
                    float(sub.cof_y[j]), tip)
    return n / (time.perf_counter() - t)


def mujoco_rollouts_per_s(batch, n: int = 5) -> tuple[float | None, str]:
    """World.rollout (reset to the pose, one push, the box settled) on n of the planning pushes."""
    try:
        from pushlab.world import World
    except Exception as exc:  # the world is another engineer's module
        return None, f"pushlab.world not importable ({type(exc).__name__}: {exc})"
    pushes = batch[7]
    world = World(material="paper", seed=0, perception="perfect", actuation_noise=False, box_size=(*BOX, 0.07))
    idx = np.linspace(0, len(pushes) - 1, n).astype(int)
    world.rollout(POSE, pushes[idx[0]])  # warm-up
    t = time.perf_counter()
    for i in idx:
        world.rollout(POSE, pushes[i])
    rate = n / (time.perf_counter() - t)
    return rate, f"World(paper, tip pusher, perfect perception, no actuation noise), {n} pushes"


def mpc_step_ms(steps: int = 300, seed: int = 0) -> dict:
    """One continuous control step (`pushlab.control.mpc.MPC.step`: linearise, three QPs) tracking circle:0.10 at
    0.05 m/s on the box, from the reference's state plus N(0, 2 mm; 2 deg; 2 mm) deviations, `steps` steps one
    period apart after 10 warm-up steps: wall-clock median and p99 (ms), the same in this thread's CPU time (what
    the step costs when other processes share the core) and the control period (ms)."""
    from pushlab.control.mpc import MPC
    from pushlab.control.pusher_slider import PusherSlider
    from pushlab.control.references import make_reference

    shape = Polygon.box(*BOX)
    slider = PusherSlider.for_edge(shape, 3, ParamPrior.for_shape(shape).mean())
    ref = make_reference("circle:0.10", slider, POSE, 0.05)
    mpc = MPC(slider, ref)
    rng = np.random.default_rng(seed)
    times, cpu = [], []
    for k in range(steps + 10):
        now = k * mpc.config.period
        z, _ = ref.states([now])
        z = z[0] + rng.normal(0.0, (0.002, 0.002, np.radians(2.0), 0.002))
        t0, c0 = time.perf_counter(), time.thread_time()
        mpc.step(now, z)
        if k >= 10:
            times.append(1000 * (time.perf_counter() - t0)), cpu.append(1000 * (time.thread_time() - c0))
    return {"median": float(np.median(times)), "p99": float(np.percentile(times, 99)),
            "cpu_median": float(np.median(cpu)), "cpu_p99": float(np.percentile(cpu, 99)),
            "period": 1000 * mpc.config.period}


def run_all(progress=None, mujoco_pushes: int = 5, reference_pushes: int = 300, repeats: int = 15,
            threads: int = 1) -> dict:
    """Every figure of the benchmark, as the `pushlab bench --json` object; `plan_ms_1000` on `threads`
    threads."""
    from pushlab.models.threads import set_threads

    say = progress or (lambda msg: None)
    set_threads(1)
    core = pin_one_core()
    say(f"pinned to core {core}" if core is not None else "could not pin to one core")
    from pushlab.models import MODEL_NAMES

    models = MODEL_NAMES
    notes: dict[str, str] = {}
    t0 = time.perf_counter()
    say("warm-up: compiling / loading the thesis kernel")
    from pushlab.models.thesis import ThesisModel

    first = planning_pushes(1)
    ThesisModel().rollout(*first[:7])
    warm_s = time.perf_counter() - t0
    out: dict = {"plan_ms": {}, "rollouts_per_s": {}, "speedup_vs_scalar": {}, "speedup_vs_mujoco": {}}
    batch = planning_pushes(100)
    for name in models:
        say(f"planning step 101 x 100: {name}")
        try:
            out["plan_ms"][name] = plan_ms(name, repeats)
            out.setdefault("plan_cpu_ms", {})[name] = plan_ms(name, repeats, clock=time.thread_time)
            say(f"rollouts/s: {name}")
            out["rollouts_per_s"][name] = model_rollouts_per_s(name, batch)
        except Exception as exc:  # another engineer's model may not be ready
            notes[name] = f"{type(exc).__name__}: {exc}"
            out["plan_ms"][name] = None
            out["rollouts_per_s"][name] = None
    say(f"rollouts/s: scalar reference ({reference_pushes} pushes)")
    out["rollouts_per_s"]["reference"] = reference_rollouts_per_s(batch, reference_pushes)
    say(f"rollouts/s: MuJoCo world ({mujoco_pushes} pushes)")
    mj, notes["mujoco"] = mujoco_rollouts_per_s(batch, mujoco_pushes)
    out["rollouts_per_s"]["mujoco"] = mj
    for name in models:
        n = out["rollouts_per_s"][name]
        out["speedup_vs_scalar"][name] = None if n is None else n / out["rollouts_per_s"]["reference"]
        out["speedup_vs_mujoco"][name] = None if (n is None or mj is None) else n / mj
    scaling: dict = {"samples": {}, "candidates": {}}
    for name in models:
        if out["plan_ms"][name] is None:
            continue
        say(f"scaling: {name}")
        base = out["plan_ms"][name]  # points expected to take over 3 s a plan are skipped
        scaling["samples"][name] = {str(s): plan_ms(name, max(3, repeats // (1 + s // 200)), samples=s)
                                    for s in (10, 100, 1000) if base * s / 100 < 3000}
        scaling["candidates"][name] = {str(k * k + 1): plan_ms(name, 7, num_locations=k, num_angles=k)
                                       for k in (5, 10, 20) if base * (k * k + 1) / 101 < 3000}
    out["scaling"] = scaling
    say("continuous control: one MPC step (three QPs)")
    out["mpc_ms"] = mpc_step_ms()
    unpin()
    set_threads(threads)
    out["threads"] = threads
    out["plan_ms_1000"] = {}
    try:
        for name in models:
            if out["plan_ms"][name] is not None:
                say(f"planning step 101 x 1000 on {threads} thread(s), unpinned: {name}")
                out["plan_ms_1000"][name] = plan_ms(name, max(3, repeats // 3), samples=1000)
    finally:
        set_threads(1)
    say("belief filter: one update of 1000 particles")
    out["filter_ms"] = {name: filter_ms(name, 1000, repeats) for name in models if out["plan_ms"][name] is not None}
    out["warmup_s"] = warm_s
    out["machine"] = machine()
    out["notes"] = notes
    return out


def table(res: dict) -> str:
    """The figures as a plain-text table."""
    def f(v, fmt):
        return "n/a" if v is None else format(v, fmt)

    lines = [f"machine: {res['machine']['cpu']}, {res['machine']['cores']} cores; "
             f"pinned to core {res['machine']['pinned_to_core']}",
             f"first call (compile or load the cached kernel): {res['warmup_s']:.2f} s",
             "plan: wall-clock median of Planner.plan after a warm-up; cpu: the same in this thread's CPU time; "
             f"101x1000: on {res.get('threads', 1)} thread(s), unpinned", "",
             f"{'model':<15}{'plan 101x100 (ms)':>19}{'cpu (ms)':>10}{'101x1000 (ms)':>15}{'rollouts/s':>14}"
             f"{'x reference':>13}{'x MuJoCo':>11}"]
    cpu, big = res.get("plan_cpu_ms", {}), res.get("plan_ms_1000", {})
    for name in res["plan_ms"]:
        lines.append(f"{name:<15}{f(res['plan_ms'][name], '.1f'):>19}{f(cpu.get(name), '.1f'):>10}"
                     f"{f(big.get(name), '.1f'):>15}{f(res['rollouts_per_s'][name], ',.0f'):>14}"
                     f"{f(res['speedup_vs_scalar'][name], ',.0f'):>13}{f(res['speedup_vs_mujoco'][name], ',.0f'):>11}")
    for name in ("reference", "mujoco"):
        lines.append(f"{name:<15}{'':>44}{f(res['rollouts_per_s'][name], ',.1f'):>14}")
    sc = res.get("scaling", {})
    for axis, label in (("samples", "samples (101 candidates)"), ("candidates", "candidates (100 samples)")):
        for name, row in sc.get(axis, {}).items():
            cells = ", ".join(f"{k}: {v:.1f} ms" for k, v in row.items())
            lines.append(f"plan vs {label}, {name}: {cells}")
    for name, ms in res.get("filter_ms", {}).items():
        lines.append(f"belief filter, one update of 1000 particles, {name}: {ms:.1f} ms")
    if "mpc_ms" in res:
        m = res["mpc_ms"]
        lines.append(f"continuous control, one MPC step (three QPs): median {m['median']:.1f} ms, "
                     f"p99 {m['p99']:.1f} ms (cpu {m['cpu_median']:.1f} / {m['cpu_p99']:.1f} ms) of a "
                     f"{m['period']:.0f} ms period")
    for k, v in res.get("notes", {}).items():
        lines.append(f"note ({k}): {v}")
    return "\n".join(lines)


def main() -> int:  # python -m pushlab.experiments.bench
    res = run_all(lambda m: print(m, file=sys.stderr))
    print(table(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())

