"""The thesis's quasi-static push model (Chapter 2), batched over pushes x parameters.

Readings of the thesis where it is loose (each tested in tests/models):
- TRANSLATION_ONLY, two readings. Alg 2.1 reaches it only with f_0 outside the
  friction cone, and "When the contact force is outside the contact friction
  cone, the contact slips along the box edge" (seed text line 190; also 194).
  `thesis` (slip=True, the default) follows that rule: the box translates along
  CG by as much as keeps the tip on the edge (its advance along the inward
  normal), the tip sliding along the edge. Taken to the limit of small steps, the
  contact's offset w along the edge's tangent t from G's foot, G at depth d inside
  the edge's line, obeys dw/ds = a + b w (a = u.t, b = u.n_in / d, s the tip's
  travel), so w(s) = (w0 + a/b) e^(b s) - a/b and the box moves by u s - (w(s) - w0) t:
  a slipping stretch is one exact segment to the first of the edge's end, the
  push's end and the change of state (Alg 2.1 decided on w, found to SLIP_TOL and
  taken SLIP_TOL beyond; TRANSLATION_ONLY holds on one interval of w, a test checks
  it on random contacts), the state re-decided
  after it. At an edge's end, off an edge's interior, and on a non-convex outline
  (where another part of the box may meet the tip on the way) it slips one step at
  a time instead, each step moving the box along CG. Along CG because the model's own sliding friction
  f_SLIDING lies along GC, and it opposes the translation (line 188: "When the
  box translates, the sliding friction opposes the motion"; line 192: the force
  component through the centre translates the box); Fig 2-9 translates along CG
  too (lines 301, 327). (Moving along the contact normal instead scores 7.70 mm /
  9.85 deg against 7.56 / 9.51 on the MIT abs pushes at 10 mm/s.) With G on the
  contact's tangent line the box moves along the normal. `thesis-literal`
  (slip=False) keeps the contact stuck as 2.1.2 prints it ("The box translates at
  the same velocity as the contact", line 264; "No slipping on the box edge",
  line 268).
- A push is integrated in steps of DEFAULT_STEP (1 mm) of tip travel while in
  contact, re-deciding the state (Alg 2.1) at each, but where the state's motion has a
  closed form: then a stretch of it is one exact segment to the change of state.
  TRANSLATION_AND_ROTATION: in the limit of small steps Fig 2-9's motion (G dragged
  along CG at constant distance from the tip) is a tractrix,
  tan(psi/2) = tan(psi0/2) exp(s/L), and the contact sticks, so in the box's frame only
  the push direction turns. Alg 2.1 sees it only through the signs of u.GC, u x GC and
  u.n (the vote through u x GC), so the state holds until the turning box brings GC
  along or across the push or its normal across it: a segment runs to the first of
  those turns (TURN_TOL past it, so that the next decision sees the new sign) or the
  push's end. ROTATION_ONLY (Fig 2-6, on a convex outline): the turn about G that keeps the
  tip on its line is known for any travel (the tip's offset w along the edge from G's foot
  has w^2 = |p - G|^2 - h^2), so a segment runs to the first of the push's end, the edge's
  end, G's foot, the tip's closest approach to G and the change of state, of the vote or
  of one of the six signs through which Alg 2.1 sees the push (within one pattern of
  them ROTATION_ONLY holds on one interval, a test checks it on random contacts), found by
  bisection to ROTATION_TOL and taken past it; near an edge's end, and on a non-convex outline,
  it turns one step at a time. Against a 0.1 mm step, 0.01 degree integration of the 10100
  pushes of one planning step this gives 0.004 mm and 0.007 degrees mean error (p99 0.08 mm,
  0.11 degree), where segments of at most 10 degrees and 1 mm steps of ROTATION_ONLY gave
  0.038 mm and 0.051 degrees (p99 0.65 mm, 0.98 degree); free motion is one exact
  jump to the moment of contact; a stuck TRANSLATION_ONLY step (`thesis-literal`) leaves the tip-box
  geometry unchanged (every later step would decide the same), so the rest of
  the push is one exact segment, recorded as one TRANSLATION_ONLY per step (and so is a slip
  segment of `thesis`, above, one per started step); around a corner the contact follows the
  boundary offset by the tip radius; contact ends when the tip separates or
  moves tangentially away (then the box stays).
- G is the centre of friction (cof_x, cof_y in the object frame); forces act at
  the contact point on the box, the kinematics move the tip centre.
- f_ROTATING's sign: we take the one that makes the frictional torque oppose
  the turn the push drives about G. Read literally with a right-handed cross
  product, the printed formula gives the opposite sign, which would turn the
  box against the voting theorem.
- Cone edges (Alg 2.1): an edge qualifies when f_dir . CC' > 0 and it has a
  positive component against f_MAX; of those the smaller force wins, the edge
  rotated +atan(mu) on a tie. With f_ROTATING = 0 (tau = 0, or a push line
  through G) and f_0 outside the cone, the state is ROTATION_ONLY: there is no
  torque to oppose.
- ROTATION_ONLY: the box turns about G by the angle that keeps the tip on the
  contact edge's offset line (2.1.2, Fig 2-6); TRANSLATION_AND_ROTATION moves G
  along CG and turns about it (Fig 2-9); the sign of both comes from the
  voting theorem (2.1.3), a tie meaning no rotation.
- No-penetration rule: when the state (RESTING above all) would leave the tip
  inside the box, the box is moved along the contact normal by the depth, so
  the tip slips along the edge. For RESTING this is an addition: line 202 says the
  box does not move, which a tip that keeps moving into it cannot allow; the push-out
  is the smallest motion that keeps the contact slipping along the edge, as in the
  slip reading (moving it along CG as well scores worse: 7.78 mm against 7.56).
  `Rollout.slip_rule_steps` counts the steps where this moved the box by more than
  PENETRATION_COUNT_TOL.
- tau is the fraction of mu_s m g R, R the largest distance from the centre of
  friction to a vertex (see pushlab.params).
"""

