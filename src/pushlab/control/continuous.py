"""The continuous loop: push without stopping, a control step every period from the latest sensor frame.

Each period (`MPCConfig.period`, 20 ms by default, 50 Hz): poll the sensor (`pushlab.perception.stream_sensors`);
bring its latest frame forward to now through the pusher-slider model with the inputs applied since its capture
(the frame is one camera frame old); read the contact place s and the gap from the tip's known position
against that pose; ask the controller for an input; send its tip velocity to the world for one period. A tip
that has lost the edge (gap > 0) is sent back towards it along the edge's normal at `GAP_GAIN` times the gap
per second, on top of the controller's velocity; a tip that has slid past an end of the edge is brought back
onto it instead (`back_to_edge`), and its frames do not update the torque-ratio estimate.

Controllers: `MPC` (`pushlab.control.mpc`) or `OpenLoop`, which plays the reference's own tip velocity and never
looks. The loop starts with the tip put down `START_GAP` behind the perceived edge at the reference's contact
place, and records every step (`TrackRecord`). A shove (`Shove`) is applied by the world at its time.
A goal path ends when the reference has ended and the perceived pose is within `GOAL_REACHED` (pose distance
of 4.3.2) of the goal, or `GOAL_EXTRA_S` after the reference's end. Any run stops when the world says the object
has left the table (`record.left_table`: pushing on would push nothing), and no new plan is taken that would
take it over the table's edge (the world's `table`; `Reference.within`). The MPC's goal path is planned again from
the perceived pose (the same goal, the same edge) when the estimated torque ratio makes it turn tighter than the
edge can follow (an object that resists turning needs a wider path), or when the object is off it by more than
`REPLAN_OFF` and the new plan is not a long detour (`_new_path`). When the object is that far off, the new plan is
such a detour (an object shoved past its goal: the pushed edge could only reach it by looping round) and another
edge facing the centre of friction would be `SWITCH_GAIN` s quicker, its transfer included (`_other_edge`), the
loop switches edge instead of keeping the current path: the
tip leaves along -n, goes round the object clear of it and stops `START_GAP` behind the new edge at its plan's first
contact place (`pushlab.control.transfer`; no control step meanwhile), and the MPC pushes the new edge along a plan
from the pose perceived on arrival, the estimator's torque ratio kept.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from pushlab.control.mpc import Step
from pushlab.control.pusher_slider import PusherSlider
from pushlab.control.ratio_estimator import RatioEstimator
from pushlab.control.references import MAX_LENGTH, Reference, goal_length, make_reference, min_radius
from pushlab.control.transfer import Transfer, transfer_path, transfer_time
from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose, angle_difference, pose_distance

GAP_GAIN = 5.0  # 1/s
START_GAP = 0.002  # m between the tip's surface and the perceived edge at the start
CONTACT_TOL = 0.001  # m: a tip further than this from the true outline has lost contact
GOAL_REACHED = 0.005  # pose distance (m) at which a goal path stops once its reference has ended
GOAL_EXTRA_S = 3.0  # s allowed after a goal reference's end
REAPPROACH_GAP = 0.003  # m between the tip and the edge's line while it slides back onto the edge
REAPPROACH_INSET = 0.2  # the fraction of the edge's length from its end at which a slid-off tip comes back
REPLAN_OFF = 0.02  # m: a goal path is planned again when the object is further than this from it
REPLAN_TIGHTER = 1.1  # a goal path is planned again when it turns this much tighter than the edge can follow
REPLAN_DETOUR = 0.05  # m: a goal path's new plan may be this much longer than what is left of the current one
REPLAN_EVERY = 0.5  # s, the least time between two plans of a goal path
GOAL_TIME_LIMIT = 30.0  # s, the longest a goal run lasts, its new plans included (or its first plan's own time)
RETARGET = 0.01  # the controller takes a new torque ratio when it differs by more than this fraction
# s: another edge is pushed only when its plan and the tip's transfer there are this much quicker than the current
# edge's new plan. The transfer's estimate leaves out the new contact's settling (the estimator's first window and
# the MPC's start, about a second at every run's start), and near a tie between two edges their Dubins lengths jump
# as the perceived pose moves by its noise; 2 s (0.1 m of path at 0.05 m/s) is more than both, and a small share of
# what an edge that must loop round to its goal costs (2 pi times the 8 cm radius: 0.5 m, 10 s), a switch's case.
# A switch is only asked for where the pushed edge's new plan is such a detour (`_new_path` keeps the current path):
# switching whenever quicker, the rubber tri1's turn task (seeds 0-4) switched in 4 runs at 1.3 s, the torque ratio
# learnt (seed 0: the first edge's new plan 22 s, the long edge's 12 s); 2 reached the goal 8.6 and 10.8 s sooner, 2
# ran to GOAL_TIME_LIMIT 1.5 and 2.2 cm short (on the first edge all 5 within 2 mm in 24-28 s).
SWITCH_GAIN = 2.0


class OpenLoop:
    """The reference's tip velocity at the reference's own state: feed-forward, no feedback."""

    def __init__(self, slider: PusherSlider, reference: Reference):
        self.slider, self.reference = slider, reference

    def step(self, now: float, z: np.ndarray) -> Step:
        z_ref, u_ref = self.reference.states([now])
        return Step(u_ref[0], self.slider.tip_velocity(z_ref[0], u_ref[0]), "open-loop", {}, 0.0)


@dataclass(frozen=True)
class Shove:
    """A disturbance: at `time` s the world moves the object by (dx, dy) m and turns it by dtheta rad."""

    time: float
    dx: float
    dy: float
    dtheta: float


@dataclass
class TrackRecord:
    """The time series of one run (world frame; m, rad, s): time, reference pose, tip position, true and perceived
    pose, perceived contact place s, the mode family applied and the solve time (s) of each step; `contact`
    whether the tip truly touched the object; `ratio` the torque ratio c (m) the controller used; `replans` the
    times (s) a goal path was planned again; `edge_switches` each switch to another edge as [the time the tip
    left (s), the time it was back at the new edge (s; None while under way), the edge left, the new edge] (mode
    "transfer" in between); `left_table` the time (s) the object was found off the table, where the run stopped
    (None while it stayed on)."""

    time: list = field(default_factory=list)
    reference: list = field(default_factory=list)
    tip: list = field(default_factory=list)
    true: list = field(default_factory=list)
    perceived: list = field(default_factory=list)
    place: list = field(default_factory=list)
    mode: list = field(default_factory=list)
    solve_s: list = field(default_factory=list)
    contact: list = field(default_factory=list)
    ratio: list = field(default_factory=list)
    shove_time: float | None = None
    goal_time: float | None = None
    left_table: float | None = None
    replans: list = field(default_factory=list)
    edge_switches: list = field(default_factory=list)

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: np.asarray(getattr(self, k), float) for k in ("time", "reference", "tip", "true", "perceived",
                                                                    "solve_s")}


def _predict_forward(slider: PusherSlider, pose: Pose, history: list, stamp: float) -> Pose:
    """`pose` seen at `stamp` carried to now through the model with the (time, tip, u, period) applied since."""
    z = None
    for t, tip, u, period in history:
        if t + period <= stamp + 1e-9:
            continue
        if z is None:
            s, _ = slider.place_of(pose, tip)
            z = np.array([pose.x, pose.y, pose.theta, s])
        dt = min(period, t + period - stamp)
        z = z + dt * slider.dynamics(z, u)
    return pose if z is None else Pose(float(z[0]), float(z[1]), float(z[2]))


def _tip_at(history: list, when: float, now: float, now_tip: np.ndarray) -> np.ndarray:
    """The tip's position at loop time `when` (<= now), interpolated linearly between the (time, tip, u, period)
    history's positions and `now_tip` at `now` (the tip moves 1 mm in 20 ms at 0.05 m/s: the latest earlier
    position alone would open a false gap)."""
    times = [t for t, _, _, _ in history] + [now]
    tips = np.array([tip for _, tip, _, _ in history] + [now_tip], float)
    return np.array([np.interp(when, times, tips[:, k]) for k in range(2)])


def on_edge(slider: PusherSlider, s: float) -> bool:
    """Whether contact place s (m) is on the pushed edge, its ends included."""
    lo, hi = slider.s_range
    return lo <= s <= hi


def back_to_edge(slider: PusherSlider, pose: Pose, s: float, gap: float) -> np.ndarray:
    """The tip's world velocity (m/s) that brings a tip slid past an end of the edge (place s m, gap m) back
    onto it: along the edge towards the usable place nearest it at `GAP_GAIN` times the distance, while held
    `REAPPROACH_GAP` off the edge's line (past the end it may be beside the neighbouring face: pushing in there
    would shove the object sideways)."""
    lo, hi = slider.s_range
    inset = REAPPROACH_INSET * (hi - lo)
    target = min(max(s, lo + inset), hi - inset)
    rot = pose.rotation()
    return GAP_GAIN * ((target - s) * (rot @ slider.tangent(s)) + (gap - REAPPROACH_GAP) * (rot @ slider.normal(s)))


def _new_path(slider: PusherSlider, reference: Reference, pose: Pose, at: float, held_c: float | None = None,
              shape: Polygon | None = None, table: tuple[float, float, float, float] | None = None) -> Reference | None:
    """A new plan of a goal path from `pose` (world) at the current path's time `at` (s), or None to keep the
    current one. A path that turns more than `REPLAN_TIGHTER` times tighter than this edge can follow with the
    torque ratio is always planned again, the ratio the smaller of the one now estimated and `held_c` (m; the
    caller's: the estimate `REPLAN_EVERY` ago, so that only an estimate held that long counts: in its first second
    it may overshoot, and a wider plan can send the object round a loop); one the object is more than
    `REPLAN_OFF` off only when the new plan is at most `REPLAN_DETOUR` longer than what is left of it (near the
    goal, a wide-turning object's new plan would loop round: the controller brings it back onto the current one
    instead). A new plan longer than `MAX_LENGTH` (a learnt torque ratio so large that the object hardly turns) is
    not taken, nor, with a `table` (the world's, x min, x max, y min, y max in m), one that would take the object
    (`shape`) over its edge (`Reference.within`)."""
    try:
        held = slider if held_c is None else replace(slider, c=min(slider.c, held_c))
        if float(np.max(np.abs(reference.kappa))) * min_radius(held) <= REPLAN_TIGHTER:
            if _off_path(reference, pose, at) <= REPLAN_OFF:
                return None
            left = max(reference.length - reference.speed * at, 0.0)
            if goal_length(reference.text, slider, pose) > left + REPLAN_DETOUR:  # measured before it is sampled
                return None
        new = make_reference(reference.text, slider, pose, reference.speed)
    except PushlabError:  # the run goes on along the current path (it stopped with a one-line error before)
        return None
    return new if table is None or new.within(shape, table) else None


def _off_path(reference: Reference, pose: Pose, at: float) -> float:
    """How far (m) the object's frame at `pose` is from the reference's at its time `at` (s)."""
    return float(np.hypot(*(reference.pose_at(at).as_array()[:2] - [pose.x, pose.y])))


def _run_until(total: float, path_end: float, limit: float) -> float:
    """The run's length (s) once a new path ends at loop time `path_end` (s): to GOAL_EXTRA_S past it, never shorter
    than `total`, at most `limit` (s)."""
    return min(max(total, path_end + GOAL_EXTRA_S), limit)


def _start_tip(slider: PusherSlider, reference: Reference) -> np.ndarray:
    """Where the tip is put down (world m): `START_GAP` behind the edge at the reference's first contact place."""
    z_ref, _ = reference.states([0.0])
    return slider.tip_position(z_ref[0]) - START_GAP * Pose(0, 0, float(z_ref[0, 2])).rotation() @ \
        slider.normal(float(z_ref[0, 3]))


def _other_edge(edges: Sequence[PusherSlider], shape: Polygon, slider: PusherSlider, reference: Reference, pose: Pose,
                tip, at: float, table: tuple[float, float, float, float] | None = None,
                ) -> tuple[Transfer, Reference, float] | None:
    """A switch of a goal path to another edge, or None to stay (asked when `_new_path` keeps the current path):
    when the object at `pose` (world) is more than `REPLAN_OFF` off the current path at its time `at` (s), the
    transfer (`pushlab.control.transfer`) to the edge
    of `edges` (`PusherSlider`s of `shape`, the torque ratio c now used carried over) whose new plan from `pose`
    plus the transfer's time is quickest, when that is `SWITCH_GAIN` s quicker than this edge's new plan and keeps
    the object on `table` (as `_new_path`); with that plan and the time (s) the transfer and the plan take."""
    if _off_path(reference, pose, at) <= REPLAN_OFF:
        return None
    speed = reference.speed
    try:
        stay = goal_length(reference.text, slider, pose) / speed
    except PushlabError:  # this edge can no longer turn the object both ways
        stay = np.inf
    best = None
    for other in edges:
        if other.edge == slider.edge:
            continue
        other = replace(other, c=slider.c)
        try:
            length = goal_length(reference.text, other, pose)
        except PushlabError:
            continue
        if length > MAX_LENGTH or length / speed >= stay - SWITCH_GAIN:  # no transfer makes it quick enough
            continue
        plan = make_reference(reference.text, other, pose, speed)
        if not plan.within(shape, table):
            continue
        way = transfer_path(shape, pose, tip, slider, other, _start_tip(other, plan))
        if way is None:
            continue
        cost = length / speed + transfer_time(way)
        if cost < stay - SWITCH_GAIN and (best is None or cost < best[1]):
            best = (Transfer(way, other), plan, cost)
    return best


def run_tracking(world, sensor, slider: PusherSlider, reference: Reference, controller, period: float,
                 duration: float | None = None, shove: Shove | None = None,
                 estimator: RatioEstimator | None = None, replan: bool = False,
                 edges: Sequence[PusherSlider] = ()) -> TrackRecord:
    """Run the loop (module docstring) for `duration` s (default the reference's, plus GOAL_EXTRA_S for a goal
    path) from the world's current state; the reference's time 0 is the loop's start. With an `estimator`
    (`RatioEstimator`, for the MPC) every new frame updates the torque ratio c, and the controller and the
    loop's model follow it (`record.ratio`). With `replan` (the MPC's), a goal path is planned again from the
    perceived pose when `_new_path` gives a new plan, at most every `REPLAN_EVERY` s; the run then lasts to the new
    path's end plus GOAL_EXTRA_S, at most `GOAL_TIME_LIMIT` s or the first path's own run, when that is longer (a
    path accepted up to `MAX_LENGTH` is given its time; `record.replans` the loop times it did). With
    `edges` too (the `PusherSlider`s of the outline's other edges that face the centre of friction), a check that
    keeps the current path may instead switch to another edge (`_other_edge`): the tip goes round to it
    (`pushlab.control.transfer`; no control step, the estimator's c kept), and the new edge's plan from the perceived
    pose on arrival is pushed with the same controller (`MPC.push_edge`; `record.edge_switches`)."""
    record = TrackRecord()
    world.place_tip(_start_tip(slider, reference))
    t0 = world.time
    total = duration if duration is not None else reference.duration + (GOAL_EXTRA_S if reference.goal else 0.0)
    limit = max(GOAL_TIME_LIMIT, total)
    history: list = []
    shoved = False
    path_start = 0.0  # loop time (s) of the current reference's time 0
    transfer: Transfer | None = None  # the tip's way round to another edge, while under way
    k = 0
    while k * period < total - 1e-9:
        now = k * period
        k += 1
        if shove is not None and not shoved and now >= shove.time:
            world.shove(shove.dx, shove.dy, shove.dtheta)
            record.shove_time, shoved = now, True
        seen = sensor.poll(world)
        tip = world.tip_position()
        if estimator is not None and seen is not None:
            when = seen.stamp - t0
            place, gap = slider.place_of(seen.pose, _tip_at(history, when, now, tip))
            if estimator.observe(when, seen.pose, place, gap <= CONTACT_TOL and on_edge(slider, place)) and \
                    abs(estimator.c - slider.c) > RETARGET * slider.c:
                slider = replace(slider, c=estimator.c)
                reference = reference.for_slider(slider)  # the same path; its heading has the new lean
                controller.retarget(slider)
        record.ratio.append(slider.c)
        pose = (reference.pose_at(0.0) if seen is None
                else _predict_forward(slider, seen.pose, history, seen.stamp - t0))
        if (replan and reference.goal is not None and seen is not None and transfer is None
                and now - max(path_start, record.replans[-1] if record.replans else 0.0) >= REPLAN_EVERY):
            # On a curved face the estimate (which moves the contact's places) overshoots in its first second: only
            # one held for REPLAN_EVERY counts. A straight edge's tightness counts at once (the rubber box's c is
            # nearly twice the prior's: planned again half a second later, its turn runs ended 3-10 mm off, not
            # 0.5-3.4 mm).
            held_c = (record.ratio[max(0, len(record.ratio) - 1 - int(round(REPLAN_EVERY / period)))]
                      if slider.curve is not None else None)
            new = _new_path(slider, reference, pose, now - path_start, held_c, world.shape, world.table)
            switch = (_other_edge(edges, world.shape, slider, reference, pose, tip, now - path_start, world.table)
                      if edges and new is None else None)
            if switch is not None:
                transfer, reference, took = switch
                record.edge_switches.append([now, None, slider.edge, transfer.slider.edge])
                slider = transfer.slider
                if estimator is not None:
                    estimator.switch_edge(slider)
                history.clear()  # the inputs sent were the last edge's
                path_start = now
                total = total if duration is not None else _run_until(total, now + took, limit)
            elif new is not None:
                reference = new
                controller.follow(reference)
                path_start = now
                record.replans.append(now)
                total = total if duration is not None else _run_until(total, now + reference.duration, limit)
        if transfer is not None and (velocity := transfer.velocity(tip, period)) is None:  # at the new edge
            try:
                reference = make_reference(reference.text, slider, pose, reference.speed)
            except PushlabError:  # no plan from the pose seen on arrival: the one made at the switch
                pass
            controller.push_edge(slider, reference)
            path_start, transfer = now, None
            record.edge_switches[-1][1] = now
            total = total if duration is not None else _run_until(total, now + reference.duration, limit)
        at = 0.0 if transfer is not None else now - path_start
        s, gap = slider.place_of(pose, tip)
        if transfer is not None:  # the tip goes round: the object is left alone, its plan waits at its start
            step = Step(np.zeros(3), velocity, "transfer", {}, 0.0)
        else:
            step = controller.step(at, np.array([pose.x, pose.y, pose.theta, s]))
            velocity = step.tip_velocity + (GAP_GAIN * max(gap, 0.0)) * (pose.rotation() @ slider.normal(s))
            if not on_edge(slider, s):
                velocity = back_to_edge(slider, pose, s, gap)
        truth = world.true_pose()
        touching = float(world.shape.signed_distance(truth.to_object(tip)[None])[0]) - slider.tip_radius
        record.time.append(now), record.reference.append(reference.pose_at(at).as_array().tolist())
        record.tip.append(tip.tolist()), record.true.append(truth.as_array().tolist())
        record.perceived.append(pose.as_array().tolist()), record.place.append(s)
        record.mode.append(step.mode), record.solve_s.append(step.solve_s)
        record.contact.append(bool(touching <= CONTACT_TOL))
        if (reference.goal is not None and transfer is None and at >= reference.duration
                and float(pose_distance(pose, reference.goal, world.shape.symmetry_order)) < GOAL_REACHED):
            record.goal_time = now
            break
        if not world.on_table():
            record.left_table = now
            break
        world.command(velocity, period)
        history.append((now, tip, step.u, period))
        del history[:-50]  # a second of history is more than any latency
    return record


def summary(record: TrackRecord, reference: Reference, symmetry_order: int = 1, skip: float = 1.0) -> dict:
    """The run's figures against the true pose after the first `skip` s: position error to the reference at the same
    time (mean, max; mm), heading error (mean, deg), the longest stretch without contact (s), the solve time
    (median, p99; ms), the number of switches to another edge, when the object left the table (s; None when it
    did not) and, for a goal path, whether the final true pose is
    within 0.03 of the goal, its distance (m) and the time to the goal (s, None when not reached)."""
    a = record.arrays()
    t = a["time"]
    keep = t >= skip
    err = a["true"][keep, :2] - a["reference"][keep, :2]
    pos = np.hypot(err[:, 0], err[:, 1]) * 1000.0
    head = np.degrees(np.abs(angle_difference(a["true"][keep, 2] - a["reference"][keep, 2], symmetry_order)))
    lost, longest = 0.0, 0.0
    period = float(t[1] - t[0]) if len(t) > 1 else 0.0
    for c in record.contact:
        lost = 0.0 if c else lost + period
        longest = max(longest, lost)
    solve = a["solve_s"] * 1000.0
    out = {"pos_err_mean_mm": float(pos.mean()) if len(pos) else None,
           "pos_err_max_mm": float(pos.max()) if len(pos) else None,
           "heading_err_mean_deg": float(head.mean()) if len(head) else None,
           "contact_lost_max_s": longest,
           "solve_ms_median": float(np.median(solve)) if len(solve) else None,
           "solve_ms_p99": float(np.percentile(solve, 99)) if len(solve) else None,
           "duration_s": float(t[-1] + period) if len(t) else 0.0, "edge_switches": len(record.edge_switches),
           "left_table_s": record.left_table}
    if reference.goal is not None:
        final = float(pose_distance(np.asarray(record.true[-1]), reference.goal, symmetry_order))
        out.update(reached=final < 0.03, final_true_distance=final,
                   final_position_error=float(np.hypot(*(np.asarray(record.true[-1][:2]) - [reference.goal.x,
                                                                                           reference.goal.y]))),
                   time_to_goal_s=record.goal_time)
    return out
