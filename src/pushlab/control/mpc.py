"""Mode-scheduled model-predictive control of the pusher-slider (Hogan and Rodriguez 2016), solved with OSQP.

Each control step linearises the pusher-slider (`pushlab.control.pusher_slider`) about the reference at the
horizon's N steps of h seconds (Euler: z_{k+1} = z_k + h f(z_k, u_k)), and solves one quadratic programme per
mode family -- stick throughout; slide left for the first `mode_steps` steps, then stick; slide right, then
stick -- over the deviations from the reference (dz_1..dz_N, du_0..du_{N-1}):

    minimise  sum_k dz_k' Q dz_k (Q_N at the end) + du_k' R du_k
    subject to  the linearised dynamics (with the reference's own one-step residual), and for every step
                pushing only (0 <= f_n <= F_MAX), the mode's friction constraint (sticking: |f_t| <= mu f_n and
                v_s = 0; sliding: f_t = +-mu f_n with the slip v_s of that sign, |v_s| <= SLIP_MAX), the tip's
                speed (each object-frame component within V_MAX / sqrt 2, so |v| <= V_MAX) and the contact
                kept on the edge (s within the edge less `edge_margin` at each end).

Q_N is the infinite-horizon cost-to-go of the sticking linearisation at the horizon's end (the pose part of
its discrete algebraic Riccati equation, `MPC.terminal_cost`). It matters: the horizon's 0.4 s covers 2 cm of
path at 0.05 m/s, too little to see that a sideways error is only undone by holding a heading towards the path
(the pushed object is steered like a car, and a sideways push first turns it the wrong way), so with
`terminal` times Q instead a 2 cm shove's heading was corrected at once and the sideways error left for seconds.
With that terminal cost the loop's gain is the infinite-horizon one, so R is thirty times what the short
horizon alone used: with that R the Riccati gain's fast modes settled within one period and the sensor's noise
became switching between the slide families, and at ten times a contact still slid off a short edge's end
chasing a heading; at a hundred times, goal paths' tight turns were followed too slowly.
Past a goal path's end (f_n = 0) the pose is not controllable and Q_N is `terminal` times Q.

The solvable family with the lowest cost gives the input applied now: its first u, sent as a tip velocity (when
none is solvable, the reference's own input).
The three problems keep one sparsity pattern (the cost diagonal but for Q_N's block), so each is set up once
and only updated (values, bounds) and warm-started every step. Units are SI (m, rad, s; inputs m/s as in the
pusher-slider's docstring).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import osqp
import scipy.linalg as la
import scipy.sparse as sp

from pushlab.control.pusher_slider import (
    INPUT_SIZE,
    MODES,
    SLIDE_LEFT,
    SLIDE_RIGHT,
    STATE_SIZE,
    PusherSlider,
)
from pushlab.control.references import Reference
from pushlab.geometry import angle_difference

V_MAX = 0.2  # m/s, the tip's speed limit (the world's too)
F_MAX = 0.2  # m/s, the largest normal input (the COF's speed it would give)
SLIP_MAX = 0.1  # m/s, the fastest slip along the edge
INF = np.inf
STATE_SCALE = (1e-3, 1e-3, 1e-2, 1e-3)  # m, m, rad, m: the solver's unit of each state deviation
INPUT_SCALE = (1e-2, 1e-2, 1e-2)  # m/s: of each input deviation
RICCATI_TOL = 0.01  # the terminal cost is solved again when the linearisation moved by this share
_ROWS_PER_STEP = 6  # f_n, f_t - mu f_n, f_t + mu f_n, v_s, tip velocity along n and t


def _stabilising_riccati(a, b, q, r) -> np.ndarray | None:
    """The discrete algebraic Riccati equation's solution P for (a, b, q, r) when it is the stabilising one (P
    symmetric positive semi-definite, the LQR gain's closed loop inside the unit circle), else None: at rest
    (f_n = 0) the pose is not controllable, and the solver may still return a matrix."""
    p = la.solve_discrete_are(a, b, q, r)
    if not np.all(np.isfinite(p)):
        return None
    p = 0.5 * (p + p.T)
    gain = np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)
    if np.linalg.eigvalsh(p).min() < -1e-9 * max(1.0, np.abs(p).max()) or \
            np.abs(np.linalg.eigvals(a - b @ gain)).max() >= 1.0 - 1e-9:
        return None
    return p


@dataclass(frozen=True)
class MPCConfig:
    """Horizon steps, step h (s, the control period), the first steps in the family's mode, weights (SI) on
    the state deviation (x, y, theta, s), the input deviation (f_n, f_t, v_s), the terminal factor (times Q: the
    terminal weight of s, and of the pose where the Riccati equation is off or has no solution) and whether the
    pose's terminal cost is the Riccati solution (`MPC.terminal_cost`)."""

    horizon: int = 20
    period: float = 0.02
    mode_steps: int = 5
    q: tuple[float, float, float, float] = (3.0e4, 3.0e4, 300.0, 100.0)
    r: tuple[float, float, float] = (30.0, 30.0, 300.0)
    terminal: float = 10.0
    riccati: bool = True
    edge_margin: float = 0.05  # fraction of the edge kept clear at each end

    def __post_init__(self):
        if not (2 <= self.horizon <= 200 and 1 <= self.mode_steps <= self.horizon and 0 < self.period <= 0.2):
            raise ValueError(f"bad MPC configuration {self}")


