"""Point a laser sweep by the known obstacles: find how far the sweep's pointing was off, and report its points
along the directions the beams really took.

The scanner's pan jitter (`pushlab.perception.scanner`: once per sweep, sd 2.5 deg) swings a whole sweep
within its fan. At the `gap` preset's jambs, 0.9 m from the scanner, one sweep's points move sideways by
3.9 cm per sd, and the 5 sweeps of one look still by 1.7 cm: most of the tracker's y error (sd 1.6 cm),
where the gap leaves the box 2 cm a side. The obstacles are known and fixed, so each sweep shows how far it
was off: for candidate offsets every beam's direction is turned by them (tilt about the y axis, pan within
its fan: the scanner's own geometry, `pushlab.perception.scanner.beam_directions`), its range is predicted
from the obstacles' prisms and the table plane, and the sweep's offsets are those whose predictions the
measured ranges fit best. Each beam's misfit is Gaussian in the range noise and capped at `CAP` sds, so a
beam the object stopped short (the prediction leaves the object out) counts the same for every offset.

The search (`pointing_offset`) runs on grids, the tilt before the pan in each round: over +-`SEARCH_SIGMAS`
sds in `COARSE_STEP` (half that for the tilt), then about the best on finer grids; the pan's last step is the
posterior mean over a fine grid. The tilt jitter (once per sweep, sd 0.6 deg) has to be found too: left out,
the table's beams, which a tilt lengthens or shortens, pulled the pan 2 deg off. The points are reported
along the corrected directions at their measured ranges. The per-line jitter (1 deg, independent per line)
is left: it averages out over the object's lines. Without obstacles a sweep is left as it is (the empty
table's figures stay those of the thesis's tracker).

Over 20 sweeps beside each preset's obstacles (benchmarks/scan_registration.py, its output in
benchmarks/obstacle-runs/scan-registration.txt: the MuJoCo scanner, each sweep's offsets replayed from its
seed), the pan is found within sd 0.29-0.46 deg of the truth (drawn with sd 2.77 deg) and the tilt within
sd 0.04-0.06 deg, in 76-129 ms of CPU a sweep; the tracker's errors beside the obstacles are in
docs/obstacles.md.
"""

from __future__ import annotations

import math

import numpy as np

from pushlab.perception.obstacle_beams import obstacle_entry_range
from pushlab.perception.scanner import DEFAULT_PAN_JITTER, DEFAULT_TILT_JITTER, beam_angles, beam_directions

CAP = 3.0  # sds: a beam's misfit counts at most this much (the object stops beams the prediction leaves out)
SEARCH_SIGMAS = 4.0  # pan sds searched either side of the nominal pointing
COARSE_STEP = math.radians(0.25)  # rad: about half the beams' spacing in the fan (0.5 deg)
FINE_STEP = math.radians(0.025)  # rad


def predicted_ranges(origin, directions: np.ndarray, layout) -> np.ndarray:
    """The range (m) at which each ray from `origin` (3,) along unit `directions` (N, 3) first meets an obstacle
    of `layout` (its true prism) or the table plane z = 0; +inf for a ray that meets neither."""
    o = np.asarray(origin, float)
    u = np.asarray(directions, float).reshape(-1, 3)
    with np.errstate(divide="ignore"):
        table = np.where(u[:, 2] < 0.0, -o[2] / u[:, 2], np.inf)
    return np.minimum(table, obstacle_entry_range(o, u, layout, grow=0.0))