from __future__ import annotations

import math

import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon
from pushlab.models.base import START_INSIDE_TOL, Rollout, check_batch, param_columns
from pushlab.params import GRAVITY, PhysicalParams
from pushlab.push import DEFAULT_TIP_RADIUS

DEFAULT_STEP = 0.001  # m of tip travel per integration step in contact
CONTACT_TOL = 1e-9  # m: a tip centre this close to the offset boundary is in contact
PENETRATION_COUNT_TOL = 1e-9  # m: smaller corrections are round-off, not counted
TURN_TOL = 1e-10  # rad: a TRANSLATION_AND_ROTATION segment ends this far past the turn that changes a sign of Alg 2.1
ROTATION_TOL = 1e-5  # m of tip travel: a ROTATION_ONLY segment's change of state is found to this
EDGE_MARGIN = 1e-9  # m: a tip this close to an edge's end (or G's foot) takes a ROTATION_ONLY step, not a segment
SLIP_TOL = 1e-12  # m: a slip segment's change of state is found to this offset along the edge
STEP_RANGE = (1e-5, 0.01)  # m: allowed integration steps (the finest keeps a 1 m push at 10^5 steps)


class ThesisModel:
    """Chapter 2's model: Alg 2.1 state per step, 2.1.2 kinematics, voting-theorem rotation sense.

    slip: TRANSLATION_ONLY slips along the edge (`thesis`, default) or sticks (`thesis-literal`);
    see the module docstring. The batch runs in one compiled loop (`pushlab.models.thesis_kernel`),
    in chunks on `pushlab.models.threads`'s threads.
    """

    def __init__(self, step: float = DEFAULT_STEP, slip: bool = True):
        low, high = STEP_RANGE
        if not (math.isfinite(step) and low <= step <= high):
            raise PushlabError(f"step must be in [{low:g}, {high:g}] m, got {step}")
        self.step = step
        self.slip = bool(slip)
        self.name = "thesis" if self.slip else "thesis-literal"

    def rollout(self, shape: Polygon, poses, starts, directions, distances, params: PhysicalParams,
                tip_radius: float = DEFAULT_TIP_RADIUS, record_modes: bool = False) -> Rollout:
        """Push B objects; see `pushlab.models.base.PushModel.rollout` (SI units, world frame)."""
        from pushlab.models.thesis_kernel import rollout_batch
        from pushlab.models.threads import run_chunked

        pose, tip, dirs, dists = (np.ascontiguousarray(a) for a in check_batch(
            shape, poses, starts, directions, distances, params, tip_radius))
        n = len(tip)
        cols = param_columns(params, n)  # a repeated block of poses or parameters goes to the kernel as it is
        out = np.empty((n, 3))
        slips = np.zeros(n, dtype=np.int64)
        inside = np.zeros(n, dtype=np.bool_)
        n_modes = np.zeros(n, dtype=np.int64)
        if record_modes:
            cap = 2 * math.ceil(float(dists.max(initial=0.0)) / self.step) + 6
            modes = np.full((n, cap), -1, dtype=np.int8)
        else:
            modes = np.full((n, 0), -1, dtype=np.int8)
        verts = np.ascontiguousarray(shape.vertices, dtype=float)

        def push(lo, hi):
            rollout_batch(verts, pose, tip[lo:hi], dirs[lo:hi], dists[lo:hi], *cols, lo, float(tip_radius),
                          float(self.step), TURN_TOL, ROTATION_TOL, EDGE_MARGIN, CONTACT_TOL, PENETRATION_COUNT_TOL,
                          GRAVITY, self.slip, shape.is_convex, SLIP_TOL, START_INSIDE_TOL, out[lo:hi], slips[lo:hi],
                          inside[lo:hi], modes[lo:hi], n_modes[lo:hi], record_modes)

        run_chunked(n, push)
        if record_modes:
            used = int(n_modes.max(initial=0))
            if used > modes.shape[1]:
                raise RuntimeError(f"mode record overflow: {used} steps > {modes.shape[1]}")
            modes = modes[:, :used]
        return Rollout(poses=out, slip_rule_steps=slips, modes=modes if record_modes else None,
                       starts_inside=inside)