@dataclass
class Step:
    """One control step's result: the input u (3,), the tip's world velocity (m/s), the family applied (one of
    `MODES`, or None when no problem was solvable), each family's cost (inf when unsolved) and the solve time
    of all three (s, wall clock); `inputs` each solved family's first input u (3,)."""

    u: np.ndarray
    tip_velocity: np.ndarray
    mode: str | None
    costs: dict[str, float] = field(default_factory=dict)
    solve_s: float = 0.0
    inputs: dict[str, np.ndarray] = field(default_factory=dict)


class MPC:
    """The controller for one pushed edge (`slider`) tracking `reference`; see the module docstring."""

    def __init__(self, slider: PusherSlider, reference: Reference, config: MPCConfig | None = None):
        self.slider, self.reference = slider, reference
        self.config = config or MPCConfig()
        n = self.config.horizon
        self._nz, self._nu = STATE_SIZE * n, INPUT_SIZE * n
        self._s_bounds = self._contact_bounds(slider)
        self._pattern()
        # The solver works on scaled deviations (mm, 10 mrad, cm/s of order one): better conditioned, fewer iterations.
        self._scale = np.concatenate([np.tile(STATE_SCALE, n), np.tile(INPUT_SCALE, n)])
        self._cost_pattern()
        self._solvers: dict[str, osqp.OSQP] = {}
        self._last: dict[str, tuple[np.ndarray, np.ndarray]] = {}  # each family's last primal and dual solution
        # Per-step blocks of the variables and the constraints, for shifting a solution one step on.
        self._x_blocks = ((0, STATE_SIZE), (self._nz, INPUT_SIZE))
        self._y_blocks = ((0, STATE_SIZE), (STATE_SIZE * n, _ROWS_PER_STEP), ((STATE_SIZE + _ROWS_PER_STEP) * n, 1))

    def retarget(self, slider: PusherSlider) -> None:
        """Use `slider` (the same edge, another torque ratio c) and the reference's places for it from now on."""
        self.slider, self.reference = slider, self.reference.for_slider(slider)

    def follow(self, reference: Reference) -> None:
        """Track `reference` (a new plan for the same edge and torque ratio) from now on, its time 0 the caller's;
        the last solutions are dropped (they deviate from another path)."""
        self.reference = reference
        self._last.clear()

    def push_edge(self, slider: PusherSlider, reference: Reference) -> None:
        """Push another edge (`slider`) along `reference` (planned for it, its time 0 the caller's) from now on: the
        contact's bounds are that edge's and the last solutions are dropped (the problems' pattern is the same)."""
        self.slider, self._s_bounds = slider, self._contact_bounds(slider)
        self.follow(reference)

    def _contact_bounds(self, slider: PusherSlider) -> tuple[float, float]:
        """The places s (m) the contact is kept within: the edge less `edge_margin` of its length at each end."""
        lo, hi = slider.s_range
        margin = self.config.edge_margin * (hi - lo)
        return lo + margin, hi - margin

    def _cost_pattern(self) -> None:
        """The cost matrix's fixed upper-triangular pattern: diagonal but for the terminal state's full block."""
        n, nz = self.config.horizon, self._nz
        last = STATE_SIZE * (n - 1)
        pairs = [(i, i) for i in range(last)]
        pairs += [(last + i, last + j) for j in range(STATE_SIZE) for i in range(j + 1)]
        pairs += [(i, i) for i in range(nz, nz + self._nu)]
        rows, cols = np.array(pairs).T
        probe = sp.csc_matrix((np.arange(1, len(rows) + 1, dtype=float), (rows, cols)), shape=(nz + self._nu,) * 2)
        self._p_rows, self._p_cols = rows, cols
        self._p_order = probe.data.astype(int) - 1
        self._p_shape = probe
        q, r = np.asarray(self.config.q, float), np.asarray(self.config.r, float)
        self._p_diag = np.concatenate([np.tile(q, n - 1), np.tile(r, n)])  # the non-terminal entries, SI
        self._terminal_fallback = np.diag(q * self.config.terminal)
        self._riccati: tuple[np.ndarray, np.ndarray | None] | None = None  # (the frame's linearisation, its P)

    def terminal_cost(self, ad: np.ndarray, bd: np.ndarray, theta: float, leaning: bool = False) -> np.ndarray:
        """Q_N (4, 4, SI): the infinite-horizon cost-to-go of the sticking linearisation (Ad, Bd, at heading theta)
        at the horizon's end, so the horizon's 0.4 s is not all the controller sees of a large deviation.

        Sticking (v_s = 0), s - tip_radius theta never changes, so the pose (x, y, theta) with the inputs (f_n,
        f_t) is the system the discrete algebraic Riccati equation is solved for, with Q's and R's pose and force
        parts; s keeps `terminal` times its q. The equation is solved in the reference's frame (x, y turned by
        -theta: the pusher-slider is the same at every heading), and solved again only when that frame's
        linearisation has moved by more than `RICCATI_TOL` of its largest entry (on a circle: once). Where it has
        no solution (the reference at rest: f_n = 0), the pose's block is `terminal` times Q too; and so where the
        reference is `leaning` on the friction cone there (f_t != 0: an object that resists turning, the edge's end
        too near for the turn): the unconstrained cost-to-go then asks for forces beyond the cone, and the horizon's
        own constrained problem does better (the rubber box on circle:0.10 strays by tens of cm with it)."""
        out = self._terminal_fallback.copy()
        if not self.config.riccati or leaning:
            return out
        rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
        a, b = ad[:3, :3].copy(), bd[:3, :2].copy()
        a[:2], b[:2] = rot.T @ a[:2], rot.T @ b[:2]
        a[:, :2] = a[:, :2] @ rot
        key = np.concatenate([a.ravel(), b.ravel()])
        cached = self._riccati
        if cached is None or np.max(np.abs(key - cached[0])) > RICCATI_TOL * np.max(np.abs(key)):
            q, r = np.asarray(self.config.q, float), np.asarray(self.config.r, float)
            try:
                p = _stabilising_riccati(a, b, np.diag(q[:3]), np.diag(r[:2]))
            except (la.LinAlgError, ValueError):
                p = None
            cached = self._riccati = (key, p)
        p = cached[1]
        if p is None:
            return out
        turn = np.eye(3)
        turn[:2, :2] = rot
        out[:3, :3] = turn @ p @ turn.T
        return out

    def _cost_values(self, terminal: np.ndarray) -> np.ndarray:
        """The cost matrix P (OSQP's 1/2 z' P z, scaled variables) in `_cost_pattern`'s CSC order."""
        n = self.config.horizon
        last = STATE_SIZE * (n - 1)
        head = self._p_diag[:last]
        block = np.array([terminal[i, j] for j in range(STATE_SIZE) for i in range(j + 1)])
        vals = np.concatenate([head, block, self._p_diag[last:]])
        return (2.0 * vals * self._scale[self._p_rows] * self._scale[self._p_cols])[self._p_order]

    def _pattern(self) -> None:
        """The constraint matrix's fixed pattern: (rows, cols) of every entry, in the order `_values` fills."""
        n, nz = self.config.horizon, self._nz
        rows, cols = [], []
        for k in range(n):
            r0 = STATE_SIZE * k
            for i in range(STATE_SIZE):  # dz_{k+1}
                rows.append(r0 + i), cols.append(STATE_SIZE * k + i)
            if k > 0:  # -Ad_k dz_k
                for i in range(STATE_SIZE):
                    for j in range(STATE_SIZE):
                        rows.append(r0 + i), cols.append(STATE_SIZE * (k - 1) + j)
            for i in range(STATE_SIZE):  # -Bd_k du_k
                for j in range(INPUT_SIZE):
                    rows.append(r0 + i), cols.append(nz + INPUT_SIZE * k + j)
        base = STATE_SIZE * n
        for k in range(n):
            for i in range(_ROWS_PER_STEP):
                for j in range(INPUT_SIZE):
                    rows.append(base + _ROWS_PER_STEP * k + i), cols.append(nz + INPUT_SIZE * k + j)
        base += _ROWS_PER_STEP * n
        for k in range(n):  # s of dz_{k+1}
            rows.append(base + k), cols.append(STATE_SIZE * k + 3)
        self._rows, self._cols = np.array(rows), np.array(cols)
        self._m = base + n
        probe = sp.csc_matrix((np.arange(1, len(rows) + 1, dtype=float), (self._rows, self._cols)),
                              shape=(self._m, nz + self._nu))
        self._order = probe.data.astype(int) - 1  # CSC position -> entry index
        self._csc_shape = probe

    def _linearise(self, z_ref: np.ndarray, u_ref: np.ndarray):
        """Ad (N, 4, 4), Bd (N, 4, 3), residual d (N, 4), tip maps G (N, 2, 3) along the reference."""
        h, n = self.config.period, self.config.horizon
        f, a, b, g = self.slider.linearised(z_ref[:n], u_ref)
        return np.eye(STATE_SIZE) + h * a, h * b, z_ref[:n] + h * f - z_ref[1:n + 1], g

    def _values(self, ad, bd, g) -> np.ndarray:
        mu = self.slider.mu
        n = self.config.horizon
        ones = np.ones((n, STATE_SIZE))  # in `_pattern`'s order: step 0 has no -Ad block
        steps = np.concatenate([ones[1:], -ad[1:].reshape(n - 1, -1), -bd[1:].reshape(n - 1, -1)], axis=1)
        friction = np.array([[1.0, 0.0, 0.0], [-mu, 1.0, 0.0], [mu, 1.0, 0.0], [0.0, 0.0, 1.0]])
        rows = np.concatenate([np.broadcast_to(friction.ravel(), (n, friction.size)), g.reshape(n, -1)], axis=1)
        vals = np.concatenate([ones[0], -bd[0].ravel(), steps.ravel(), rows.ravel(), np.ones(n)])
        return (vals * self._scale[self._cols])[self._order]

    def _bounds(self, family: str, dz0, ad, d, z_ref, u_ref, g) -> tuple[np.ndarray, np.ndarray]:
        n, mu = self.config.horizon, self.slider.mu
        eq = d.copy()
        eq[0] += ad[0] @ dz0
        lows, highs = [eq.ravel()], [eq.ravel()]
        fn, ft, slip = u_ref[:, 0], u_ref[:, 1], u_ref[:, 2]
        in_mode = np.arange(n) < self.config.mode_steps  # the family's mode, then sticking
        left, right = in_mode & (family == SLIDE_LEFT), in_mode & (family == SLIDE_RIGHT)
        minus, plus = ft - mu * fn, ft + mu * fn  # the reference's f_t -+ mu f_n
        lo_u, hi_u = np.empty((n, _ROWS_PER_STEP)), np.empty((n, _ROWS_PER_STEP))
        lo_u[:, 0], hi_u[:, 0] = -fn, F_MAX - fn
        lo_u[:, 1] = np.where(left, -minus, -INF)  # f_t - mu f_n: = 0 sliding left, <= 0 sticking
        hi_u[:, 1] = np.where(right, INF, -minus)
        lo_u[:, 2] = np.where(left, -INF, -plus)  # f_t + mu f_n: = 0 sliding right, >= 0 sticking
        hi_u[:, 2] = np.where(right, -plus, INF)
        lo_u[:, 3] = np.where(right, -SLIP_MAX - slip, -slip)  # the slip: 0 sticking, of the mode's sign sliding
        hi_u[:, 3] = np.where(left, SLIP_MAX - slip, -slip)
        tip = np.einsum("kij,kj->ki", g, u_ref)
        vmax = V_MAX / math.sqrt(2.0)
        lo_u[:, 4:], hi_u[:, 4:] = -vmax - tip, vmax - tip
        lows.append(lo_u.ravel()), highs.append(hi_u.ravel())
        # The contact kept on the edge; a contact already beyond the bound may stay where it is (else no problem
        # would be solvable) while it is brought back.
        s_now = z_ref[0, 3] + dz0[3]
        s_next = z_ref[1:, 3]
        lows.append(min(self._s_bounds[0], s_now) - s_next), highs.append(max(self._s_bounds[1], s_now) - s_next)
        return np.concatenate(lows), np.concatenate(highs)

    def _shifted(self, v: np.ndarray, blocks) -> np.ndarray:
        """A solution one step on: each per-step block moved one step earlier, its last step repeated."""
        out = v.copy()
        n = self.config.horizon
        for start, size in blocks:
            part = v[start:start + size * n].reshape(n, size)
            out[start:start + size * n] = np.vstack([part[1:], part[-1:]]).ravel()
        return out

    def deviation(self, z: np.ndarray, z_ref: np.ndarray) -> np.ndarray:
        """z - z_ref with the heading difference wrapped to [-pi, pi]."""
        dz = np.asarray(z, float) - z_ref
        dz[2] = float(angle_difference(dz[2]))
        return dz

    def step(self, now: float, z: np.ndarray) -> Step:
        """The input to apply at time `now` (s from the reference's start) from the estimated state z (4,)."""
        t0 = time.perf_counter()
        n, h = self.config.horizon, self.config.period
        z_ref, u_ref = self.reference.states(now + h * np.arange(n + 1))
        ad, bd, d, g = self._linearise(z_ref, u_ref[:n])
        values = self._values(ad, bd, g)
        p_values = self._cost_values(self.terminal_cost(ad[-1], bd[-1], float(z_ref[n - 1, 2]),
                                                        leaning=abs(float(u_ref[n - 1, 1])) > 1e-12))
        dz0 = self.deviation(z, z_ref[0])
        costs, inputs, best = {}, {}, None
        for family in MODES:
            lo, hi = self._bounds(family, dz0, ad, d, z_ref, u_ref[:n], g)
            solver = self._solvers.get(family)
            if solver is None:
                a, p = self._csc_shape.copy(), self._p_shape.copy()
                a.data, p.data = values, p_values
                solver = osqp.OSQP()
                solver.setup(p, np.zeros(self._nz + self._nu), a, lo, hi, verbose=False, warm_starting=True,
                             polishing=False, eps_abs=1e-3, eps_rel=1e-3, max_iter=4000, check_termination=10)
                self._solvers[family] = solver
            else:
                solver.update(Px=p_values, Ax=values, l=lo, u=hi)
                if family in self._last:
                    solver.warm_start(x=self._shifted(self._last[family][0], self._x_blocks),
                                      y=self._shifted(self._last[family][1], self._y_blocks))
            result = solver.solve(raise_error=False)
            ok = result.info.status_val in (osqp.SolverStatus.OSQP_SOLVED, osqp.SolverStatus.OSQP_SOLVED_INACCURATE)
            costs[family] = float(result.info.obj_val) if ok else INF
            if ok:
                self._last[family] = (result.x.copy(), result.y.copy())
                inputs[family] = u_ref[0] + (result.x * self._scale)[self._nz:self._nz + INPUT_SIZE]
                if best is None or costs[family] < costs[best]:
                    best = family
        best_u = u_ref[0] if best is None else inputs[best]  # nothing solvable: the reference's own input
        v = self.slider.tip_velocity(z, best_u)
        return Step(best_u, v, best, costs, time.perf_counter() - t0, inputs)