def _beams(points: np.ndarray, origin: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The ranges (m), tilts and in-fan angles (rad) of a sweep's beams from its points (N, 3; world, m, reported
    along the nominal directions from `origin`)."""
    v = np.asarray(points, float).reshape(-1, 3) - origin
    ranges = np.linalg.norm(v, axis=1)
    return (ranges, *beam_angles(v / ranges[:, None]))


def pointing_offset(points: np.ndarray, origin, layout, range_noise: float, tilt_sd: float = DEFAULT_TILT_JITTER,
                    pan_sd: float = DEFAULT_PAN_JITTER) -> tuple[float, float]:
    """The sweep's tilt and in-fan pointing offsets (rad) that best explain the ranges of `points` (N, 3; world, m,
    reported along the nominal directions from `origin`) given the obstacles of `layout` (module docstring)."""
    o = np.asarray(origin, float)
    return _offsets(o, *_beams(points, o), layout, range_noise, tilt_sd, pan_sd)


def _offsets(o: np.ndarray, ranges: np.ndarray, tilts: np.ndarray, pans: np.ndarray, layout, range_noise: float,
             tilt_sd: float, pan_sd: float) -> tuple[float, float]:
    """`pointing_offset` of the beams (`_beams`) from `o`."""
    sigma = max(float(range_noise), 0.005)

    def misfit(tilt_offsets, pan_offsets, beams: slice):
        """The grids' offsets (broadcast against each other) and their summed capped squared misfits."""
        t_off, p_off = np.broadcast_arrays(np.atleast_1d(tilt_offsets), np.atleast_1d(pan_offsets))
        t = tilts[None, beams] + t_off[:, None]
        p = pans[None, beams] + p_off[:, None]
        z = (ranges[None, beams] - predicted_ranges(o, beam_directions(t, p), layout).reshape(len(t), -1)) / sigma
        return t_off, p_off, np.minimum(z * z, CAP * CAP).sum(axis=1)

    # The tilt (which every table beam shows) before the pan, on narrowing grids of a third of the beams. The
    # second round undoes the first's coupling (a tilt found at pan 0 is 0.1 deg off when the sweep panned
    # 6 deg), and a last tilt step follows the pan's. The pan is then the posterior mean over a fine grid of
    # all the beams: beside a lone cylinder the fit is flat over a degree, and its minimum there is noise.
    tilt, pan = 0.0, 0.0
    for reach_t, step_t, reach_p, step_p in ((SEARCH_SIGMAS * tilt_sd, COARSE_STEP / 2, SEARCH_SIGMAS * pan_sd,
                                              COARSE_STEP), (COARSE_STEP, FINE_STEP, 4 * COARSE_STEP, 4 * FINE_STEP)):
        t_off, _, cost = misfit(tilt + np.arange(-reach_t, reach_t + step_t / 2, step_t), pan, slice(None, None, 3))
        tilt = float(t_off[int(np.argmin(cost))])
        _, p_off, cost = misfit(tilt, pan + np.arange(-reach_p, reach_p + step_p / 2, step_p), slice(None, None, 3))
        pan = float(p_off[int(np.argmin(cost))])
    t_off, _, cost = misfit(tilt + np.arange(-4 * FINE_STEP, 4 * FINE_STEP + FINE_STEP / 4, FINE_STEP / 2), pan,
                            slice(None, None, 3))
    tilt = float(t_off[int(np.argmin(cost))])
    _, p_off, cost = misfit(tilt, pan + np.arange(-2 * COARSE_STEP, 2 * COARSE_STEP + FINE_STEP / 2, FINE_STEP),
                            slice(None))
    weight = np.exp(-0.5 * (cost - cost.min()) - 0.5 * (p_off / pan_sd) ** 2)
    pan = float(weight @ p_off / weight.sum())
    return tilt, pan


def registered(points: np.ndarray, origin, layout, range_noise: float) -> np.ndarray:
    """The sweep's points (N, 3; world, m) along the directions its beams really took (module docstring); the
    points as they are when `layout` has no obstacles or the sweep has no points."""
    pts = np.asarray(points, float).reshape(-1, 3)
    if not layout or not len(pts):
        return pts
    o = np.asarray(origin, float)
    ranges, tilts, pans = _beams(pts, o)
    tilt, pan = _offsets(o, ranges, tilts, pans, layout, range_noise, DEFAULT_TILT_JITTER, DEFAULT_PAN_JITTER)
    return o + ranges[:, None] * beam_directions(tilts + tilt, pans + pan)
