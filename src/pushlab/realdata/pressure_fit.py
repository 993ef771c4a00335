"""Fit a non-negative pressure distribution (and the pusher's friction) to real pushes.

The model is the exact limit surface (`pushlab.models.exact_limit_surface`) of a piecewise-constant
pressure over the outline: `pressure_cells` splits the support points into the cells of a grid, and
coefficients q >= 0 (sum 1) weigh the cells. That is the freedom of a fitted convex limit surface
(every non-negative pressure gives a convex limit surface; poly4 fits one directly), kept physical:
the surface is always the one of some pressure on the object's own outline.

The fit minimises the mean final position error (mm) plus the mean absolute angle error (deg) of the
training pushes, the same objective as `pushlab.realdata.evaluate.fit`, by sequential convex
programming: at the current (q, mu_p) the final poses are linearised in (q, mu_p) by forward
differences (one batched rollout per cell and one for mu_p), and the step minimises the linearised
objective, a sum of Euclidean norms and absolute values (a second-order cone programme, cvxpy with
the Clarabel solver), subject to q + dq >= 0, sum(q + dq) = 1, mu_p + dmu >= 0 and a trust region
(|dq_k| <= radius_q, |dmu| <= radius_mu). A step that lowers the true objective is taken and widens
the region by EXPAND; one that does not shrinks it by SHRINK and the programme is solved again. The
start is uniform pressure with the best pusher friction of MU_START.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import wrap_angle

MU_START = (0.1, 0.2, 0.3, 0.4, 0.5)  # pusher friction tried at uniform pressure
ITERATIONS = 8  # accepted steps at most
TRIES = 4  # trust-region solves per iteration before giving up
EXPAND, SHRINK = 1.5, 3.0
RADIUS_Q = 0.5  # the first trust region on each q_k, in units of 1 / K
RADIUS_MU = 0.2
DIFF_Q = 0.1  # forward-difference step of q_k, in units of 1 / K
DIFF_MU = 0.01
STOP = 1e-3  # stop when an accepted step gains less than this fraction of the objective


@dataclass(frozen=True)
class PressureFit:
    """q (K,): cell coefficients (>= 0, sum 1); mu_p: pusher friction; objective: the training objective
    (mean mm + mean deg) after each accepted step, the start first."""

    q: np.ndarray
    mu_p: float
    objective: tuple


def residuals(poses: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """(M, 3): position error x, y (mm) and the wrapped angle error (deg) of predicted final poses."""
    return np.column_stack([1000.0 * (poses[:, :2] - truth[:, :2]), np.degrees(wrap_angle(poses[:, 2] - truth[:, 2]))])


def objective(res: np.ndarray) -> float:
    """Mean position error (mm) plus mean absolute angle error (deg) of residuals (M, 3)."""
    return float(np.mean(np.hypot(res[:, 0], res[:, 1])) + np.mean(np.abs(res[:, 2])))


def _step(res, jac, q, mu, radius_q, radius_mu):
    """The trust-region step (dq, dmu) minimising the linearised objective (a second-order cone programme)."""
    import cvxpy as cp

    k = len(q)
    d = cp.Variable(k + 1)
    pos = res[:, :2] + cp.vstack([jac[:, 0, :] @ d, jac[:, 1, :] @ d]).T
    ang = res[:, 2] + jac[:, 2, :] @ d
    lin = cp.sum(cp.norm(pos, 2, axis=1)) / len(res) + cp.sum(cp.abs(ang)) / len(res)
    constraints = [q + d[:k] >= 0, cp.sum(d[:k]) == 0, cp.abs(d[:k]) <= radius_q, cp.abs(d[k]) <= radius_mu,
                   mu + d[k] >= 0]
    cp.Problem(cp.Minimize(lin), constraints).solve(solver=cp.CLARABEL)
    if d.value is None:
        return None
    return d.value[:k], float(d.value[k])


def fit_pressure(simulate, truth: np.ndarray, basis: np.ndarray, iterations: int = ITERATIONS) -> PressureFit:
    """Fit cell coefficients q and pusher friction mu_p to training pushes (see the module docstring).

    simulate(weights (N,), mu_p) -> final poses (M, 3) of the M training pushes (world frame, m, rad) under
    support weights `weights` of the basis's N points; truth (M, 3) the measured final poses; basis (N, K)
    from `pressure_cells`.
    """
    truth = np.asarray(truth, float)
    k = basis.shape[1]
    if len(truth) == 0:
        raise PushlabError("the pressure fit needs at least one training push")

    def value(q, mu):
        res = residuals(simulate(basis @ q, mu), truth)
        return objective(res), res

    q = np.count_nonzero(basis, axis=0) / len(basis)  # uniform pressure: each cell's share of the points
    f, res, mu = min((value(q, m) + (m,) for m in MU_START), key=lambda t: t[0])
    history = [f]
    radius_q, radius_mu = RADIUS_Q / k, RADIUS_MU
    for _ in range(iterations):
        hq = DIFF_Q / k
        cols = [(value(q + hq * np.eye(k)[j], mu)[1] - res) / hq for j in range(k)]
        cols.append((value(q, mu + DIFF_MU)[1] - res) / DIFF_MU)
        jac = np.stack(cols, axis=-1)  # (M, 3, K + 1)
        for _ in range(TRIES):
            step = _step(res, jac, q, mu, radius_q, radius_mu)
            if step is not None:
                q_new = np.maximum(q + step[0], 0.0)
                q_new /= q_new.sum()
                mu_new = max(mu + step[1], 0.0)
                f_new, res_new = value(q_new, mu_new)
                if f_new < f:
                    break
            radius_q, radius_mu = radius_q / SHRINK, radius_mu / SHRINK
        else:
            break
        gain = (f - f_new) / f
        q, mu, f, res = q_new, mu_new, f_new, res_new
        history.append(f)
        radius_q, radius_mu = radius_q * EXPAND, radius_mu * EXPAND
        if gain < STOP:
            break
    return PressureFit(q=q, mu_p=float(mu), objective=tuple(history))
